/* twc_gen: a campaign's runs: the grid of scenario instances, faults,
 * magnitudes, onsets, repetitions and swept thresholds, in a fixed order, each
 * with its seeds and a scenario file written for it that "extends" its base
 * file (randomised ground and driving drawn from the campaign's seed). */
#ifndef TWC_GEN_H
#define TWC_GEN_H

#include <stddef.h>
#include <stdint.h>

#include "twc_spec.h"

typedef struct twc_run {
  size_t index;      /* 0-based: the order of runs.csv */
  int scen;          /* into spec->scen */
  int instance;      /* generated instance, 0 for a base file as it is */
  int fault, mag, onset; /* into spec->fault, its mag[] and onset[] */
  int rep;           /* repetition */
  int sweep;         /* into spec->sweep.value, -1 without a sweep */
  int dist;          /* into spec->dist (dds mode), -1 without a network or process fault */
  uint64_t seed;     /* the plant's seed: shared by the runs of one instance and repetition */
  double rough_rms;  /* m, generated ground (NaN: the base's) */
  double slope;      /* rad */
  double speed;      /* m/s */
  int bumps;         /* generated stones, -1: the base's */
  char scenario[TWP_PATH_MAX]; /* the scenario file written for the run */
} twc_run;

/* Runs of spec s, their count in *n (owned: free()); their scenario files are
 * written into dir (created). Returns 0, or TWB_EIO / TWB_ENOMEM / TWB_EPARSE
 * (a written file does not load: a field of the spec the plant refuses) with
 * one line in err. */
int twc_gen_runs(const twc_spec *s, const char *dir, twc_run **runs, size_t *n, char *err, size_t errlen);

/* dds mode: the scenario file of plant host h in run r, written beside the
 * run's own (path in out): the run's scenario with the host's fleet (its
 * first id and count, no stagger, so every vehicle starts with the plant and
 * the network and process faults' times hold on every vehicle's clock).
 * Returns 0 or TWB_EIO / TWB_ENOMEM with one line in err. */
int twc_gen_host_scenario(const twc_run *r, const twc_host *h, char *out, size_t outlen, char *err,
                          size_t errlen);

#endif
