/* twp_run: runs a scenario: a fleet of vehicles stepped in lockstep on one
 * simulated clock, faults, sampling at the publish rate, the log, DDS
 * publication and commands, real-time pacing, and a clean stop on request. */
#ifndef TWP_RUN_H
#define TWP_RUN_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "tiltwin.h"
#include "tw_dds.h"
#include "twb_service.h"
#include "twp_vehicle.h"

/* twp_run results: also the process exit status. */
#define TWP_RUN_OK 0
#define TWP_RUN_FAILED 1   /* the simulation or DDS failed */
#define TWP_RUN_BADINPUT 2 /* a bad file or argument */

/* Called for every sample as published (state after faults; st is NULL when
 * the state sample was dropped or is being delayed) with the vehicle. */
typedef void twp_sample_fn(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr,
                           const twp_vehicle *v);
/* Called for a delayed state sample when it is published, at t_ns (ns, simulated) after its
 * sample time: what a subscriber receives late. */
typedef void twp_late_fn(void *user, const tiltwin_ChassisState *st, int64_t t_ns);

typedef struct twp_run_opts {
  const char *scenario;            /* scenario file */
  const char *const *more;         /* further scenario files run beside it on the same clock
                                      (same step and rate; distinct vehicle ids), or NULL */
  int n_more;                      /* entries in more */
  const char *chassis;             /* chassis file replacing the scenario's, or NULL */
  const char *log_path;            /* JSON-lines log, or NULL for none */
  int use_dds;                     /* publish and subscribe */
  tw_dds_opts dds;                 /* domain, configuration, tag */
  int realtime;                    /* 1: pace simulated time to the wall clock */
  double rate;                     /* Hz, publish rate; 0: the scenario's */
  int fleet;                       /* vehicles; 0: the scenario's */
  double duration;                 /* s per vehicle; <= 0: the scenario's */
  int have_seed;                   /* 1: seed replaces the scenario's */
  uint64_t seed;
  volatile sig_atomic_t *stop;     /* becomes non-zero to stop cleanly; may be NULL */
  twp_sample_fn *on_sample;        /* may be NULL */
  twp_late_fn *on_late;            /* may be NULL */
  void *user;                      /* for on_sample and on_late */
  twb_service *service;            /* systemd's protocol: READY once running, watchdog pings from
                                      the loop, STOPPING on a stop; NULL: none */
} twp_run_opts;

typedef struct twp_run_stats {
  double sim_time;       /* s, simulated (global clock) */
  double wall_time;      /* s */
  long long steps;       /* vehicle steps taken, all vehicles */
  long long samples;     /* state samples published */
  int tipped;            /* vehicles that tipped over */
} twp_run_stats;

/* Defaults: no log, DDS on (tw_dds_opts_default), real time, scenario values. */
void twp_run_opts_default(twp_run_opts *o);

/* Runs o->scenario to its end or until *o->stop. Returns TWP_RUN_OK,
 * TWP_RUN_BADINPUT or TWP_RUN_FAILED with a one-line reason in err; stats
 * (may be NULL) says what was done. */
int twp_run(const twp_run_opts *o, twp_run_stats *stats, char *err, size_t errlen);

#endif
