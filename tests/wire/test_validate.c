/* Unit tests of tw_validate: every kind of bad ChassisState and TwinEstimate
 * sample is rejected with its own reason. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "tw_validate.h"

static tiltwin_ChassisState good_sample(void)
{
  tiltwin_ChassisState s;
  memset(&s, 0, sizeof s);
  s.vehicle_id = 7;
  s.seq = 2;
  s.t_ns = 20000000;
  s.att_q[0] = 1.0;
  for (int k = 0; k < 4; k++) {
    s.leg_length[k] = 1.6;
    s.leg_cyl_force[k] = 4.0e4;
  }
  s.accel[2] = 9.81;
  return s;
}

static void expect(const tiltwin_ChassisState *s, int64_t prev, tw_val_result want)
{
  tw_val_limits lim = tw_val_limits_default();
  char why[160];
  tw_val_result got = tw_validate_state(s, &lim, prev, why, sizeof why);
  assert_int_equal(got, want);
  if (want != TW_VAL_OK)
    assert_non_null(strstr(why, tw_val_name(want)));
}

static void accepts_good_sample(void **state)
{
  (void)state;
  tiltwin_ChassisState s = good_sample();
  expect(&s, INT64_MIN, TW_VAL_OK);
  expect(&s, s.t_ns - 10000000, TW_VAL_OK);
}

static void rejects_nan_and_inf(void **state)
{
  (void)state;
  tiltwin_ChassisState s = good_sample();
  s.gyro[1] = NAN;
  expect(&s, INT64_MIN, TW_VAL_NONFINITE);
  s = good_sample();
  s.leg_angle[3] = INFINITY;
  expect(&s, INT64_MIN, TW_VAL_NONFINITE);
  s = good_sample();
  s.steer_torque = -INFINITY;
  expect(&s, INT64_MIN, TW_VAL_NONFINITE);
}

static void rejects_bad_quaternion(void **state)
{
  (void)state;
  tiltwin_ChassisState s = good_sample();
  s.att_q[0] = 0.5;
  expect(&s, INT64_MIN, TW_VAL_QUATERNION);
  s.att_q[0] = 0.0;
  expect(&s, INT64_MIN, TW_VAL_QUATERNION);
}

/* Each out-of-range field maps to its own reason. */
static void rejects_out_of_range(void **state)
{
  (void)state;
  tiltwin_ChassisState s;
  s = good_sample(); s.gyro[0] = 40.0; expect(&s, INT64_MIN, TW_VAL_GYRO_RANGE);
  s = good_sample(); s.accel[1] = -200.0; expect(&s, INT64_MIN, TW_VAL_ACCEL_RANGE);
  s = good_sample(); s.vel[0] = 50.0; expect(&s, INT64_MIN, TW_VAL_VEL_RANGE);
  s = good_sample(); s.artic_angle = 1.5; expect(&s, INT64_MIN, TW_VAL_ARTIC_RANGE);
  s = good_sample(); s.artic_rate = -3.0; expect(&s, INT64_MIN, TW_VAL_ARTIC_RANGE);
  s = good_sample(); s.leg_angle[2] = 2.0; expect(&s, INT64_MIN, TW_VAL_LEG_RANGE);
  s = good_sample(); s.leg_rate[0] = 10.0; expect(&s, INT64_MIN, TW_VAL_LEG_RANGE);
  s = good_sample(); s.leg_length[1] = 0.0; expect(&s, INT64_MIN, TW_VAL_LENGTH_RANGE);
  s = good_sample(); s.leg_length[1] = 9.0; expect(&s, INT64_MIN, TW_VAL_LENGTH_RANGE);
  s = good_sample(); s.wheel_speed[3] = 100.0; expect(&s, INT64_MIN, TW_VAL_WHEEL_RANGE);
  s = good_sample(); s.leg_cyl_force[0] = 1e7; expect(&s, INT64_MIN, TW_VAL_FORCE_RANGE);
}

