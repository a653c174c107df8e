/* twt_engine: the twin's per-vehicle pipeline, without DDS: a validated
 * ChassisState in, a TwinEstimate out (estimated contacts, support polygon,
 * tilt axis, margins, tilt prediction). tiltwin-twin is DDS glue
 * around it; tests and benchmarks drive it directly. */
#ifndef TWT_ENGINE_H
#define TWT_ENGINE_H

#include <stdint.h>
#include <stdio.h>

#include "tiltwin.h"
#include "tw_validate.h"
#include "twm_types.h"

typedef struct twt_config {
  double horizon;    /* s, prediction horizon (default 3.0) */
  int nout;          /* trajectory samples, 2..64 (default 31: every 0.1 s over 3 s) */
  int method;        /* TWM_TILT_RK (default: Dormand-Prince 5(4)), TWM_TILT_CVODE or
                        TWM_TILT_FIXED (the paper's 0.1 s iteration) */
  double pred_rtol;  /* 1, the prediction's relative tolerance (default 1e-6) */
  double pred_atol;  /* rad, its absolute tolerance on the tilt (default 1e-8; on the
                        momentum the same rate accuracy) */
  double predict_every;   /* s: a prediction is re-based, not recomputed, on later samples
                             while it is younger than this and still matches them
                             (default 0.1; 0: solve on every sample) */
  double reuse_angle_tol;  /* rad: ... matches = measured tilt within this of the predicted (0.01) */
  double reuse_rate_tol;   /* rad/s: ... and measured tilt rate within this (0.05) */
  double stance_rate;      /* rad/s: with every wheel loaded and the tilt rate about the axis
                              below this (0.02, about 1 deg/s), the chassis stands: no ODE */
  double evict_after;      /* s of the receiver's clock (twt_engine_evict): a vehicle with no
                              sample or command for longer is forgotten (default 60) */
  int tyres_slide;         /* 1: the machines' tyres make no lateral force from slip (Fiala
                              with no cornering stiffness, the source paper's ADAMS runs): a
                              sideways slide is no tilting momentum about an edge, and the
                              articulation turns no path, and the prediction is the machine
                              as a free body on its tyres (twm_bounce; default 0: the tyres grip) */
  double tyre_damping;     /* N s/m per tyre for that free body (NAN, the default: the chassis's cz) */
  FILE *log;         /* where rejections are reported once per vehicle and kind (NULL: silent) */
} twt_config;

/* Per-stage costs and counts, cumulative since creation. */
typedef struct twt_counters {
  uint64_t samples;                 /* states offered to twt_engine_process */
  uint64_t estimates;               /* estimates produced */
  uint64_t rejected;                /* samples the validator refused */
  uint64_t rejected_by[TW_VAL_COUNT]; /* ... by reason */
  uint64_t model_errors;            /* valid samples the model could not use (degenerate geometry) */
  uint64_t predictions;             /* prediction runs (ODE solves) */
  uint64_t reused;                  /* estimates that re-based a still-valid prediction */
  uint64_t rest_shortcuts;          /* estimates in stance (every wheel loaded): no ODE */
  uint64_t vehicles;                /* vehicles seen */
  uint64_t evicted;                 /* vehicles forgotten after evict_after of silence */
  uint64_t ns_validate, ns_estimate, ns_margins, ns_predict; /* ns spent per stage */
} twt_counters;

typedef struct twt_engine twt_engine;

/* Defaults as documented in twt_config. */
twt_config twt_default_config(void);

/* Creates an engine for machines described by chassis (copied). Returns 0,
 * TWB_EINVAL or TWB_ENOMEM / TWB_ESOLVER; *out owned by the caller. */
int twt_engine_create(const twm_chassis *chassis, const twt_config *cfg, twt_engine **out);
void twt_engine_destroy(twt_engine *e);

/* Records the actuator command in force for its vehicle (prescribed leg and
 * steering accelerations enter the prediction). Returns 0 or TWB_ENOMEM. */
int twt_engine_command(twt_engine *e, const tiltwin_ActuatorCommand *cmd);

/* Validates s against the vehicle's previous samples (tw_validate_state_at,
 * received at the clock of the last twt_engine_evict, or without a receiver
 * clock when it was never called) and, when valid, fills *out. Returns 0
 * (estimate made), TWB_EREJECTED (the validator refused s: counted by
 * reason, logged once per vehicle and reason; *why, when not NULL, says the
 * reason; the vehicle's clock and seq stay where its last accepted sample
 * left them) or another TWB_E* code (the model could not use the sample;
 * counted). *out's trajectory is the caller's storage, attached with
 * tw_traj_attach. *out is untouched unless 0 is returned. An accepted sample whose
 * time went back (the validator re-based a restarted clock) starts the
 * vehicle's history over. */
int twt_engine_process(twt_engine *e, const tiltwin_ChassisState *s, tiltwin_TwinEstimate *out,
                       tw_val_result *why);

/* Forgets a vehicle (it left the domain): its time history and command. */
void twt_engine_forget(twt_engine *e, uint32_t vehicle_id);

/* Told of each vehicle twt_engine_evict forgets (to free what the caller
 * keeps of it: its estimate instance). */
typedef void twt_evicted_fn(void *user, uint32_t vehicle_id);

/* The engine has no clock of its own: now_ns (ns >= 0, the caller's
 * monotonic clock) is the receive time of the samples and commands that
 * follow, and vehicles with none for more than cfg.evict_after s are
 * forgotten (the table is scanned at most once a second), each told to
 * evicted(user, id) when evicted is not NULL. Returns the number forgotten
 * now. */
size_t twt_engine_evict(twt_engine *e, int64_t now_ns, twt_evicted_fn *evicted, void *user);

/* Current counters. *skipped (may be NULL) counts the samples never
 * processed, from gaps in each vehicle's seq between accepted samples, less
 * the rejected samples seen in between: overwritten in the reader's
 * keep-last cache while the twin worked on older ones, or lost on the way. */
void twt_engine_counters(const twt_engine *e, twt_counters *out, uint64_t *skipped);

/* Writes the counters as one JSON object line to f. */
void twt_engine_print_counters(const twt_engine *e, FILE *f);

/* Vehicles the engine tracks now (seen and not forgotten). */
size_t twt_engine_active(const twt_engine *e);

/* Slots of the vehicle table: the memory it holds (it grows with the
 * vehicles tracked at once, and is reused after they are forgotten). */
size_t twt_engine_capacity(const twt_engine *e);

/* N, the load above which the engine takes a wheel for loaded:
 * TWM_EST_LOAD_FRACTION of its chassis' weight over four. */
double twt_engine_contact_threshold(const twt_engine *e);

/* sum += c, field by field: the counters of engines that serve disjoint
 * sets of vehicles (one per worker thread) add up. */
void twt_counters_add(twt_counters *sum, const twt_counters *c);

/* The line twt_engine_print_counters writes, for counters c, skipped
 * samples and active vehicles gathered by the caller; stamped: first the
 * time it is written, "t_s" (s since the epoch, CLOCK_REALTIME), and the
 * CPU time the process has used by then, "cpu_s" (s), so that a benchmark
 * can cut the lines to its window without a process of its own per line. */
void twt_counters_print(const twt_counters *c, uint64_t skipped, size_t active, int stamped, FILE *f);

/* The model's joints from a sensor state: angles and rates as measured,
 * with the leg swing accelerations leg_acc[4] and steering acceleration
 * steer_acc (rad/s^2) given by the caller. */
void twt_joints_of_state(const tiltwin_ChassisState *s, const double leg_acc[4], double steer_acc, twm_joints *j);

#endif
