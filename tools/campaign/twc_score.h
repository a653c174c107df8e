/* twc_score: one run's outcome (what tws_run measured, carried from a worker
 * to the parent as one text line) and its scores against the plant's truth:
 * which alert kinds its fault should raise (docs/campaigns.md), detected or
 * missed, detection latency, false alerts, the lead of a tip-over alert. */
#ifndef TWC_SCORE_H
#define TWC_SCORE_H

#include <stddef.h>
#include <stdint.h>

#include "twc_gen.h"
#include "tws_score.h"

#define TWC_LINE_MAX 2048

/* Outcome fields, all doubles (NaN: did not happen); the worker's line and
 * runs.csv carry them in this order under twc_out_name(i). */
enum {
  TWC_O_TIPPED, TWC_O_TIP_T, TWC_O_CROSS_T, TWC_O_INEVITABLE_T, TWC_O_PEAK_TILT, TWC_O_FAULT_BITS,
  TWC_O_FAULT_START, TWC_O_FAULT_END, TWC_O_DEM_MIN, TWC_O_IMMINENT_T, TWC_O_IMMINENT_LAST_T,
  TWC_O_IMMINENT_TTT, /* s, the time to tip the first TIP_IMMINENT's estimate predicted */
  TWC_O_RAISED, /* + kind */
  TWC_O_BEFORE = TWC_O_RAISED + TWMON_NKINDS,
  TWC_O_AFTER = TWC_O_BEFORE + TWMON_NKINDS, /* s, first raise of the kind at or after the fault */
  TWC_O_MARGIN_RMS = TWC_O_AFTER + TWMON_NKINDS,
  TWC_O_LOADED, TWC_O_SIM_T, TWC_O_ESTIMATES, TWC_O_REJECTED,
  /* dds mode only (NaN in inproc): the vehicles, the network or process
   * fault as applied (s on the plants' clock), per STALE kind the vehicles
   * raising it from the fault's start on (a bit per vehicle id), their first
   * raise_t and last clear_t (s, data times), raises never cleared; the
   * alert events (alert_id, state) in the log, those the late reader got,
   * in the log only, in the reader only, and repeated in either */
  TWC_O_VEHICLES, TWC_O_DIST_START, TWC_O_DIST_END,
  TWC_O_STALE, /* + 4 * (kind - STALE_PLANT): vehicles, first raise, last clear, open */
  TWC_O_LOGGED = TWC_O_STALE + 8, TWC_O_LATE, TWC_O_LOST, TWC_O_EXTRA, TWC_O_DOUBLED,
  TWC_O_DROPPED, /* TIP_*, DIVERGENCE alerts active at the fault's start, cleared during it or 1 s after */
  TWC_O_ALERT_N, /* a tip-over's estimates from its first TIP_IMMINENT to the crossing (inproc mode) */
  TWC_O_ALERT_WITHIN, /* ... whose time to tip is within 25 % of their own remaining time */
  TWC_O_ALERT_ERR, /* 1, the median of their time to tip over that, less 1 */
  TWC_NOUT
};
#define TWC_S_VEHICLES 0 /* offsets within a STALE kind's four */
#define TWC_S_FIRST 1
#define TWC_S_CLEAR 2
#define TWC_S_OPEN 3

#define TWC_OK 0
#define TWC_FAILED 1  /* tws_run failed: the error column says why */
#define TWC_CRASHED 2 /* its worker died */

typedef struct twc_outcome {
  int status;             /* TWC_OK, TWC_FAILED, TWC_CRASHED */
  double f[TWC_NOUT];
  char error[256];        /* why it failed, no commas or newlines */
} twc_outcome;

/* Scores of one run, derived from its spec cell and outcome. */
typedef struct twc_scores {
  uint32_t expected;      /* alert kinds that reveal the fault (bit k: kind k); 0: undetectable or none */
  int detected;           /* 1 an expected kind was raised at or after the fault's start, 0 missed, -1 n/a */
  double latency;         /* s, from the truth's fault start to the first expected alert; NaN */
  uint32_t false_alerts[TWMON_NKINDS]; /* raised before the fault (or in a fault-free run) without cause */
  double nominal_time;    /* s, fault-free driving the false alerts are counted over */
  int imminent_caught;    /* tip-over: 1 TIP_IMMINENT before the CoM crossed the axis, 0 not, -1 no tip */
  double lead_cross;      /* s, the last TIP_IMMINENT before the crossing to the crossing; NaN */
  double lead_inevitable; /* s, first TIP_IMMINENT before (> 0) the tip became inevitable; NaN */
  double ttt_error;       /* 1, the first TIP_IMMINENT's predicted time to tip over the true one (from
                             it to the crossing), less 1 (+0.25: 25 % late); NaN unless it came before */
  uint32_t dist_expect[2]; /* dds: vehicles (bit per id) the run's network or process fault should
                              make STALE_PLANT [0] and STALE_TWIN [1] (docs/campaigns.md) */
  int dist_detected;       /* 1 every expected vehicle raised its expected kinds, 0 not, -1 none expected */
  int dist_cleared;        /* 1 every STALE raised from the fault on cleared, 0 not, -1 none raised */
  uint32_t dist_stray;     /* vehicles with a STALE kind not expected of them */
} twc_scores;

const char *twc_out_name(int i);

/* The outcome of a finished tws_run (rc 0: v is its one vehicle, NULL when it had none). */
void twc_outcome_from(twc_outcome *o, int rc, const tws_vehicle *v, const tws_result *r, const char *err);

/* One line (no newline) "RUN STATUS F0 ... FN-1 ERROR" into buf. Returns 0 or -1 (too long). */
int twc_outcome_format(size_t run, const twc_outcome *o, char *buf, size_t len);
/* Parses such a line. Returns 0 or -1 (malformed). */
int twc_outcome_parse(const char *line, size_t *run, twc_outcome *o);

/* Alert kinds fault ft should raise (docs/campaigns.md); 0: none can reveal it. */
uint32_t twc_expected(const twc_fault *ft);

/* The vehicles (bit per id) run r's network or process fault should make
 * STALE_PLANT (expect[0]) and STALE_TWIN (expect[1]), under cfg's limits. */
void twc_dist_expect(const twc_spec *s, const twc_run *r, const twmon_config *cfg, uint32_t expect[2]);

/* Scores run r of spec s from its outcome, under the monitor config of its sweep value. */
void twc_score_run(const twc_spec *s, const twc_run *r, const twc_outcome *o, twc_scores *sc);

/* The monitor configuration of run r (its sweep value on the defaults). */
twmon_config twc_run_config(const twc_spec *s, const twc_run *r);

#endif
