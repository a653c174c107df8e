/* Unit tests of tw_validate: every kind of bad sample is rejected with its own reason. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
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

static void reasons_are_distinct(void **state)
{
  (void)state;
  for (int a = 0; a < TW_VAL_COUNT; a++)
    for (int b = a + 1; b < TW_VAL_COUNT; b++)
      assert_string_not_equal(tw_val_name((tw_val_result)a), tw_val_name((tw_val_result)b));
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(accepts_good_sample),       cmocka_unit_test(rejects_nan_and_inf),
    cmocka_unit_test(rejects_bad_quaternion),    cmocka_unit_test(rejects_out_of_range),
    cmocka_unit_test(rejects_time_going_backwards), cmocka_unit_test(reasons_are_distinct),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
