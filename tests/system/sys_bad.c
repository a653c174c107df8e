/* sys_bad: the garbage test's bad-sample makers, one line per validator reason. */
#include "sys_bad.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tw_validate.h"

#define MS 1000000LL /* ns */

/* Twice a limit: beyond it whatever the sign. */
static double beyond(double limit, long j)
{
  return (j % 2 == 0 ? 2.0 : -2.0) * limit;
}

static void st_nan(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  if (j % 2 == 0)
    s->att_q[0] = NAN;
  else
    s->leg_angle[2] = NAN;
}

static void st_infinity(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  if (j % 2 == 0)
    s->gyro[1] = INFINITY;
  else
    s->wheel_speed[3] = -INFINITY;
}

static void st_quaternion(tiltwin_ChassisState *s, long j, long long t_prev)
{
  double f = 1.0 + 10.0 * tw_val_limits_default().quat_norm_tol * (j % 2 == 0 ? 1.0 : -1.0);
  (void)t_prev;
  for (int k = 0; k < 4; k++)
    s->att_q[k] *= f;
}

static void st_gyro(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  s->gyro[j % 3] = beyond(tw_val_limits_default().max_gyro, j);
}

static void st_accel(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  s->accel[j % 3] = beyond(tw_val_limits_default().max_accel, j);
}

static void st_velocity(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  s->vel[j % 3] = beyond(tw_val_limits_default().max_speed, j);
}

static void st_articulation(tiltwin_ChassisState *s, long j, long long t_prev)
{
  tw_val_limits l = tw_val_limits_default();
  (void)t_prev;
  if (j % 2 == 0)
    s->artic_angle = beyond(l.max_artic, j / 2);
  else
    s->artic_rate = beyond(l.max_artic_rate, j / 2);
}

static void st_leg(tiltwin_ChassisState *s, long j, long long t_prev)
{
  tw_val_limits l = tw_val_limits_default();
  (void)t_prev;
  if (j % 2 == 0)
    s->leg_angle[j / 2 % 4] = beyond(l.max_leg, j / 2);
  else
    s->leg_rate[j / 2 % 4] = beyond(l.max_leg_rate, j / 2);
}

/* Alternately not positive and too long. */
static void st_leg_length(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  s->leg_length[j % 4] = j % 2 == 0 ? 0.0 : 2.0 * tw_val_limits_default().max_leg_length;
}

static void st_wheel(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  s->wheel_speed[j % 4] = beyond(tw_val_limits_default().max_wheel, j);
}

/* A cylinder force or the steering torque in turn. */
static void st_force(tiltwin_ChassisState *s, long j, long long t_prev)
{
  double f = beyond(tw_val_limits_default().max_force, j);
  (void)t_prev;
  if (j % 2 == 0)
    s->leg_cyl_force[j % 4] = f;
  else
    s->steer_torque = f;
}

static void st_drive_torque(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  s->drive_torque[j % 4] = (j % 2 ? -2.0 : 2.0) * tw_val_limits_default().max_drive_torque;
}

static void st_time_negative(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  s->t_ns = -(j + 1) * MS;
}

/* Between 0 and the previous sample's time (which is after 0). */
static void st_time_backwards(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)j;
  s->t_ns = t_prev / 2;
}

static void st_time_repeated(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)j;
  s->t_ns = t_prev;
}

/* 4.5 s after the previous good sample: within the 5 s jump bound, but
 * more than the 1 s lead ahead of the receiver's clock as long as the
 * receiver has seen less than 3.5 s pass since that sample (the flood
 * lasts 3 s). */
static void st_time_ahead(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)j;
  s->t_ns = t_prev + 4500 * MS;
}

/* Ten years after the previous sample. */
static void st_time_jump(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)j;
  s->t_ns = t_prev + 10LL * 365 * 24 * 3600 * 1000 * MS;
}

static void st_status(tiltwin_ChassisState *s, long j, long long t_prev)
{
  (void)t_prev;
  s->status = 1u << (j % 32);
}

/* One line per reason; a maker runs only where the validator knows its reason. */
const sys_state_maker sys_state_makers[] = {
  {"nan", "nonfinite", st_nan},
  {"infinity", "nonfinite", st_infinity},
  {"quaternion-norm", "quaternion-norm", st_quaternion},
  {"gyro-range", "gyro-range", st_gyro},
  {"accel-range", "accel-range", st_accel},
  {"velocity-range", "velocity-range", st_velocity},
  {"articulation-range", "articulation-range", st_articulation},
  {"leg-range", "leg-range", st_leg},
  {"leg-length-range", "leg-length-range", st_leg_length},
  {"wheel-speed-range", "wheel-speed-range", st_wheel},
  {"force-range", "force-range", st_force},
  {"time-negative", "time-negative", st_time_negative},
  {"time-backwards", "time-backwards", st_time_backwards},
  {"time-repeated", "time-repeated", st_time_repeated},
  {"time-jump", "time-jump", st_time_jump},
  {"time-ahead", "time-ahead", st_time_ahead},
  {"status", "status", st_status},
  {"drive-torque-range", "drive-torque-range", st_drive_torque},
};
const size_t sys_state_maker_count = sizeof sys_state_makers / sizeof sys_state_makers[0];

static void es_nonfinite(tiltwin_TwinEstimate *e, sys_bad_points *pts)
{
  (void)pts;
  e->static_margin = NAN;
}