static void rejects_time_going_backwards(void **state)
{
  (void)state;
  tiltwin_ChassisState s = good_sample();
  expect(&s, s.t_ns + 1, TW_VAL_TIME_BACKWARDS);
  expect(&s, s.t_ns, TW_VAL_TIME_REPEATED);
  s.t_ns = -5;
  expect(&s, INT64_MIN, TW_VAL_TIME_NEGATIVE);
}

/* Every double field, element by element: NaN is rejected and the detail names "field[k]". */
static void every_field_nonfinite_is_named(void **state)
{
  static const struct { const char *name; size_t off, n; } f[] = {
    {"att_q", offsetof(tiltwin_ChassisState, att_q), 4},
    {"gyro", offsetof(tiltwin_ChassisState, gyro), 3},
    {"vel", offsetof(tiltwin_ChassisState, vel), 3},
    {"accel", offsetof(tiltwin_ChassisState, accel), 3},
    {"artic_angle", offsetof(tiltwin_ChassisState, artic_angle), 1},
    {"artic_rate", offsetof(tiltwin_ChassisState, artic_rate), 1},
    {"leg_angle", offsetof(tiltwin_ChassisState, leg_angle), 4},
    {"leg_rate", offsetof(tiltwin_ChassisState, leg_rate), 4},
    {"leg_length", offsetof(tiltwin_ChassisState, leg_length), 4},
    {"wheel_speed", offsetof(tiltwin_ChassisState, wheel_speed), 4},
    {"leg_cyl_force", offsetof(tiltwin_ChassisState, leg_cyl_force), 4},
    {"steer_torque", offsetof(tiltwin_ChassisState, steer_torque), 1},
  };
  tw_val_limits lim = tw_val_limits_default();
  (void)state;
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
    for (size_t k = 0; k < f[i].n; k++) {
      tiltwin_ChassisState s = good_sample();
      char why[160], want[64];
      double nan = NAN;
      memcpy((unsigned char *)&s + f[i].off + k * sizeof(double), &nan, sizeof nan);
      assert_int_equal(tw_validate_state(&s, &lim, INT64_MIN, why, sizeof why), TW_VAL_NONFINITE);
      snprintf(want, sizeof want, "%s[%zu]", f[i].name, k);
      assert_non_null(strstr(why, want));
    }
  }
}

/* A limit is the largest accepted magnitude: exactly at it passes, the next double above fails. */
static void limits_are_inclusive(void **state)
{
  tw_val_limits lim = tw_val_limits_default();
  struct { double *field; double lim; tw_val_result r; } c[4 * 9];
  tiltwin_ChassisState s = good_sample();
  size_t n = 0;
  (void)state;
#define CASE(fld, l, res) do { c[n].field = &s.fld; c[n].lim = (l); c[n].r = (res); n++; } while (0)
  CASE(gyro[2], lim.max_gyro, TW_VAL_GYRO_RANGE);
  CASE(accel[0], lim.max_accel, TW_VAL_ACCEL_RANGE);
  CASE(vel[1], lim.max_speed, TW_VAL_VEL_RANGE);
  CASE(artic_angle, lim.max_artic, TW_VAL_ARTIC_RANGE);
  CASE(artic_rate, lim.max_artic_rate, TW_VAL_ARTIC_RANGE);
  CASE(leg_angle[1], lim.max_leg, TW_VAL_LEG_RANGE);
  CASE(leg_rate[3], lim.max_leg_rate, TW_VAL_LEG_RANGE);
  CASE(leg_length[2], lim.max_leg_length, TW_VAL_LENGTH_RANGE);
  CASE(wheel_speed[0], lim.max_wheel, TW_VAL_WHEEL_RANGE);
  CASE(leg_cyl_force[2], lim.max_force, TW_VAL_FORCE_RANGE);
  CASE(steer_torque, lim.max_force, TW_VAL_FORCE_RANGE);
#undef CASE
  for (size_t i = 0; i < n; i++) {
    double keep = *c[i].field;
    *c[i].field = c[i].lim;
    assert_int_equal(tw_validate_state(&s, &lim, INT64_MIN, NULL, 0), TW_VAL_OK);
    *c[i].field = nextafter(c[i].lim, INFINITY);
    expect(&s, INT64_MIN, c[i].r);
    *c[i].field = keep;
  }
}

