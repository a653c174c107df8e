/* twc_spec: a campaign's spec file (JSON, format in docs/campaigns.md): the
 * scenarios (shipped files, or grounds generated from a seed over them), the
 * faults with their magnitudes and onsets, repetitions, seeds and an
 * optional sweep of one monitor threshold. Every problem is found here,
 * before anything runs. */
#ifndef TWC_SPEC_H
#define TWC_SPEC_H

#include <stddef.h>
#include <stdint.h>

#include "twmon_core.h"
#include "twp_scenario.h"

#define TWC_MAX_SCEN 32
#define TWC_MAX_FAULTS 32
#define TWC_MAX_VALUES 16
#define TWC_NOFAULT (-1) /* twc_fault.kind of a fault-free run */

/* A uniform draw between lo and hi (equal: fixed), SI units of the field. */
typedef struct twc_range {
  double lo, hi;
} twc_range;

/* Randomised ground and driving over a base scenario, drawn per instance. */
typedef struct twc_gen {
  int count;               /* instances (0: the base file as it is) */
  twc_range rough_rms;     /* m, RMS height of rough ground (0: none) */
  twc_range wavelength;    /* m, its dominant wavelength */
  twc_range slope;         /* rad, side slope (rising to the left of the path) */
  twc_range speed;         /* m/s, driving speed */
  int bumps_lo, bumps_hi;  /* bumps (raised-cosine stones) on the path, how many */
  twc_range bump_height;   /* m */
  twc_range bump_radius;   /* m */
} twc_gen;

typedef struct twc_scen {
  char path[TWP_PATH_MAX]; /* the base scenario file (resolved against the spec's folder) */
  char label[64];          /* its file name without .json, for tables */
  twc_gen gen;
  int tyres_slide;         /* its tyres make no lateral force (twp_tyre_slides): the twin is told so */
  double tyre_damping;     /* N s/m, its tyres' damping when the scenario sets one (NaN: the chassis's) */
} twc_scen;

typedef struct twc_fault {
  int kind;                   /* TWP_FAULT_* or TWC_NOFAULT */
  int sensor;                 /* TWP_SENS_* for sensor faults, else -1 */
  int index;                  /* axis, leg or wheel; -1: all (sensor faults) */
  double pos[3];              /* m, payload position in the front frame O (payload_shift) */
  int n_mag;                  /* magnitudes; 1 with NaN for a kind without one */
  double mag[TWC_MAX_VALUES]; /* SI: bias or noise (rad, rad/s, m/s^2), factor (1), mass (kg),
                                 probability (1), delay (s) */
  int n_onset;
  double onset[TWC_MAX_VALUES]; /* s after the vehicle's start */
  double duration;            /* s; INFINITY: to the end of the run */
} twc_fault;

/* One monitor threshold swept over values (a ROC curve). */
typedef struct twc_sweep {
  int param;                    /* index into the table of twc_sweep_name; -1: no sweep */
  int n;
  double value[TWC_MAX_VALUES]; /* SI */
} twc_sweep;

/* dds mode: the simulated hosts (network namespaces on one bridge). */
#define TWC_MAX_HOSTS 6
#define TWC_MAX_VEHICLES 31 /* over all plant hosts: ids 1..31 (a bit each in the scores) */
#define TWC_MAX_DIST 32
#define TWC_HOST_NAME_MAX 16

enum { TWC_ROLE_PLANT, TWC_ROLE_TWIN, TWC_ROLE_MONITOR };

typedef struct twc_host {
  char name[TWC_HOST_NAME_MAX]; /* [A-Za-z0-9_-], unique */
  int role;                     /* TWC_ROLE_* */
  int vehicles;                 /* plant: its fleet (0 otherwise) */
  uint32_t first_id;            /* plant: its first vehicle id (the hosts' fleets in order from 1) */
} twc_host;

/* A network or process fault of dds mode (a "disturbance": nothing the plant
 * itself does); one per run, a dimension of the grid. */
enum { TWC_DIST_NET, TWC_DIST_KILL, TWC_DIST_STOP };

typedef struct twc_dist {
  int kind;          /* TWC_DIST_* */
  int host;          /* NET: into twc_spec.host */
  int target;        /* KILL, STOP: TWC_ROLE_TWIN or TWC_ROLE_MONITOR */
  double loss;       /* %, NET: share of the host's packets dropped, each way (100: a partition) */
  double at;         /* s after the plants' start */
  double duration;   /* s; INFINITY: to the end (KILL: never restarted; STOP: never continued) */
} twc_dist;

typedef struct twc_spec {
  char path[TWP_PATH_MAX];
  char name[64];
  uint64_t seed;               /* grounds and plant seeds derive from it */
  int repeat;                  /* seeds per cell */
  double duration;             /* s per run; <= 0: the scenarios' */
  int n_scen;
  twc_scen scen[TWC_MAX_SCEN];
  int n_fault;
  twc_fault fault[TWC_MAX_FAULTS];
  twc_sweep sweep;
  int dds_only;                /* 1: hosts, network or process given: --mode dds only */
  int n_host;                  /* 0: dds mode on loopback (one vehicle) */
  twc_host host[TWC_MAX_HOSTS];
  int n_dist;                  /* 0: runs without network and process faults */
  int baseline;                /* 1: with network or process faults, one run per cell without any too */
  twc_dist dist[TWC_MAX_DIST]; /* the network faults, then the process faults */
} twc_spec;

/* Reads the spec at path into *s. Returns 0, or TWB_EIO / TWB_EPARSE /
 * TWB_EPHYS with one line "PATH: field 'faults[2].kind': problem" in err. A
 * scenario file is checked to load (twp_scenario_load) here. */
int twc_spec_load(const char *path, twc_spec *s, char *err, size_t errlen);

/* The spec text[0..len) as if read from path (its scenarios resolve against
 * path's folder). Returns as twc_spec_load (TWB_EIO only for a scenario file). */
int twc_spec_parse(const char *text, size_t len, const char *path, twc_spec *s, char *err, size_t errlen);

/* Whether s runs in the mode asked for (dds 1: --mode dds). Returns 0, or
 * TWB_EINVAL with one line in err: a dds-only field in inproc mode. */
int twc_spec_check_mode(const twc_spec *s, int dds, char *err, size_t errlen);

/* The network or process faults of a grid cell: first (-1 with a baseline
 * or without any faults) to n_dist - 1. */
int twc_dist_first(const twc_spec *s);

/* "none", "loss 30% plant1", "partition twin", "KILL monitor", ... of run
 * disturbance d (-1: none) into buf. */
void twc_dist_label(const twc_spec *s, int d, char *buf, size_t len);

/* Name of swept parameter i ("div_angle", ...); NULL past the table. */
const char *twc_sweep_name(int i);

/* cfg with the swept parameter at value v (SI). */
void twc_sweep_apply(const twc_sweep *sw, double v, twmon_config *cfg);

/* "none" for TWC_NOFAULT, else twp_fault_name. */
const char *twc_fault_name(int kind);

#endif
