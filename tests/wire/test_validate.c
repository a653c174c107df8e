/* Unit tests of tw_validate: every kind of bad ChassisState and TwinEstimate
 * sample is rejected with its own reason; the time rules with and without a
 * receiver clock, and the recovery of a vehicle whose clock was polluted or
 * really moved. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "tw_traj.h"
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
  s = good_sample(); s.drive_torque[2] = -2e5; expect(&s, INT64_MIN, TW_VAL_DRIVE_RANGE);
}

/* A nonzero sensor status is refused before anything else is looked at. */
static void rejects_sensor_status(void **state)
{
  (void)state;
  tiltwin_ChassisState s = good_sample();
  s.status = 0x4;
  expect(&s, INT64_MIN, TW_VAL_STATUS);
  s.gyro[0] = NAN; /* the machine said the reading is invalid: that is the reason */
  expect(&s, INT64_MIN, TW_VAL_STATUS);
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
    {"drive_torque", offsetof(tiltwin_ChassisState, drive_torque), 4},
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
  CASE(drive_torque[3], lim.max_drive_torque, TW_VAL_DRIVE_RANGE);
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

/* Time: the first sample may start at 0; later ones must strictly
 * increase, by at most max_time_jump without a receiver clock. */
static void time_edges(void **state)
{
  tw_val_limits lim = tw_val_limits_default();
  tiltwin_ChassisState s = good_sample();
  const int64_t jump = (int64_t)(lim.max_time_jump * 1e9);
  (void)state;
  s.t_ns = 0;
  expect(&s, INT64_MIN, TW_VAL_OK);
  s.t_ns = 1;
  expect(&s, 0, TW_VAL_OK);
  s.t_ns = INT64_MAX;
  expect(&s, INT64_MAX - 1, TW_VAL_OK);
  expect(&s, INT64_MAX, TW_VAL_TIME_REPEATED);
  expect(&s, 20000000, TW_VAL_TIME_JUMP); /* a sample from the far future */
  s.t_ns = 20000000 + jump;
  expect(&s, 20000000, TW_VAL_OK);
  s.t_ns++;
  expect(&s, 20000000, TW_VAL_TIME_JUMP);
  s.t_ns = -1;
  expect(&s, 0, TW_VAL_TIME_NEGATIVE);
}

/* ------------------------------------------------------------ receiver clock */

#define MS 1000000LL
#define S 1000000000LL

typedef struct stream {
  tw_val_limits lim;
  tw_val_clock c;
  tiltwin_ChassisState s;
} stream;

static void stream_start(stream *x)
{
  x->lim = tw_val_limits_default();
  tw_val_clock_init(&x->c);
  x->s = good_sample();
}

/* Offers the sample at data time t, received at rx, and records the verdict. */
static tw_val_result offer(stream *x, int64_t t, int64_t rx)
{
  char why[160];
  x->s.t_ns = t;
  tw_val_result r = tw_validate_state_at(&x->s, &x->lim, &x->c, rx, why, sizeof why);
  if (r != TW_VAL_OK)
    assert_non_null(strstr(why, tw_val_name(r)));
  tw_val_clock_note(&x->c, t, rx, r);
  return r;
}

/* Data time may not run ahead of the receiver's clock by more than
 * max_time_lead; a rejected sample does not move the vehicle's clock, and
 * the next good sample is taken (the polluted vehicle recovers). */
static void time_ahead_of_receiver(void **state)
{
  stream x;
  (void)state;
  stream_start(&x);
  assert_int_equal(offer(&x, 100 * S, 7 * S), TW_VAL_OK);
  assert_int_equal(offer(&x, 100 * S + 10 * MS, 7 * S + 10 * MS), TW_VAL_OK);
  assert_int_equal(offer(&x, 103 * S, 7 * S + 20 * MS), TW_VAL_TIME_AHEAD); /* 3 s in the future */
  assert_int_equal(x.c.t_ns, 100 * S + 10 * MS);
  assert_int_equal(offer(&x, 100 * S + 30 * MS, 7 * S + 30 * MS), TW_VAL_OK);
  assert_int_equal(offer(&x, 101 * S + 40 * MS, 7 * S + 40 * MS), TW_VAL_OK); /* exactly max_time_lead ahead */
  assert_int_equal(offer(&x, 102 * S + 50 * MS + 1, 7 * S + 50 * MS), TW_VAL_TIME_AHEAD);
  assert_int_equal(offer(&x, INT64_MAX, 7 * S + 60 * MS), TW_VAL_TIME_JUMP);
  assert_int_equal(offer(&x, 101 * S + 70 * MS, 7 * S + 70 * MS), TW_VAL_OK);
}

/* A vehicle back from a silence longer than max_time_jump is taken when the
 * receiver's clock saw that silence pass too; without a clock it is a jump. */
static void long_silence_seen_by_receiver(void **state)
{
  stream x;
  (void)state;
  stream_start(&x);
  assert_int_equal(offer(&x, 10 * S, 0), TW_VAL_OK);
  assert_int_equal(offer(&x, 40 * S, 30 * S), TW_VAL_OK);
  assert_int_equal(offer(&x, 80 * S, 31 * S), TW_VAL_TIME_JUMP);
  x.s.t_ns = 80 * S;
  assert_int_equal(tw_validate_state(&x.s, &x.lim, 40 * S, NULL, 0), TW_VAL_TIME_JUMP);
}

/* The reference is the most punctual accepted sample: one the receiver took
 * late does not make the prompt ones after it look ahead; a source running
 * faster than real time (the plant's --fast) is never ahead of its own pace. */
static void reference_and_fast_source(void **state)
{
  stream x;
  (void)state;
  stream_start(&x);
  assert_int_equal(offer(&x, 1 * S, 1 * S), TW_VAL_OK);
  assert_int_equal(offer(&x, 1 * S + 10 * MS, 2 * S + 510 * MS), TW_VAL_OK); /* taken 1.5 s late */
  assert_int_equal(offer(&x, 2 * S + 520 * MS, 2 * S + 520 * MS), TW_VAL_OK);
  assert_int_equal(x.c.lead_ns, 0);
  stream_start(&x);
  for (int64_t k = 0; k < 3000; k++) /* 30 s of data in 3 s */
    assert_int_equal(offer(&x, k * 10 * MS, k * MS), TW_VAL_OK);
}

/* A clock that really moved (a restarted source: time far back; a clock
 * stepped forward) is rejected for time_resync of the receiver's clock, then
 * taken; without a receiver clock it never is. */
static void moved_clock_resyncs(void **state)
{
  stream x;
  int64_t rx = 50 * S, t = 0;
  (void)state;
  stream_start(&x);
  assert_int_equal(offer(&x, 600 * S, rx), TW_VAL_OK);
  for (; rx < 51 * S; rx += 10 * MS, t += 10 * MS)
    assert_int_equal(offer(&x, t, rx), TW_VAL_TIME_BACKWARDS);
  assert_int_equal(offer(&x, t, rx), TW_VAL_OK);
  assert_int_equal(x.c.t_ns, t);
  assert_int_equal(offer(&x, t + 10 * MS, rx + 10 * MS), TW_VAL_OK);
  t += 20 * MS + 3600 * S; /* stepped an hour forward */
  for (rx += 20 * MS; rx < 52 * S + 20 * MS; rx += 10 * MS, t += 10 * MS)
    assert_int_not_equal(offer(&x, t, rx), TW_VAL_OK);
  assert_int_equal(offer(&x, t, rx), TW_VAL_OK);
  assert_int_equal(offer(&x, t + 10 * MS, rx + 10 * MS), TW_VAL_OK);
  stream_start(&x);
  assert_int_equal(offer(&x, 600 * S, TW_VAL_NO_CLOCK), TW_VAL_OK);
  for (t = 0; t < 5 * S; t += 10 * MS)
    assert_int_equal(offer(&x, t, TW_VAL_NO_CLOCK), TW_VAL_TIME_BACKWARDS);
}

/* Garbage times (ten years ahead, two seconds ahead of the receiver's clock, halfway back, in turn)
 * for 3 s of the receiver's clock follow no timeline: the clock never
 * resyncs to them, and the vehicle's next good sample is taken. */
static void garbage_times_never_resync(void **state)
{
  stream x;
  int64_t rx = 10 * S, t0 = 100 * S;
  const int64_t year = 365LL * 24 * 3600 * S;
  (void)state;
  stream_start(&x);
  assert_int_equal(offer(&x, t0, rx), TW_VAL_OK);
  for (int k = 0; rx < 13 * S; k++) {
    rx += MS / 10; /* 10 000 a second */
    int64_t t = k % 3 == 0 ? t0 + 10 * year : k % 3 == 1 ? t0 + (rx - 10 * S) + 2 * S : t0 / 2;
    assert_int_not_equal(offer(&x, t, rx), TW_VAL_OK);
  }
  assert_int_equal(x.c.t_ns, t0);
  assert_int_equal(offer(&x, t0 + 10 * MS, rx + 10 * MS), TW_VAL_OK);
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
  assert_int_equal(tw_validate_estimate(e, &lim, INT64_MIN, why, sizeof why), want);
  assert_string_equal(why, want == TW_VAL_OK ? "" : text);
  assert_int_equal(tw_validate_estimate(e, &lim, INT64_MIN, NULL, 0), want);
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

/* The trajectory as today's twins send it (tw_traj.h): traj_t, traj_angle,
 * traj_rate, NPTS points, the fixture's old-form points still there. */
typedef struct cur_fixture {
  est_fixture f;
  float t[tiltwin_MAX_PRED + 1], angle[tiltwin_MAX_PRED + 1], rate[tiltwin_MAX_PRED + 1];
} cur_fixture;

static void point_to(dds_sequence_float *q, float *buf)
{
  q->_buffer = buf;
  q->_length = NPTS;
  q->_maximum = tiltwin_MAX_PRED + 1;
}

/* good_estimate's, its points in the traj_* sequences, the old member empty. */
static void good_current(cur_fixture *c)
{
  good_estimate(&c->f);
  c->f.e.trajectory._length = 0;
  for (int k = 0; k < tiltwin_MAX_PRED + 1; k++) {
    c->t[k] = 0.03f * (float)k;
    c->angle[k] = 0.01f;
    c->rate[k] = 0.0f;
  }
  point_to(&c->f.e.traj_t, c->t);
  point_to(&c->f.e.traj_angle, c->angle);
  point_to(&c->f.e.traj_rate, c->rate);
}

static void current_trajectory_accepted(void **state)
{
  cur_fixture c;
  (void)state;
  good_current(&c);
  expect_est(&c.f.e, TW_VAL_OK, NULL);
  assert_int_equal(tw_traj_length(&c.f.e), NPTS);
  assert_true(tw_traj_point(&c.f.e, 2).t == c.t[2] && tw_traj_point(&c.f.e, 2).angle == 0.01f);
  c.t[4] = c.t[3]; /* a repeated time is no going back */
  expect_est(&c.f.e, TW_VAL_OK, NULL);
  c.f.e.traj_t._length = c.f.e.traj_angle._length = c.f.e.traj_rate._length = tiltwin_MAX_PRED;
  expect_est(&c.f.e, TW_VAL_OK, NULL);
  /* both forms: the traj_* sequences are read, the old member's points not */
  good_current(&c);
  c.f.e.trajectory._length = NPTS;
  c.f.pts[1].angle = NAN;
  expect_est(&c.f.e, TW_VAL_OK, NULL);
  assert_true(tw_traj_point(&c.f.e, 1).angle == 0.01f);
}

static void current_trajectory_length(void **state)
{
  const char *text = "estimate field traj_t/traj_angle/traj_rate: too long";
  const char *unequal = "estimate field traj_t/traj_angle/traj_rate: lengths differ";
  cur_fixture c;
  dds_sequence_float *q[3];
  (void)state;
  for (int i = 0; i < 3; i++) {
    good_current(&c);
    q[0] = &c.f.e.traj_t, q[1] = &c.f.e.traj_angle, q[2] = &c.f.e.traj_rate;
    q[i]->_length = NPTS - 1;
    expect_est(&c.f.e, TW_VAL_TRAJ_LENGTH, unequal);
    q[i]->_length = NPTS + 1;
    expect_est(&c.f.e, TW_VAL_TRAJ_LENGTH, unequal);
    q[0]->_length = q[1]->_length = q[2]->_length = tiltwin_MAX_PRED + 1;
    expect_est(&c.f.e, TW_VAL_TRAJ_LENGTH, text);
    good_current(&c);
    q[i]->_buffer = NULL; /* points announced, none there */
    expect_est(&c.f.e, TW_VAL_TRAJ_LENGTH, text);
  }
}

static void current_trajectory_points(void **state)
{
  const char *text = "estimate field traj_t/traj_angle/traj_rate: non-finite or negative point";
  cur_fixture c;
  (void)state;
  good_current(&c);
  c.t[0] = -0.01f;
  expect_est(&c.f.e, TW_VAL_TRAJ_POINT, text);
  good_current(&c);
  c.t[NPTS - 1] = NAN;
  expect_est(&c.f.e, TW_VAL_TRAJ_POINT, text);
  good_current(&c);
  c.angle[3] = NAN;
  expect_est(&c.f.e, TW_VAL_TRAJ_POINT, text);
  good_current(&c);
  c.rate[5] = -INFINITY;
  expect_est(&c.f.e, TW_VAL_TRAJ_POINT, text);
  good_current(&c);
  c.angle[NPTS] = NAN; /* beyond the length: not part of the sample */
  expect_est(&c.f.e, TW_VAL_OK, NULL);
  good_current(&c);
  c.t[5] = c.t[4] - 0.001f;
  expect_est(&c.f.e, TW_VAL_TRAJ_ORDER, "estimate field traj_t/traj_angle/traj_rate: times not increasing");
}

/* An estimate's time against the vehicle's previous accepted estimate, as a state's. */
static void estimate_time(void **state)
{
  tw_val_limits lim = tw_val_limits_default();
  char why[160];
  est_fixture f;
  tw_val_clock c;
  (void)state;
  good_estimate(&f);
  assert_int_equal(tw_validate_estimate(&f.e, &lim, f.e.t_ns - 10 * MS, NULL, 0), TW_VAL_OK);
  assert_int_equal(tw_validate_estimate(&f.e, &lim, f.e.t_ns + 10 * MS, why, sizeof why), TW_VAL_TIME_BACKWARDS);
  assert_string_equal(why, "time-backwards: estimate t_ns = 20000000 after 30000000");
  assert_int_equal(tw_validate_estimate(&f.e, &lim, f.e.t_ns, NULL, 0), TW_VAL_TIME_REPEATED);
  f.e.t_ns = INT64_MAX;
  assert_int_equal(tw_validate_estimate(&f.e, &lim, 20000000, why, sizeof why), TW_VAL_TIME_JUMP);
  assert_non_null(strstr(why, "time-jump: estimate t_ns = 9223372036854775807"));
  f.e.t_ns = -1;
  assert_int_equal(tw_validate_estimate(&f.e, &lim, INT64_MIN, NULL, 0), TW_VAL_TIME_NEGATIVE);
  tw_val_clock_init(&c);
  f.e.t_ns = 5 * S;
  tw_val_clock_note(&c, f.e.t_ns, 0, tw_validate_estimate_at(&f.e, &lim, &c, 0, NULL, 0));
  f.e.t_ns = 8 * S;
  assert_int_equal(tw_validate_estimate_at(&f.e, &lim, &c, 1 * S, NULL, 0), TW_VAL_TIME_AHEAD);
  f.pts[2].t = NAN; /* the fields first */
  assert_int_equal(tw_validate_estimate_at(&f.e, &lim, &c, 1 * S, NULL, 0), TW_VAL_TRAJ_POINT);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(accepts_good_sample),       cmocka_unit_test(rejects_nan_and_inf),
    cmocka_unit_test(rejects_bad_quaternion),    cmocka_unit_test(rejects_out_of_range),
    cmocka_unit_test(rejects_time_going_backwards), cmocka_unit_test(reasons_are_distinct),
    cmocka_unit_test(every_field_nonfinite_is_named), cmocka_unit_test(limits_are_inclusive),
    cmocka_unit_test(quaternion_tolerance),      cmocka_unit_test(steer_torque_range_and_null_detail),
    cmocka_unit_test(time_edges),              cmocka_unit_test(rejects_sensor_status),
    cmocka_unit_test(time_ahead_of_receiver),  cmocka_unit_test(long_silence_seen_by_receiver),
    cmocka_unit_test(reference_and_fast_source), cmocka_unit_test(moved_clock_resyncs),
    cmocka_unit_test(garbage_times_never_resync),
    cmocka_unit_test(accepts_good_estimate),     cmocka_unit_test(estimate_nonfinite),
    cmocka_unit_test(estimate_axis_norm),        cmocka_unit_test(estimate_horizon_negative),
    cmocka_unit_test(estimate_trajectory_length), cmocka_unit_test(estimate_trajectory_point),
    cmocka_unit_test(current_trajectory_accepted), cmocka_unit_test(current_trajectory_length),
    cmocka_unit_test(current_trajectory_points),
    cmocka_unit_test(estimate_trajectory_order), cmocka_unit_test(estimate_time),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