static void es_axis_norm(tiltwin_TwinEstimate *e, sys_bad_points *pts)
{
  (void)pts;
  e->axis_dir[0] = 0.5;
}

static void es_horizon(tiltwin_TwinEstimate *e, sys_bad_points *pts)
{
  (void)pts;
  e->horizon = -1.0;
}

static void point_to(dds_sequence_float *q, float *buf, uint32_t n)
{
  q->_buffer = buf;
  q->_length = q->_maximum = n;
  q->_release = false;
}

/* n points 0.01 s apart, all of them plausible, as today's twins send them
 * (tw_traj.h); the rate's sequence rate_n long. */
static void points(tiltwin_TwinEstimate *e, sys_bad_points *pts, uint32_t n, uint32_t rate_n)
{
  for (uint32_t k = 0; k < SYS_BAD_MAX_POINTS; k++) {
    pts->t[k] = 0.01f * (float)k;
    pts->angle[k] = pts->rate[k] = 0.0f;
  }
  point_to(&e->traj_t, pts->t, n);
  point_to(&e->traj_angle, pts->angle, n);
  point_to(&e->traj_rate, pts->rate, rate_n);
}

static void es_traj_length(tiltwin_TwinEstimate *e, sys_bad_points *pts)
{
  points(e, pts, tiltwin_MAX_PRED + 1, tiltwin_MAX_PRED + 1);
}

static void es_traj_unequal(tiltwin_TwinEstimate *e, sys_bad_points *pts)
{
  points(e, pts, 3, 2);
}

static void es_traj_point(tiltwin_TwinEstimate *e, sys_bad_points *pts)
{
  points(e, pts, 3, 3);
  pts->angle[2] = NAN;
}

static void es_traj_order(tiltwin_TwinEstimate *e, sys_bad_points *pts)
{
  points(e, pts, 3, 3);
  pts->t[2] = pts->t[0];
}

/* The estimate reasons, for the monitor (the twin reads no estimates). */
const sys_est_maker sys_est_makers[] = {
  {"estimate-nonfinite", "nonfinite", es_nonfinite},
  {"axis-norm", "axis-norm", es_axis_norm},
  {"horizon-negative", "horizon-negative", es_horizon},
  {"trajectory-length", "trajectory-length", es_traj_length},
  {"trajectory-unequal", "trajectory-length", es_traj_unequal},
  {"trajectory-point", "trajectory-point", es_traj_point},
  {"trajectory-order", "trajectory-order", es_traj_order},
};
const size_t sys_est_maker_count = sizeof sys_est_makers / sizeof sys_est_makers[0];

bool sys_bad_reason_known(const char *reason)
{
  for (int r = 1; r < TW_VAL_COUNT; r++)
    if (strcmp(tw_val_name((tw_val_result)r), reason) == 0)
      return true;
  return false;
}

static bool covered(const char *reason)
{
  for (size_t i = 0; i < sys_state_maker_count; i++)
    if (strcmp(sys_state_makers[i].reason, reason) == 0)
      return true;
  for (size_t i = 0; i < sys_est_maker_count; i++)
    if (strcmp(sys_est_makers[i].reason, reason) == 0)
      return true;
  return false;
}

const char *sys_bad_uncovered(void)
{
  for (int r = 1; r < TW_VAL_COUNT; r++)
    if (!covered(tw_val_name((tw_val_result)r)))
      return tw_val_name((tw_val_result)r);
  return NULL;
}

/* 0 when the validator said r for maker `name` of `reason`, else -1 (reported). */
static int said(const char *name, const char *reason, tw_val_result r, const char *detail)
{
  if (strcmp(tw_val_name(r), reason) == 0)
    return 0;
  fprintf(stderr, "sys_bad: maker '%s' should make a '%s' sample; the validator says '%s' (%s)\n", name, reason,
          tw_val_name(r), detail);
  return -1;
}

int sys_bad_check_state(const sys_state_maker *m, const tiltwin_ChassisState *s, long long t_prev_ns)
{
  tw_val_limits lim = tw_val_limits_default();
  tw_val_clock clock;
  char detail[160];
  /* as a receiver sees it: the previous sample arrived on time, this one 10 ms later */
  tw_val_clock_init(&clock);
  tw_val_clock_note(&clock, t_prev_ns, t_prev_ns, TW_VAL_OK);
  tw_val_result r = tw_validate_state_at(s, &lim, &clock, t_prev_ns + 10 * MS, detail, sizeof detail);
  return said(m->name, m->reason, r, detail);
}

int sys_bad_check_estimate(const sys_est_maker *m, const tiltwin_TwinEstimate *e)
{
  tw_val_limits lim = tw_val_limits_default();
  char detail[160];
  tw_val_result r = tw_validate_estimate(e, &lim, INT64_MIN, detail, sizeof detail);
  return said(m->name, m->reason, r, detail);
}

void sys_bad_good_estimate(tiltwin_TwinEstimate *e, uint32_t id, unsigned long long seq, long long t_ns)
{
  memset(e, 0, sizeof *e);
  e->vehicle_id = id;
  e->seq = seq;
  e->state_seq = seq;
  e->t_ns = t_ns;
  e->axis_dir[0] = 1.0;
  e->horizon = 2.0;
}