/* The quaternion norm tolerance: 0.9 of it passes, 1.1 of it fails, on either side of 1. */
static void quaternion_tolerance(void **state)
{
  tw_val_limits lim = tw_val_limits_default();
  tiltwin_ChassisState s = good_sample();
  (void)state;
  s.att_q[0] = 1.0 + 0.9 * lim.quat_norm_tol;
  expect(&s, INT64_MIN, TW_VAL_OK);
  s.att_q[0] = 1.0 - 0.9 * lim.quat_norm_tol;
  expect(&s, INT64_MIN, TW_VAL_OK);
  s.att_q[0] = 1.0 + 1.1 * lim.quat_norm_tol;
  expect(&s, INT64_MIN, TW_VAL_QUATERNION);
  s.att_q[0] = -(1.0 - 1.1 * lim.quat_norm_tol);
  expect(&s, INT64_MIN, TW_VAL_QUATERNION);
  /* A unit quaternion far from identity (90 deg roll) is fine. */
  s.att_q[0] = sqrt(0.5);
  s.att_q[1] = sqrt(0.5);
  expect(&s, INT64_MIN, TW_VAL_OK);
}

static void steer_torque_range_and_null_detail(void **state)
{
  tw_val_limits lim = tw_val_limits_default();
  tiltwin_ChassisState s = good_sample();
  (void)state;
  s.steer_torque = -2.0 * lim.max_force;
  expect(&s, INT64_MIN, TW_VAL_FORCE_RANGE);
  assert_int_equal(tw_validate_state(&s, &lim, INT64_MIN, NULL, 0), TW_VAL_FORCE_RANGE);
  assert_string_equal(tw_val_name((tw_val_result)TW_VAL_COUNT), "unknown");
}

/* Time: the first sample may start at 0; later ones must strictly increase. */
static void time_edges(void **state)
{
  tiltwin_ChassisState s = good_sample();
  (void)state;
  s.t_ns = 0;
  expect(&s, INT64_MIN, TW_VAL_OK);
  s.t_ns = 1;
  expect(&s, 0, TW_VAL_OK);
  s.t_ns = INT64_MAX;
  expect(&s, INT64_MAX - 1, TW_VAL_OK);
  expect(&s, INT64_MAX, TW_VAL_TIME_REPEATED);
  s.t_ns = -1;
  expect(&s, 0, TW_VAL_TIME_NEGATIVE);
}

static void reasons_are_distinct(void **state)
{
  (void)state;
  for (int a = 0; a < TW_VAL_COUNT; a++)
    for (int b = a + 1; b < TW_VAL_COUNT; b++)
      assert_string_not_equal(tw_val_name((tw_val_result)a), tw_val_name((tw_val_result)b));
}

/* ------------------------------------------------------------ TwinEstimate */

#define NPTS 8

typedef struct est_fixture {
  tiltwin_TwinEstimate e;
  tiltwin_TiltPoint pts[tiltwin_MAX_PRED + 1];
} est_fixture;

