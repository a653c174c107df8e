/* twmon_core: the monitor's pure logic, no DDS. Per vehicle it keeps the
 * twin's recent predictions, measures the plant's tilt against them, and
 * runs the alert state machines (TIP_WARNING, TIP_IMMINENT, DIVERGENCE,
 * STALE_PLANT, STALE_TWIN); every raise and clear goes through one emit
 * callback that records it (log, topic) before it counts. */
#ifndef TWMON_CORE_H
#define TWMON_CORE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "tiltwin.h"
#include "tw_shard.h"
#include "tw_validate.h"
#include "twmon_alert.h"

/* Thresholds and times; docs/monitor.md gives the reason for each default. */
typedef struct twmon_config {
  uint32_t monitor_id;     /* written into every alert */
  tw_shard shard;          /* the vehicles monitored (count 0: every vehicle): the readers' partitions,
                              tiltwin-monitor --shard; the core sees no others */
  double dem_warn;         /* J, TIP_WARNING when dyn_energy_margin falls below */
  double dem_clear;        /* J, ... clears only when it is back above (>= dem_warn) */
  double fa_warn;          /* N m, TIP_WARNING when fa_measure falls below */
  double fa_clear;         /* N m, ... clears only when it is back above (>= fa_warn) */
  double warn_hold;        /* s, the energy margin must stay below its threshold this long to raise */
  double fa_hold;          /* s, the force-angle measure must stay below its threshold this long to raise */
  double warn_clear_hold;  /* s, and above its clear threshold this long to clear */
  double tip_horizon;      /* s, TIP_IMMINENT when the twin predicts a tip within min(this, its horizon) */
  double tip_clear_hold;   /* s, no tip predicted this long before TIP_IMMINENT clears */
  double div_angle;        /* rad, DIVERGENCE when |tilt residual| exceeds this ... */
  double div_rate;         /* rad/s, ... or |gyro - the attitude's own rate| exceeds this ... */
  double div_time;         /* s, ... continuously this long */
  double div_clear_frac;   /* 1, clears when both residuals are below this fraction of their thresholds ... */
  double div_clear_time;   /* s, ... continuously this long */
  double div_lead;         /* s, residuals compare a state with the prediction made at least this long before */
  double div_tau;          /* s, time constant of the low-pass on the residuals DIVERGENCE looks at (0: raw) */
  double div_impact;       /* m/s^3, a ground impact: the specific force jumping faster than this between two
                              states; predictions made before it are not compared and the tilt residual
                              restarts (0: never) */
  double stale_plant;      /* s, STALE_PLANT when a vehicle's state is older than this (sweep) */
  double stale_twin;       /* s, STALE_TWIN when its estimate is older than this (sweep) */
  uint32_t alert_keep;     /* cleared alerts kept on the topic and in the log, at most (the window) */
  double alert_keep_age;   /* s, ... each for less than this after its clear */
  uint32_t log_slack;      /* lines, the log is compacted when it holds more than this (and more
                              than it must keep) beyond the records it must keep */
  double evict_after;      /* s, a vehicle with no state or estimate for this long is forgotten,
                              its active alerts cleared first (twmon_evict) */
} twmon_config;

/* The defaults of docs/monitor.md (the 18 t ecolog570d-class chassis, 100 Hz data, the contract's deadlines). */
twmon_config twmon_config_default(void);

#define TWMON_KEEP_MAX 1000000     /* largest alert_keep */
#define TWMON_SLACK_MAX 100000000  /* largest log_slack */

/* Checks ranges and orderings (clear beyond warn, times >= 0, ...). Returns 0,
 * or TWB_EINVAL with the option name and problem in err. */
int twmon_config_check(const twmon_config *cfg, char *err, size_t errlen);

/* Records one alert event (raise or clear): returns 0 when it is durably
 * recorded; a TWB_E* code (any non-zero) means it did not happen and is
 * retried later. */
typedef int (*twmon_emit_fn)(void *ud, const tiltwin_Alert *a);

typedef enum twmon_source { TWMON_SRC_PLANT, TWMON_SRC_TWIN } twmon_source;

/* Running statistics of a signed quantity. */
typedef struct twmon_running {
  uint64_t n;     /* samples */
  double sum;     /* sum of values, unit of the quantity */
  double sumsq;   /* sum of squares */
  double max_abs; /* largest |value| */
} twmon_running;

