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
  TW_VAL_TRAJ_LENGTH,      /* estimate: trajectory longer than MAX_PRED, or points without a buffer */
  TW_VAL_TRAJ_POINT,       /* estimate: a trajectory point not finite or before 0 */
  TW_VAL_TRAJ_ORDER,       /* estimate: trajectory times going back */
  TW_VAL_COUNT
} tw_val_result;

/* Physical ranges; SI units. */
typedef struct tw_val_limits {
  double quat_norm_tol;  /* allowed | |q| - 1 |, 1 */
  double max_gyro;       /* rad/s */
  double max_accel;      /* m/s^2 */
  double max_speed;      /* m/s */
  double max_artic;      /* rad */
  double max_artic_rate; /* rad/s */
  double max_leg;        /* rad */
  double max_leg_rate;   /* rad/s */
  double max_leg_length; /* m */
  double max_wheel;      /* rad/s */
  double max_force;      /* N (cylinders) and N m (steering) */
  double axis_norm_tol;  /* allowed | |axis_dir| - 1 | of an estimate, 1 */
} tw_val_limits;

/* Limits of a harvester-class machine with a 2000 deg/s, 16 g IMU (docs/topics.md). */
tw_val_limits tw_val_limits_default(void);

/* Checks `s`. prev_t_ns is the time of the same vehicle's previous accepted
 * sample, or INT64_MIN when there is none. Returns TW_VAL_OK or the first
 * problem found; when detail is not NULL, writes a one-line description
 * naming the field and value. */
tw_val_result tw_validate_state(const tiltwin_ChassisState *s, const tw_val_limits *lim, int64_t prev_t_ns,
                                char *detail, size_t detail_len);

/* Checks `e`: its margins, tilt angle, horizon, time to tip, axis and CoM
 * finite, axis_dir of unit norm, the horizon not negative, and the
 * trajectory at most MAX_PRED points, each finite and at t >= 0, with times
 * never going back. Returns TW_VAL_OK or the first problem found; when detail
 * is not NULL, writes a one-line description naming the field
 * ("estimate field axis_dir: not a unit vector"). */
tw_val_result tw_validate_estimate(const tiltwin_TwinEstimate *e, const tw_val_limits *lim, char *detail,
                                   size_t detail_len);

/* Short stable name of a result ("nonfinite", "time-backwards", ...). */
const char *tw_val_name(tw_val_result r);

#endif
