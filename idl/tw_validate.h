/* tw_validate: the one place that decides whether a ChassisState or a
 * TwinEstimate sample is plausible. The twin runs it on every state, the
 * monitor on every state and every estimate. */
#ifndef TW_VALIDATE_H
#define TW_VALIDATE_H

#include <stddef.h>
#include <stdint.h>

#include "tiltwin.h"

typedef enum tw_val_result {
  TW_VAL_OK = 0,
  TW_VAL_NONFINITE,        /* a field is NaN or infinite */
  TW_VAL_QUATERNION,       /* attitude quaternion not of unit norm */
  TW_VAL_GYRO_RANGE,       /* angular rate beyond the IMU's range */
  TW_VAL_ACCEL_RANGE,      /* specific force beyond the IMU's range */
  TW_VAL_VEL_RANGE,        /* speed beyond what the machine can do */
  TW_VAL_ARTIC_RANGE,      /* articulation angle or rate beyond the joint's range */
  TW_VAL_LEG_RANGE,        /* leg angle or rate beyond the joint's range */
  TW_VAL_LENGTH_RANGE,     /* leg length not positive or beyond range */
  TW_VAL_WHEEL_RANGE,      /* wheel speed beyond range */
  TW_VAL_FORCE_RANGE,      /* cylinder force or steering torque beyond range */
  TW_VAL_TIME_NEGATIVE,    /* sample time before 0 */
  TW_VAL_TIME_BACKWARDS,   /* sample time before the vehicle's previous sample */
  TW_VAL_TIME_REPEATED,    /* same sample time as the vehicle's previous sample */
  TW_VAL_AXIS_NORM,        /* estimate: tilt axis direction not of unit norm */
  TW_VAL_HORIZON_NEGATIVE, /* estimate: prediction horizon before 0 */
  TW_VAL_TRAJ_LENGTH,      /* estimate: trajectory beyond MAX_PRED, without a buffer, or traj_* unequal */
  TW_VAL_TRAJ_POINT,       /* estimate: a trajectory point not finite or before 0 */
  TW_VAL_TRAJ_ORDER,       /* estimate: trajectory times going back */
  TW_VAL_STATUS,           /* state: sensor status not 0 (a reading the machine itself marks invalid) */
  TW_VAL_DRIVE_RANGE,      /* state: wheel drive torque beyond range */
  TW_VAL_TIME_JUMP,        /* sample time too far after the vehicle's previous sample */
  TW_VAL_TIME_AHEAD,       /* sample time running ahead of the receiver's clock */
  TW_VAL_COUNT
} tw_val_result;

/* Physical ranges and time bounds; SI units. */
typedef struct tw_val_limits {
  double quat_norm_tol;    /* allowed | |q| - 1 |, 1 */
  double max_gyro;         /* rad/s */
  double max_accel;        /* m/s^2 */
  double max_speed;        /* m/s */
  double max_artic;        /* rad */
  double max_artic_rate;   /* rad/s */
  double max_leg;          /* rad */
  double max_leg_rate;     /* rad/s */
  double max_leg_length;   /* m */
  double max_wheel;        /* rad/s */
  double max_force;        /* N (cylinders) and N m (steering) */
  double max_drive_torque; /* N m, each wheel's drive torque */
  double axis_norm_tol;    /* allowed | |axis_dir| - 1 | of an estimate, 1 */
  double max_time_jump;    /* s, forward step from the vehicle's last accepted sample that the
                              receiver's clock does not account for */
  double max_time_lead;    /* s, how far a sample may run ahead of the receiver's clock, measured
                              from the vehicle's reference sample (tw_val_clock) */
  double time_resync;      /* s of the receiver's clock: after this long of time rejections
                              (backwards, jump, ahead) and no accepted sample, the vehicle's
                              clock really moved and its next such sample is taken */
} tw_val_limits;

/* Limits of a harvester-class machine with a 2000 deg/s, 16 g IMU (docs/topics.md). */
tw_val_limits tw_val_limits_default(void);