typedef struct twmon_stats {
  uint64_t states;                         /* accepted ChassisState samples */
  uint64_t states_rejected[TW_VAL_COUNT];  /* rejected, by tw_validate result */
  uint64_t plant_restarts;                 /* seq back to 1 with time going back, or a clock re-based back */
  uint64_t estimates;                      /* accepted TwinEstimate samples */
  uint64_t estimates_rejected[TW_VAL_COUNT]; /* rejected, by tw_validate_estimate result */
  uint64_t estimates_after_leave;          /* estimates of a vehicle that had left the fleet: ignored */
  uint64_t outside_shard;                  /* samples of vehicles outside cfg.shard: ignored */
  uint64_t twin_handovers;                 /* a vehicle's estimates from another writer than its last ones
                                              (a standby taking over, a primary taking back, a twin restarted) */
  uint64_t handover_repeats;               /* estimates of the state the vehicle's last accepted one answered, from
                                              another writer: both twins of a shard around a handover; ignored */
  uint64_t evicted;                        /* vehicles forgotten after evict_after of silence */
  uint64_t truths;                         /* PlantTruth samples (validation mode) */
  uint64_t raised[TWMON_NKINDS];           /* alerts raised, by kind */
  uint64_t cleared[TWMON_NKINDS];          /* alerts cleared, by kind */
  uint64_t emit_failures;                  /* events the emit callback refused (retried) */
  uint64_t impacts;                        /* ground impacts (div_impact): tilt residual restarted */
  twmon_running res_angle;                 /* rad, measured minus predicted tilt */
  twmon_running res_rate;                  /* rad/s, measured minus predicted tilt rate */
  twmon_running res_angle_lp;              /* rad, the same low-passed (div_tau) */
  twmon_running res_rate_lp;               /* rad/s, the same low-passed (div_tau) */
  twmon_running res_kin_lp;                /* rad/s, RMS of |gyro - attitude's rate| over the low-pass (div_tau) */
  twmon_running val_axis_angle;            /* rad, angle between twin and true tilt axis */
  twmon_running val_axis_dist;             /* m, distance between the axes, each relative to its CoM */
  twmon_running val_margin;                /* m, twin minus true static margin */
  uint64_t val_compared;                   /* estimates compared with the truth */
  uint64_t val_same_axis;                  /* ... naming the same axis wheels (the axis stats) */
} twmon_stats;

typedef struct twmon twmon; /* opaque */

/* A monitor with a copy of cfg (assumed checked) and the emit callback.
 * NULL when out of memory. Destroy with twmon_destroy. */
twmon *twmon_create(const twmon_config *cfg, twmon_emit_fn emit, void *ud);
void twmon_destroy(twmon *m);

/* Replays one record of the alert log at start: the next alert id follows the
 * largest seen; a RAISED record without its CLEARED one becomes that
 * vehicle's active alert of that kind again (so it is cleared with the same
 * id, not raised twice). Returns 0 or TWB_ENOMEM / TWB_EINVAL (bad kind). */
int twmon_restore(twmon *m, const tiltwin_Alert *a);

/* One ChassisState received at monotonic time now_ns (ns >= 0, arrival
 * clock for staleness, pace and eviction). Validates it
 * (tw_validate_state_at with the vehicle's state clock; a state with seq 1
 * whose time goes back is a plant restart, checked as a first sample), and
 * for an accepted one clears STALE_PLANT, measures the tilt and its residual
 * and steps DIVERGENCE; one whose time went back (a restart) drops the
 * vehicle's history. A state of a vehicle that left brings it back (a new
 * run). A state of a vehicle outside cfg.shard is ignored and counted
 * (st.outside_shard), as are estimates and truths. Returns 0, TWB_EREJECTED (counted by tw_val_result in the stats;
 * detail gets the reason, led by tw_val_name), or TWB_ENOMEM; *first (may
 * be NULL) is 1 when this vehicle had not yet had a rejection of that kind
 * (log it once). */
int twmon_on_state(twmon *m, const tiltwin_ChassisState *s, int64_t now_ns, int *first, char *detail,
                   size_t detail_len);

