/* twmon_internal: what the files of the monitor core share (the per-vehicle
 * record, the monitor object, the steps one file calls in another); callers
 * outside the core use twmon_core.h. */
#ifndef TWMON_INTERNAL_H
#define TWMON_INTERNAL_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "twmon_core.h"
#include "twmon_hyst.h"

#define TWMON_NS_PER_S 1e9
/* s: the IMU consistency residual compares the mean of two gyro readings with
 * the attitude's change between them, exact for a rate that varies linearly;
 * the tyre roll mode (up to 3.4 Hz, 0.4 rad/s over rough ground) leaves an
 * error of about (2 pi f dt)^2 / 12 of its amplitude: 0.002 rad/s at 10 ms,
 * 0.04 at 50 ms, 0.15 (the threshold) at 100 ms. Longer gaps (lost samples)
 * give no residual. */
#define TWMON_IMU_MAX_GAP 0.05
#define TWMON_RING 6     /* predictions kept per vehicle (decimated to div_lead / 4 apart) */
#define TWMON_ATT_RING 8 /* attitudes of the last accepted states, to bring a truth into Gl */

/* One kept prediction of the twin. */
typedef struct twmon_pred {
  int64_t t_ns;                              /* ns, time of the state it was made from */
  double axis_dir[3];                        /* unit critical axis in Gl */
  double ground[3];                          /* unit normal (Gl) of the ground it was made on */
  double horizon;                            /* s */
  uint32_t n;                                /* points used */
  tiltwin_TiltPoint pts[tiltwin_MAX_PRED];   /* t s, angle rad, rate rad/s */
} twmon_pred;

typedef struct twmon_slot {
  twmon_hyst h;       /* active flag and pending timer */
  uint64_t id;        /* alert_id while active */
  int64_t raise_t_ns; /* ns, data time of the raise */
} twmon_slot;

/* The twin's last estimate, what validation and the view need of it. */
typedef struct twmon_est_summary {
  bool valid;
  uint64_t state_seq;
  double axis_point[3], axis_dir[3], com[3]; /* m, 1, m in Gl (heading-free, origin at O) */
  unsigned axis_pair;                        /* bit set of the axis wheels */
  double static_margin;                      /* m */
  double dem;                                /* J */
  double fa;                                 /* N m */
  double time_to_tip;                        /* s after the estimate's time; NaN when it predicts no tip */
} twmon_est_summary;

typedef struct twmon_truth_summary {
  bool valid;
  uint64_t seq;
  double axis_point[3], axis_dir[3], com[3]; /* m, 1, m in G */
  unsigned axis_pair;                        /* bit set of the axis wheels */
  double static_margin;                      /* m */
} twmon_truth_summary;

/* A first-order low-pass of up to three residuals in data time (DIVERGENCE's). */
typedef struct twmon_lowpass {
  bool have;
  int64_t t_ns; /* ns, data time of the last residual */
  double x[3];
} twmon_lowpass;

typedef struct twmon_vehicle {
  uint32_t id;
  bool have_state, have_est;
  int64_t state_t_ns, est_t_ns;      /* ns, data time of the last accepted sample */
  int64_t state_rx_ns, est_rx_ns;    /* ns, monotonic arrival of the last accepted sample */
  tw_val_clock clock[2];             /* by twmon_source: what the validator keeps of their times */
  int64_t heard_ns;                  /* ns, monotonic arrival of its last state or estimate, accepted or
                                        not (eviction); INT64_MIN: none since the monitor started */
  uint32_t rejected_seen[2];         /* by twmon_source: bit per tw_val_result already reported */
  uint64_t writer[2];                /* opaque writer id of the last sample, by twmon_source */
  bool have_tilt;
  double tilt, tilt_rate;            /* rad, rad/s: measured about the last estimate's axis */
  bool have_pred_tilt;
  double pred_tilt;                  /* rad, the tilt predicted for the last state's time (DIVERGENCE's
                                        comparison, made div_lead before it) */
  twmon_pred ring[TWMON_RING];
  int ring_n, ring_head;             /* head: index of the newest */
  twmon_est_summary est;
  twmon_truth_summary truth;
  uint64_t compared_seq;             /* last seq validated, 0: none */
  twmon_lowpass lp_pred;             /* rad, rad/s: tilt and rate residuals against the predictions */
  twmon_lowpass lp_imu;              /* rad^2/s^2: squared norm of the gyro minus the attitude's own rate */
  bool have_imu;
  int64_t imu_t_ns;                  /* ns, data time of the last state's IMU reading */
  double imu_q[4], imu_gyro[3];      /* its att_q and gyro (rad/s, O axes) */
  double imu_f[3];                   /* its specific force (m/s^2, O axes) */
  int64_t impact_ns;                 /* ns, data time of the last ground impact (div_impact); 0: none */
  bool lp_restart;                   /* the tilt residual's low-pass starts at 0 with its next residual */
  double ground[3];                  /* unit normal (Gl): the ground the last estimate that showed one
                                        showed (twmon_ground_normal) */
  bool have_ground;                  /* an estimate has shown the ground */
  uint64_t att_seq[TWMON_ATT_RING];  /* seq of the state each attitude came from, 0: none */
  double att_q[TWMON_ATT_RING][4];   /* its att_q (O -> G) */
  twmon_slot slot[TWMON_NKINDS];
  twmon_hyst dem_low, fa_low;        /* TIP_WARNING's two detectors: below threshold since (never set active) */
} twmon_vehicle;

