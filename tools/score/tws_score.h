/* tws_score: runs scenarios through the plant, the twin's engine and the
 * monitor's core in one process, on the plant's simulated clock (no DDS,
 * deterministic), and scores each vehicle's alerts and estimates against the
 * plant's truth: what tiltwin-score prints and what a campaign is made of. */
#ifndef TWS_SCORE_H
#define TWS_SCORE_H

#include <stddef.h>
#include <stdint.h>

#include "twmon_alert.h"
#include "twmon_core.h"

/* One vehicle's score. Times are s of simulated time; NaN when the event did
 * not happen. */
typedef struct tws_vehicle {
  uint32_t vehicle_id;
  int tipped;              /* 1 when the plant's tilt passed its tipover angle */
  double tip_t;            /* s, when it did */
  double cross_t;          /* s, the CoM over the tilt axis: start of the last stretch of
                              negative true static margin before the tip-over (followed
                              while the roll is below TWM_FOOTPRINT_ROLL_MAX) */
  double inevitable_t;     /* s, the tip-over became inevitable: start of the last stretch of
                              negative true dynamic energy margin before it */
  double peak_tilt;        /* rad, largest |true tilt| */
  uint32_t raised[TWMON_NKINDS]; /* alerts raised, by kind */
  double first_raise_t[TWMON_NKINDS]; /* s, the first raise of each kind */
  double imminent_ttt;     /* s, time_to_tip of the estimate that raised the first TIP_IMMINENT */
  double over_t;           /* s, the first estimate whose dynamic energy margin is negative (the twin
                              sees energy to tip over) */
  double imminent_last_t;  /* s, the last TIP_IMMINENT raise at or before cross_t (the lead's) */
  uint32_t alert_n;        /* estimates from the first TIP_IMMINENT raise to cross_t (a tip-over's only;
                              at most TWS_ALERT_MAX scored) */
  uint32_t alert_tips;     /* ... whose prediction tips over */
  uint32_t alert_within;   /* ... whose time to tip is within 25 % of the true remaining time */
  double alert_err_median; /* 1, median of (time_to_tip / true remaining time - 1) over those that tip */
  uint64_t compared;       /* estimates compared with the truth of their sample */
  uint64_t same_loaded;    /* ... with the same set of loaded wheels */
  uint64_t margin_n;       /* ... whose static margins are both finite, roll below TWM_FOOTPRINT_ROLL_MAX */
  double margin_sumsq;     /* m^2, sum of squared static margin errors (twin - truth) */
  double margin_max;       /* m, largest |error| */
  uint64_t margin_same_n;  /* ... of them with the same loaded wheels as the truth */
  double margin_same_sumsq; /* m^2, their sum of squared errors: the polygon's own error, not the
                               jump of a wheel classed differently near a contact threshold */
  uint64_t light_n;        /* estimates whose loaded wheels differ from the truth's only by wheels the
                              truth loads with less than the twin's threshold (TWM_EST_LOAD_FRACTION
                              m g / 4) and the twin takes for unloaded: the two thresholds, not a misread */
  double light_sumsq;      /* m^2, the squared static margin errors of those scored (of margin_sumsq) */
  uint32_t fault_bits;     /* every PlantTruth.active_faults bit seen (bit k: fault kind k) */
  double fault_start_t;    /* s, the first sample with a fault active; NaN: none */
  double fault_end_t;      /* s, the first sample after it with none active; NaN: active to the end */
  uint32_t raised_before_fault[TWMON_NKINDS]; /* alerts raised before fault_start_t (all, without a fault) */
  double first_after_fault_t[TWMON_NKINDS];   /* s, sample time the first alert of each kind was raised
                                                 at or after fault_start_t; NaN */
  double dem_min;          /* J, lowest true dynamic energy margin before fault_start_t; INFINITY: none */
} tws_vehicle;

/* Most estimates between the first TIP_IMMINENT and the crossing scored per
 * vehicle (10 s at 100 Hz). */
#define TWS_ALERT_MAX 1000

typedef struct tws_opts {
  const char *const *scenarios; /* run beside each other on one clock, as tiltwin-plant runs them */
  int n_scenarios;
  double duration;              /* s per vehicle; <= 0: the scenarios' */
  int have_seed;
  uint64_t seed;
  const twmon_config *monitor;  /* thresholds; NULL: twmon_config_default() */
} tws_opts;

typedef struct tws_result {
  size_t n;                     /* vehicles */
  tws_vehicle *v;               /* sorted by id; owned, tws_result_free */
  uint64_t estimates, rejected, model_errors;
  double sim_time;              /* s */
} tws_result;

/* Runs o and scores it into *r. Returns 0, 2 (a bad scenario file, or
 * scenarios whose tyres slide beside others whose tyres grip, which one
 * twin cannot serve: err says why) or another non-zero value (the plant, the engine or the monitor
 * failed; err says which). r is always safe to free afterwards. */
int tws_run(const tws_opts *o, tws_result *r, char *err, size_t errlen);

void tws_result_free(tws_result *r);

/* Scoring streams that ran elsewhere (tiltwin-campaign's dds mode reads the
 * plant's log and the monitor's alert log) by the rules tws_run applies:
 * feed each vehicle's truth in time order and the alerts with the time each
 * was raised. Opaque; tws_tracker_create returns NULL when out of memory. */
typedef struct tws_tracker tws_tracker;
tws_tracker *tws_tracker_create(void);
void tws_tracker_destroy(tws_tracker *t);

/* One truth sample; tipped 1 from the sample the plant saw the tip-over on
 * (its "tipover" event). Later samples of a tipped vehicle are ignored.
 * Returns 0 or TWB_ENOMEM. */
int tws_track_truth(tws_tracker *t, const tiltwin_PlantTruth *tr, int tipped);

/* An alert event (a clear counts for nothing), raised at now (s on the
 * plant's clock). Returns 0 or TWB_ENOMEM. */
int tws_track_alert(tws_tracker *t, const tiltwin_Alert *a, double now);

/* A fault outside the plant (the network, a process) from start (s): alerts
 * raised from then on are not counted as raised before a fault (the
 * earliest start given wins). */
void tws_track_outage(tws_tracker *t, double start);

/* The vehicles so far, sorted by id, into *r (free with tws_result_free; the
 * engine's counters and sim_time stay 0). Returns 0 or TWB_ENOMEM. */
int tws_tracker_result(const tws_tracker *t, tws_result *r);

/* The lead of TIP_IMMINENT before the CoM crossed the axis (s), the true
 * time left at the first TIP_IMMINENT (s), the rms static margin error (m)
 * and the share of samples with the same loaded wheels (1); NaN when the
 * run has nothing to measure it on. */
double tws_lead(const tws_vehicle *v);
/* s, first TIP_IMMINENT after (> 0) or before (< 0) the tip became inevitable; NaN */
double tws_after_inevitable(const tws_vehicle *v);
double tws_true_ttt(const tws_vehicle *v);
double tws_margin_rms(const tws_vehicle *v);

/* The rms over the samples with the same loaded wheels as the truth; NaN
 * when there are none. */
double tws_margin_rms_same(const tws_vehicle *v);
double tws_loaded_share(const tws_vehicle *v);
/* The share of the squared static margin error that light_n's samples make (0..1; NaN: no error at all). */
double tws_margin_light_share(const tws_vehicle *v);

#endif
