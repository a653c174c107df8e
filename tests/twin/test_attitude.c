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

/* q0 turned by a constant body rate w for dt (q1 = q0 exp(w dt / 2)) gives
 * back w, for small and large turns and with q1's sign flipped; the turn
 * longer than pi comes back as the shorter one the other way. */
static void body_rate_inverts_a_constant_turn(void **state)
{
  (void)state;
  const double w[3] = {0.3, -1.2, 0.7}, dts[] = {1e-4, 0.01, 0.5, 2.0};
  double q0[4], wn = sqrt(0.09 + 1.44 + 0.49);
  quat_yaw_roll(0.8, -0.3, q0);
  for (size_t i = 0; i < sizeof dts / sizeof dts[0]; i++) {
    double h = 0.5 * wn * dts[i], s = sin(h) / wn, e[4] = {cos(h), s * w[0], s * w[1], s * w[2]}, q1[4], r[3];
    q1[0] = q0[0] * e[0] - q0[1] * e[1] - q0[2] * e[2] - q0[3] * e[3];
    q1[1] = q0[0] * e[1] + q0[1] * e[0] + q0[2] * e[3] - q0[3] * e[2];
    q1[2] = q0[0] * e[2] - q0[1] * e[3] + q0[2] * e[0] + q0[3] * e[1];
    q1[3] = q0[0] * e[3] + q0[1] * e[2] - q0[2] * e[1] + q0[3] * e[0];
    double turn = wn * dts[i], k = turn < M_PI ? 1.0 : (turn - 2.0 * M_PI) / turn;
    for (int sign = 1; sign >= -1; sign -= 2) {
      double qs[4] = {sign * q1[0], sign * q1[1], sign * q1[2], sign * q1[3]};
      assert_int_equal(twm_attitude_body_rate(q0, qs, dts[i], r), 0);
      for (int c = 0; c < 3; c++)
        assert_double_equal(r[c], k * w[c], 1e-9 * wn / fmin(dts[i], 1.0));
    }
  }
  double r[3], zero[4] = {0, 0, 0, 0};
  assert_int_equal(twm_attitude_body_rate(q0, q0, 0.01, r), 0);
  assert_double_equal(fabs(r[0]) + fabs(r[1]) + fabs(r[2]), 0.0, 1e-12);
  assert_int_equal(twm_attitude_body_rate(q0, q0, 0.0, r), TWB_EINVAL);
  assert_int_equal(twm_attitude_body_rate(zero, q0, 0.01, r), TWB_EINVAL);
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
    cmocka_unit_test(body_rate_inverts_a_constant_turn),
    cmocka_unit_test(degenerate_input_is_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