/* One TwinEstimate received at monotonic time now_ns: checks it
 * (tw_validate_estimate_at with the vehicle's estimate clock: finite
 * margins, unit axis, ordered finite trajectory of at most MAX_PRED points,
 * its time against the vehicle's previous accepted estimate), clears
 * STALE_TWIN, keeps its prediction and steps TIP_WARNING and TIP_IMMINENT at
 * data time e->t_ns. An estimate of a vehicle that left the fleet (its last
 * ones arrive after its state's dispose) is ignored and counted: a vehicle
 * that left raises nothing. Returns 0, TWB_EREJECTED (counted by
 * tw_val_result; detail, when not NULL, gets the reason the first time this
 * vehicle has an estimate rejected for it and is empty after that: log it
 * when not empty), or TWB_ENOMEM. */
int twmon_on_estimate(twmon *m, const tiltwin_TwinEstimate *e, int64_t now_ns, char *detail, size_t detail_len);

/* twmon_on_estimate for an estimate written by `writer` (an opaque id: the
 * DDS publication handle; 0: unknown, as twmon_on_estimate). One with the
 * data time of the vehicle's last accepted estimate from another writer than
 * that one's is the primary and the standby answering the same state at a
 * handover, not bad input: ignored and counted (st.handover_repeats), 0
 * returned. Returns as twmon_on_estimate. */
int twmon_on_estimate_from(twmon *m, const tiltwin_TwinEstimate *e, uint64_t writer, int64_t now_ns, char *detail,
                           size_t detail_len);

/* One PlantTruth (validation mode): compared with the twin's estimate made
 * from the same seq, whichever of the two comes second, once the state of
 * that seq has been accepted too (its attitude turns the truth's world frame
 * into the twin's heading-free frame). A truth of a vehicle that left is
 * ignored. */
void twmon_on_truth(twmon *m, const tiltwin_PlantTruth *t);

/* The source of vehicle_id stopped (missed deadline, writer not alive):
 * raises its STALE alert when the vehicle has had data from that source and
 * its newest is older than the stale limit (a status read after fresh data
 * arrived is about the past and raises nothing). */
void twmon_source_lost(twmon *m, uint32_t vehicle_id, twmon_source src, int64_t now_ns);

/* The writer (an opaque id: the DDS publication handle) of the vehicle's last
 * accepted sample from src, so a lost writer can be traced to its vehicles;
 * an estimate from another writer than the vehicle's last counts a handover. */
void twmon_note_writer(twmon *m, uint32_t vehicle_id, twmon_source src, uint64_t writer);

/* Writer `writer` of src lost its liveliness: every vehicle whose last sample
 * from src came from it (and is older than the stale limit) goes stale now. */
void twmon_writer_lost(twmon *m, twmon_source src, uint64_t writer, int64_t now_ns);

/* Raises STALE for every vehicle whose last data of a source is older than
 * its stale threshold at monotonic time now_ns. */
void twmon_sweep_stale(twmon *m, int64_t now_ns);

/* The vehicle left (instance disposed): its active alerts are cleared and it
 * is forgotten; for evict_after its estimates are ignored (a state brings it
 * back). One whose clear could not be recorded stays until it leaves again. */
void twmon_vehicle_left(twmon *m, uint32_t vehicle_id);

/* At monotonic time now_ns: forgets every vehicle that has had no state or
 * estimate (accepted or not) for more than evict_after s, after clearing
 * its active alerts (reason "vehicle evicted: ..."); one whose clear could
 * not be recorded stays and is tried again on the next call. Vehicles that
 * left longer ago are forgotten too. Returns the number of vehicles
 * forgotten. */
size_t twmon_evict(twmon *m, int64_t now_ns);

/* Vehicles known, and one console line for the i-th (sorted by id), NUL-
 * terminated in buf; *has_alert (may be NULL) is 1 when it has an active
 * alert. Returns 0, or TWB_EINVAL when i is out of range. */
size_t twmon_vehicle_count(const twmon *m);
/* Slots of the vehicle table: the memory it holds (it grows with the
 * vehicles known at once and is reused after they are forgotten). */
size_t twmon_vehicle_capacity(const twmon *m);
int twmon_view_line(const twmon *m, size_t i, char *buf, size_t buflen, int *has_alert);

/* Active alerts of one kind over all vehicles. */
size_t twmon_active_count(const twmon *m, int kind);

const twmon_stats *twmon_get_stats(const twmon *m);

/* Multi-line summary: counters, alerts per kind, residual and validation stats. */
void twmon_summary_print(const twmon *m, FILE *f);

#endif
