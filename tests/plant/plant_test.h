/* plant_test: the plant tests' one way to run a scenario: no DDS, as fast as
 * it goes, every published sample to a callback. */
#ifndef PLANT_TEST_H
#define PLANT_TEST_H

#include <stdio.h>

#include "twp_run.h"

/* Options for scenario path: no DDS, not paced, on_sample(user) for every
 * published sample (both may be NULL); the rest twp_run's defaults. */
static inline twp_run_opts plant_test_opts(const char *path, twp_sample_fn *on_sample, void *user)
{
  twp_run_opts o;
  twp_run_opts_default(&o);
  o.scenario = path;
  o.use_dds = 0;
  o.realtime = 0;
  o.on_sample = on_sample;
  o.user = user;
  return o;
}

/* Runs o (stats may be NULL). Returns 0, or -1 with the scenario and the
 * reason on stderr. */
static inline int plant_test_run(const twp_run_opts *o, twp_run_stats *stats)
{
  char err[256];
  if (twp_run(o, stats, err, sizeof err) == TWP_RUN_OK)
    return 0;
  fprintf(stderr, "%s: run failed: %s\n", o->scenario, err);
  return -1;
}

#endif
