/* twc_report: a campaign's outputs: runs.csv (one row per run, every score),
 * summary.json and summary.md (recall and detection latency per fault and
 * magnitude, false alarms per vehicle-hour of fault-free driving by kind,
 * tip-over lead times, a ROC table when a threshold is swept), gnuplot
 * figures, and the spec and the version that reproduce it. */
#ifndef TWC_REPORT_H
#define TWC_REPORT_H

#include <stddef.h>

#include "twc_gen.h"
#include "twc_runner.h"
#include "twc_score.h"

typedef struct twc_campaign {
  const twc_spec *spec;
  const twc_run *runs;         /* n */
  size_t n;
  const twc_outcome *out;      /* n */
  const unsigned char *have;   /* n: 1 when the run has a result (a stop leaves the rest without) */
  twc_runner_stats st;
  int jobs;
  int dds;                     /* 1: --mode dds */
} twc_campaign;

/* Writes runs.csv into dir: the runs with a result, in run order (so the
 * same spec gives the same bytes whatever the number of workers). Returns 0
 * or TWB_EIO with one line in err. */
int twc_report_runs(const twc_campaign *c, const char *dir, char *err, size_t errlen);

/* Writes summary.json, summary.md, spec.json and, with plots, the figures
 * (CSV data under figures/, figures.gp and the PNGs gnuplot draws). Returns 0 or
 * TWB_EIO / TWB_ENOMEM with one line in err. */
int twc_report_summary(const twc_campaign *c, const char *dir, int plots, char *err, size_t errlen);

#endif