/* A calm estimate about the right edge with an 8-point flat trajectory. */
static void good_estimate(est_fixture *f)
{
  memset(f, 0, sizeof *f);
  f->e.vehicle_id = 7;
  f->e.seq = 3;
  f->e.state_seq = 2;
  f->e.t_ns = 20000000;
  f->e.axis_dir[0] = 1.0;
  f->e.axis_point[1] = -1.3;
  f->e.com[2] = 1.3;
  f->e.static_margin = 1.3;
  f->e.dyn_energy_margin = 1.0e5;
  f->e.fa_measure = 1.5e5;
  f->e.horizon = 2.0;
  f->e.time_to_tip = -1.0;
  for (int k = 0; k < tiltwin_MAX_PRED + 1; k++)
    f->pts[k] = (tiltwin_TiltPoint){0.03f * (float)k, 0.01f, 0.0f};
  f->e.trajectory._length = NPTS;
  f->e.trajectory._maximum = tiltwin_MAX_PRED + 1;
  f->e.trajectory._buffer = f->pts;
}

/* `e` gets `want`, with and without a detail; the detail is `text` (the
 * monitor logs it) or empty when accepted. */
static void expect_est(const tiltwin_TwinEstimate *e, tw_val_result want, const char *text)
{
  tw_val_limits lim = tw_val_limits_default();
  char why[160] = "untouched";
  assert_int_equal(tw_validate_estimate(e, &lim, why, sizeof why), want);
  assert_string_equal(why, want == TW_VAL_OK ? "" : text);
  assert_int_equal(tw_validate_estimate(e, &lim, NULL, 0), want);
}

static void accepts_good_estimate(void **state)
{
  est_fixture f;
  (void)state;
  good_estimate(&f);
  expect_est(&f.e, TW_VAL_OK, NULL);
  f.pts[4].t = f.pts[3].t; /* a repeated time is no going back */
  expect_est(&f.e, TW_VAL_OK, NULL);
  good_estimate(&f);
  f.e.trajectory._length = tiltwin_MAX_PRED; /* the longest the contract allows */
  expect_est(&f.e, TW_VAL_OK, NULL);
  f.e.trajectory._length = 0; /* no prediction */
  f.e.trajectory._buffer = NULL;
  expect_est(&f.e, TW_VAL_OK, NULL);
  good_estimate(&f);
  f.e.horizon = 0.0;
  f.e.axis_dir[0] = sqrt(0.5);
  f.e.axis_dir[1] = -sqrt(0.5);
  expect_est(&f.e, TW_VAL_OK, NULL);
}

/* Every double the monitor uses, element by element. */
static void estimate_nonfinite(void **state)
{
  static const struct { size_t off, n; } fld[] = {
    {offsetof(tiltwin_TwinEstimate, static_margin), 1}, {offsetof(tiltwin_TwinEstimate, dyn_energy_margin), 1},
    {offsetof(tiltwin_TwinEstimate, fa_measure), 1},    {offsetof(tiltwin_TwinEstimate, horizon), 1},
    {offsetof(tiltwin_TwinEstimate, time_to_tip), 1},   {offsetof(tiltwin_TwinEstimate, axis_dir), 3},
    {offsetof(tiltwin_TwinEstimate, axis_point), 3},    {offsetof(tiltwin_TwinEstimate, com), 3},
    {offsetof(tiltwin_TwinEstimate, tilt_angle), 1},
  };
  const double bad[2] = {NAN, -INFINITY};
  est_fixture f;
  (void)state;
  for (size_t i = 0; i < sizeof fld / sizeof fld[0]; i++)
    for (size_t k = 0; k < fld[i].n; k++)
      for (int b = 0; b < 2; b++) {
        good_estimate(&f);
        memcpy((unsigned char *)&f.e + fld[i].off + k * sizeof(double), &bad[b], sizeof(double));
        expect_est(&f.e, TW_VAL_NONFINITE, "estimate field margins/axis/com: not finite");
      }
}