/* The rx_ns of a receiver without a clock (a replay, a test): only the
 * bounds relative to the vehicle's previous sample apply. */
#define TW_VAL_NO_CLOCK INT64_MIN

/* What the validator keeps of one vehicle's sample times on one topic. The
 * receiver holds one per vehicle and topic, starts it with
 * tw_val_clock_init and gives every verdict to tw_val_clock_note. The
 * receiver's clock is monotonic, in ns >= 0. */
typedef struct tw_val_clock {
  int64_t t_ns;         /* ns, data time of the last accepted sample; INT64_MIN before the first */
  int64_t rx_ns;        /* ns, receiver's clock when it arrived; TW_VAL_NO_CLOCK: not known */
  int64_t lead_ns;      /* ns, t_ns - rx_ns of the reference sample: the most punctual accepted
                           one since the last re-base; TW_VAL_NO_CLOCK: none */
  int64_t bad_since_ns; /* ns, receiver's clock at the first time rejection since the last
                           accepted sample; TW_VAL_NO_CLOCK: none */
  int64_t cand_t_ns;    /* ns, data time of the last time-rejected sample: the timeline a
                           clock that really moved follows */
  int64_t cand_rx_ns;   /* ns, receiver's clock when it arrived */
  uint32_t cand_n;      /* time-rejected samples in a row that followed that timeline (each
                           later than the one before, no faster than the receiver's clock) */
} tw_val_clock;

/* A clock with no sample yet. */
void tw_val_clock_init(tw_val_clock *c);

/* Records the verdict r on a sample at data time t_ns received at rx_ns
 * (TW_VAL_NO_CLOCK: unknown): an accepted one moves the clock (and re-bases
 * the reference when it follows time rejections); a time rejection starts
 * the resync wait and extends, or restarts, the timeline the rejected
 * samples follow; other rejections change nothing. */
void tw_val_clock_note(tw_val_clock *c, int64_t t_ns, int64_t rx_ns, tw_val_result r);

/* Checks `s` received at rx_ns (TW_VAL_NO_CLOCK: unknown) against the
 * vehicle's clock c: status, finite fields, unit attitude, ranges, then its
 * time (docs/topics.md). Returns TW_VAL_OK or the first problem found; when
 * detail is not NULL, writes a one-line description led by the reason's
 * name, naming the field and value. */
tw_val_result tw_validate_state_at(const tiltwin_ChassisState *s, const tw_val_limits *lim, const tw_val_clock *c,
                                   int64_t rx_ns, char *detail, size_t detail_len);

/* tw_validate_state_at without a receiver clock: prev_t_ns is the time of
 * the same vehicle's previous accepted sample, or INT64_MIN when there is
 * none. */
tw_val_result tw_validate_state(const tiltwin_ChassisState *s, const tw_val_limits *lim, int64_t prev_t_ns,
                                char *detail, size_t detail_len);

/* Checks `e` received at rx_ns against the vehicle's estimate clock c: its
 * margins, tilt angle, horizon, time to tip, axis and CoM finite, axis_dir
 * of unit norm, the horizon not negative, the trajectory at most MAX_PRED
 * points, each finite and at t >= 0, with times never going back, then its
 * t_ns as a state's. Returns TW_VAL_OK or the first problem found; when
 * detail is not NULL, writes a one-line description naming the field
 * ("estimate field axis_dir: not a unit vector"). */
tw_val_result tw_validate_estimate_at(const tiltwin_TwinEstimate *e, const tw_val_limits *lim, const tw_val_clock *c,
                                      int64_t rx_ns, char *detail, size_t detail_len);

/* tw_validate_estimate_at without a receiver clock: prev_t_ns is the time
 * of the vehicle's previous accepted estimate, or INT64_MIN. */
tw_val_result tw_validate_estimate(const tiltwin_TwinEstimate *e, const tw_val_limits *lim, int64_t prev_t_ns,
                                   char *detail, size_t detail_len);

/* Short stable name of a result ("nonfinite", "time-backwards", ...). */
const char *tw_val_name(tw_val_result r);

#endif