/* A vehicle that left the fleet (its instance disposed), kept for
 * evict_after so that its last estimates, still on the way, raise nothing. */
typedef struct twmon_gone {
  uint32_t id;
  int64_t rx_ns; /* ns, monotonic arrival of its last sample */
} twmon_gone;

struct twmon {
  twmon_config cfg;
  twmon_emit_fn emit;
  void *ud;
  uint64_t next_id;
  twmon_vehicle **v; /* sorted by id */
  size_t n, cap;
  twmon_gone *gone;  /* unordered */
  size_t ngone, cap_gone;
  int64_t now_ns;    /* ns, the latest monotonic time given by a caller; INT64_MIN before */
  tw_val_limits lim;
  twmon_stats st;
};

/* What an alert event says: value, threshold and reason. */
typedef struct twmon_alert_msg {
  double value;     /* unit by kind (docs/topics.md) */
  double threshold; /* same unit */
  char reason[161];
} twmon_alert_msg;

/* s to ns, rounded. */
static inline int64_t twmon__s_to_ns(double s)
{
  return (int64_t)llround(s * TWMON_NS_PER_S);
}

/* twmon_core.c: the vehicle `id`, or NULL when unknown; ... or a new one
 * (NULL when out of memory). */
twmon_vehicle *twmon__lookup(const twmon *m, uint32_t id);
twmon_vehicle *twmon__get_or_add(twmon *m, uint32_t id);

/* twmon_core.c: the record a sample of vehicle `id` goes to: the known one;
 * for a vehicle that left less than evict_after ago NULL with *gone (may be
 * NULL) set, or with `revive` (a state: a new run) a new one; else a new
 * one. NULL (and *gone false) when out of memory. */
twmon_vehicle *twmon__for_sample(twmon *m, uint32_t id, bool revive, bool *gone);

/* True when vehicle id is of the monitored shard (cfg.shard); a sample of
 * another is counted (st.outside_shard) and to be ignored. */
bool twmon__serves(twmon *m, uint32_t id);

/* twmon_core.c: counts rejection r of a sample of v from src; true when v
 * had none of that kind from src yet (report it once). */
bool twmon__rejected(twmon *m, twmon_vehicle *v, twmon_source src, tw_val_result r);

/* twmon_event.c: raises `kind` for v with the next id at data time t_ns (the
 * slot turns active only once recorded); clears v's active `kind` (same id
 * and raise time); records whichever transition ev says is due. */
void twmon__raise(twmon *m, twmon_vehicle *v, int kind, int64_t t_ns, const twmon_alert_msg *msg);
void twmon__clear(twmon *m, twmon_vehicle *v, int kind, int64_t t_ns, const twmon_alert_msg *msg);
void twmon__transition(twmon *m, twmon_vehicle *v, int kind, twmon_hyst_event ev, int64_t t_ns,
                       const twmon_alert_msg *msg);

/* twmon_stale.c: a sample of src accepted at data time t_ns, arrival now_ns
 * (ns), the previous one having arrived at prev_rx: clears src's STALE alert. */
void twmon__clear_stale(twmon *m, twmon_vehicle *v, twmon_source src, int64_t t_ns, int64_t now_ns,
                        int64_t prev_rx);

/* twmon_stale.c: an estimate accepted at data time t_ns (ns; arrival now_ns,
 * the previous at prev_rx) clears STALE_TWIN when it is at most stale_twin
 * behind v's newest state and raises it when it is further behind: a twin
 * that publishes but has fallen behind its plant (a backlog after a hang,
 * an overloaded host) tells the machine's past. Without states every
 * estimate is current. */
void twmon__estimate_lag(twmon *m, twmon_vehicle *v, int64_t t_ns, int64_t now_ns, int64_t prev_rx);

/* twmon_divergence.c: keeps e's prediction (decimated); compares the accepted
 * state s with the prediction made div_lead before it and steps DIVERGENCE. */
void twmon__ring_push(twmon *m, twmon_vehicle *v, const tiltwin_TwinEstimate *e);
void twmon__step_divergence(twmon *m, twmon_vehicle *v, const tiltwin_ChassisState *s);

/* twmon_truth.c: axis wheels (two indices 0..3) as a bit set, 0 when out of
 * range; keeps the attitude of an accepted state; compares v's estimate with
 * its truth once both and that state's attitude are there (once per seq). */
unsigned twmon__wheel_pair(const uint8_t w[2]);
void twmon__keep_attitude(twmon_vehicle *v, const tiltwin_ChassisState *s);
void twmon__compare_truth(twmon *m, twmon_vehicle *v);

/* twmon_report.c: adds x to the running statistics r. */
void twmon__run_add(twmon_running *r, double x);

#endif