/* The axis norm tolerance: 0.9 of it passes, 1.1 of it fails, on either side of 1. */
static void estimate_axis_norm(void **state)
{
  tw_val_limits lim = tw_val_limits_default();
  const char *text = "estimate field axis_dir: not a unit vector";
  est_fixture f;
  (void)state;
  good_estimate(&f);
  f.e.axis_dir[1] = 0.5;
  expect_est(&f.e, TW_VAL_AXIS_NORM, text);
  f.e.axis_dir[0] = f.e.axis_dir[1] = 0.0;
  expect_est(&f.e, TW_VAL_AXIS_NORM, text);
  f.e.axis_dir[2] = -(1.0 + 0.9 * lim.axis_norm_tol);
  expect_est(&f.e, TW_VAL_OK, NULL);
  f.e.axis_dir[2] = 1.0 - 0.9 * lim.axis_norm_tol;
  expect_est(&f.e, TW_VAL_OK, NULL);
  f.e.axis_dir[2] = 1.0 + 1.1 * lim.axis_norm_tol;
  expect_est(&f.e, TW_VAL_AXIS_NORM, text);
  f.e.axis_dir[2] = -(1.0 - 1.1 * lim.axis_norm_tol);
  expect_est(&f.e, TW_VAL_AXIS_NORM, text);
}

static void estimate_horizon_negative(void **state)
{
  est_fixture f;
  (void)state;
  good_estimate(&f);
  f.e.horizon = -0.1;
  expect_est(&f.e, TW_VAL_HORIZON_NEGATIVE, "estimate field horizon: negative");
}

static void estimate_trajectory_length(void **state)
{
  const char *text = "estimate field trajectory: too long";
  est_fixture f;
  (void)state;
  good_estimate(&f);
  f.e.trajectory._length = tiltwin_MAX_PRED + 1;
  expect_est(&f.e, TW_VAL_TRAJ_LENGTH, text);
  good_estimate(&f);
  f.e.trajectory._buffer = NULL; /* points announced, none there */
  expect_est(&f.e, TW_VAL_TRAJ_LENGTH, text);
}

static void estimate_trajectory_point(void **state)
{
  const char *text = "estimate field trajectory: non-finite or negative point";
  est_fixture f;
  (void)state;
  good_estimate(&f);
  f.pts[0].t = -0.01f;
  expect_est(&f.e, TW_VAL_TRAJ_POINT, text);
  good_estimate(&f);
  f.pts[NPTS - 1].t = NAN;
  expect_est(&f.e, TW_VAL_TRAJ_POINT, text);
  good_estimate(&f);
  f.pts[3].angle = NAN;
  expect_est(&f.e, TW_VAL_TRAJ_POINT, text);
  good_estimate(&f);
  f.pts[5].rate = INFINITY;
  expect_est(&f.e, TW_VAL_TRAJ_POINT, text);
  good_estimate(&f);
  f.pts[NPTS].angle = NAN; /* beyond _length: not part of the sample */
  expect_est(&f.e, TW_VAL_OK, NULL);
}

static void estimate_trajectory_order(void **state)
{
  est_fixture f;
  (void)state;
  good_estimate(&f);
  f.pts[5].t = f.pts[4].t - 0.001f;
  expect_est(&f.e, TW_VAL_TRAJ_ORDER, "estimate field trajectory: times not increasing");
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(accepts_good_sample),       cmocka_unit_test(rejects_nan_and_inf),
    cmocka_unit_test(rejects_bad_quaternion),    cmocka_unit_test(rejects_out_of_range),
    cmocka_unit_test(rejects_time_going_backwards), cmocka_unit_test(reasons_are_distinct),
    cmocka_unit_test(every_field_nonfinite_is_named), cmocka_unit_test(limits_are_inclusive),
    cmocka_unit_test(quaternion_tolerance),      cmocka_unit_test(steer_torque_range_and_null_detail),
    cmocka_unit_test(time_edges),
    cmocka_unit_test(accepts_good_estimate),     cmocka_unit_test(estimate_nonfinite),
    cmocka_unit_test(estimate_axis_norm),        cmocka_unit_test(estimate_horizon_negative),
    cmocka_unit_test(estimate_trajectory_length), cmocka_unit_test(estimate_trajectory_point),
    cmocka_unit_test(estimate_trajectory_order),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
