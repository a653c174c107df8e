/* Tests of twm_attitude: tilt about an axis from the IMU attitude, in the
 * heading-free gravity frame the twin publishes in (closed forms). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tw_test.h"

#include "twm_attitude.h"
#include "twm_types.h"

/* q = q_yaw(psi) * q_roll(phi): roll about body x, then heading psi. */
static void quat_yaw_roll(double psi, double phi, double q[4])
{
  double cy = cos(psi / 2), sy = sin(psi / 2), cr = cos(phi / 2), sr = sin(phi / 2);
  q[0] = cy * cr;
  q[1] = cy * sr;
  q[2] = sy * sr;
  q[3] = sy * cr;
}

static void level_has_no_tilt(void **state)
{
  (void)state;
  const double q[4] = {1, 0, 0, 0}, u[3] = {1, 0, 0};
  double t = 1.0;
  assert_int_equal(twm_attitude_tilt(q, u, &t), 0);
  assert_double_equal(t, 0.0, 1e-15);
}

static void roll_is_tilt_about_x_whatever_the_heading(void **state)
{
  (void)state;
  const double u[3] = {1, 0, 0}, mu[3] = {-1, 0, 0};
  for (double psi = -3.0; psi <= 3.0; psi += 0.75) {
    double q[4], t, tm;
    quat_yaw_roll(psi, 0.3, q);
    assert_int_equal(twm_attitude_tilt(q, u, &t), 0);
    assert_int_equal(twm_attitude_tilt(q, mu, &tm), 0);
    assert_double_equal(t, 0.3, 1e-12);
    assert_double_equal(tm, -0.3, 1e-12);
  }
}

static void pitch_is_no_tilt_about_x(void **state)
{
  (void)state;
  const double q[4] = {cos(0.1), 0, sin(0.1), 0}, u[3] = {1, 0, 0}, v[3] = {0, 1, 0};
  double t, tv;
  assert_int_equal(twm_attitude_tilt(q, u, &t), 0);
  assert_int_equal(twm_attitude_tilt(q, v, &tv), 0);
  assert_double_equal(t, 0.0, 1e-12);
  assert_double_equal(tv, 0.2, 1e-12); /* pitching nose down is +rotation about +y */
}

static void rate_is_gyro_projected(void **state)
{
  (void)state;
  const double u[3] = {2, 0, 0}, gyro[3] = {0.7, 0.0, 0.0};
  double q[4], r;
  quat_yaw_roll(1.2, 0.0, q);
  assert_int_equal(twm_attitude_tilt_rate(q, gyro, u, &r), 0);
  assert_double_equal(r, 0.7, 1e-12);
}

static void degenerate_input_is_refused(void **state)
{
  (void)state;
  const double q0[4] = {0, 0, 0, 0}, q[4] = {1, 0, 0, 0}, u0[3] = {0, 0, 0}, u[3] = {1, 0, 0};
  const double qn[4] = {NAN, 0, 0, 0};
  double t = 5.0;
  assert_int_equal(twm_attitude_tilt(q0, u, &t), TWB_EINVAL);
  assert_int_equal(twm_attitude_tilt(q, u0, &t), TWB_EINVAL);
  assert_int_equal(twm_attitude_tilt(qn, u, &t), TWB_EINVAL);
  assert_double_equal(t, 5.0, 0.0);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(level_has_no_tilt),
    cmocka_unit_test(roll_is_tilt_about_x_whatever_the_heading),
    cmocka_unit_test(pitch_is_no_tilt_about_x),
    cmocka_unit_test(rate_is_gyro_projected),
    cmocka_unit_test(degenerate_input_is_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
