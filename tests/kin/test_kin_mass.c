/* test_kin_mass: body mass properties in O, totals by the parallel-axis
 * theorem and joint-induced velocities against hand-worked values. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tw_test.h"

#include "kin_fixture.h"
#include "twm_mass.h"

#define TOL 1e-9

/* Bodies of the simple chassis (kin_fixture.h) at joints j; asserts success. */
static void simple_bodies(const twm_joints *j, twm_bodyset *b)
{
  twm_chassis c;
  kin_simple_chassis(&c);
  assert_int_equal(twm_mass_bodies(&c, j, b), TWB_OK);
}

/* Lumped leg (arm 100 kg at 0.4 m, wheel 200 kg at 1 m): CoM 0.8 m along
 * the arm; Ixx = 1 + 10 = 11; Iyy = 2 + 20 + 100 0.4^2 + 200 0.2^2 = 46;
 * Izz = 2.5 + 10 + 16 + 8 = 36.5 (kg m^2). At zero angles the leg CoMs are
 * at (1.8, +-1, 0.5) and (-2.8, +-1, 0.5). */
static void test_leg_bodies_zero(void **state)
{
  (void)state;
  twm_joints j;
  twm_bodyset b;
  kin_joints(&j, 0, 0, 0, 0, 0);
  simple_bodies(&j, &b);
  assert_int_equal(b.n, 6);
  const double x[4] = {1.8, 1.8, -2.8, -2.8}, y[4] = {1, -1, 1, -1};
  for (int k = 0; k < 4; k++) {
    const twm_body_state *s = &b.body[TWM_BODY_LEG0 + k];
    assert_double_equal(s->mass, 300.0, TOL);
    assert_v3(s->com, x[k], y[k], 0.5, TOL);
    assert_v3(s->inertia[0], 11, 0, 0, TOL);
    assert_v3(s->inertia[1], 0, 46, 0, TOL);
    assert_v3(s->inertia[2], 0, 0, 36.5, TOL);
  }
}

/* Totals by hand: m = 1000 + 1000 + 4 300 = 3200 kg;
 * x = (500 - 1000 + 600 1.8 - 600 2.8) / 3200 = -0.34375 m,
 * z = (500 + 200 + 1200 0.5) / 3200 = 0.40625 m; about that CoM
 * Ixx = 1505.875, Iyy = 8165.75, Izz = 9415.875, Ixz = -196.875 kg m^2
 * (sum of own inertias plus m (|d|^2 E - d d^T) per body). */
static void test_totals_by_hand(void **state)
{
  (void)state;
  twm_joints j;
  twm_bodyset b;
  double m, com[3], I[3][3];
  kin_joints(&j, 0, 0, 0, 0, 0);
  simple_bodies(&j, &b);
  twm_mass_total(&b, &m, com, I);
  assert_double_equal(m, 3200.0, TOL);
  assert_v3(com, -0.34375, 0.0, 0.40625, TOL);
  assert_v3(I[0], 1505.875, 0.0, -196.875, 1e-8);
  assert_v3(I[1], 0.0, 8165.75, 0.0, 1e-8);
  assert_v3(I[2], -196.875, 0.0, 9415.875, 1e-8);
}

/* Two 1 kg bodies with no own inertia at (+-1, 0, 0): CoM at 0, Ixx = 0,
 * Iyy = Izz = 2 kg m^2. Adding a body's own inertia adds it unchanged. */
static void test_parallel_axis(void **state)
{
  (void)state;
  twm_bodyset b;
  double m, com[3], I[3][3];
  memset(&b, 0, sizeof b);
  b.n = 2;
  b.body[0].mass = b.body[1].mass = 1.0;
  b.body[0].com[0] = 1.0;
  b.body[1].com[0] = -1.0;
  twm_mass_total(&b, &m, com, I);
  assert_double_equal(m, 2.0, TOL);
  assert_v3(com, 0, 0, 0, TOL);
  assert_v3(I[0], 0, 0, 0, TOL);
  assert_v3(I[1], 0, 2, 0, TOL);
  assert_v3(I[2], 0, 0, 2, TOL);
  b.body[0].inertia[0][0] = 0.5;
  b.body[0].com[1] = 3.0; /* now d = (+-1, +-1.5, 0) from CoM (0, 1.5, 0) */
  twm_mass_total(&b, &m, com, I);
  assert_v3(com, 0, 1.5, 0, TOL);
  assert_double_equal(I[0][0], 0.5 + 2 * 1.5 * 1.5, TOL);
  assert_double_equal(I[0][1], -(1.0 * 1.5 + 1.0 * 1.5), TOL);
  assert_double_equal(I[2][2], 2 * (1.0 + 1.5 * 1.5), TOL);
}

/* gamma = 90 deg turns the rear frame's inertia axes: diag(100, 200, 250)
 * becomes diag(200, 100, 250); its CoM (-1, 0, 0.2) goes to (0, -1, 0.2). */
static void test_rear_rotated(void **state)
{
  (void)state;
  twm_joints j;
  twm_bodyset b;
  kin_joints(&j, M_PI / 2, 0, 0, 0, 0);
  simple_bodies(&j, &b);
  const twm_body_state *r = &b.body[TWM_BODY_REAR];
  assert_v3(r->com, 0, -1, 0.2, TOL);
  assert_v3(r->inertia[0], 200, 0, 0, TOL);
  assert_v3(r->inertia[1], 0, 100, 0, TOL);
}

/* v = omega x r: gamma_dot = 0.5 about z moves the rear CoM (-1, 0, 0.2) at
 * (0, -0.5, 0); theta_dot = 1 on FL (axis +y through (1, 1, 0.5)) moves its
 * CoM 0.8 m out at (0, 0, -0.8); on RL (axis -y through (-2, 1, 0.5)) with
 * gamma_dot: (0, 0, -0.8) + 0.5 z x (-2.8, 1, 0.5) = (-0.5, -1.4, -0.8). */
static void test_joint_velocities(void **state)
{
  (void)state;
  twm_joints j;
  twm_bodyset b;
  kin_joints(&j, 0, 0, 0, 0, 0);
  j.gamma_dot = 0.5;
  j.theta_dot[TWM_FL] = 1.0;
  j.theta_dot[TWM_RL] = 1.0;
  simple_bodies(&j, &b);
  assert_v3(b.body[TWM_BODY_FRONT].vel, 0, 0, 0, TOL);
  assert_v3(b.body[TWM_BODY_FRONT].omega, 0, 0, 0, TOL);
  assert_v3(b.body[TWM_BODY_REAR].vel, 0, -0.5, 0, TOL);
  assert_v3(b.body[TWM_BODY_REAR].omega, 0, 0, 0.5, TOL);
  assert_v3(b.body[TWM_BODY_LEG0 + TWM_FL].vel, 0, 0, -0.8, TOL);
  assert_v3(b.body[TWM_BODY_LEG0 + TWM_FL].omega, 0, 1, 0, TOL);
  assert_v3(b.body[TWM_BODY_LEG0 + TWM_FR].vel, 0, 0, 0, TOL);
  assert_v3(b.body[TWM_BODY_LEG0 + TWM_RL].vel, -0.5, -1.4, -0.8, TOL);
  assert_v3(b.body[TWM_BODY_LEG0 + TWM_RL].omega, 0, -1, 0.5, TOL);
  assert_v3(b.body[TWM_BODY_LEG0 + TWM_RR].vel, 0.5, -1.4, 0, TOL); /* 0.5 z x (-2.8, -1, .5) */
}

/* The velocities are the time derivatives of the CoMs: central difference
 * along q(t) = q + t qdot at general angles. */
static void test_velocity_is_derivative(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j, jp, jm;
  twm_bodyset b, bp, bm;
  const double h = 1e-6, rate[5] = {0.3, -0.4, 0.7, 0.2, -0.9};
  kin_simple_chassis(&c);
  kin_joints(&j, 0.4, 0.2, -0.1, 0.5, 0.3);
  j.gamma_dot = rate[0];
  for (int k = 0; k < 4; k++)
    j.theta_dot[k] = rate[k + 1];
  jp = jm = j;
  jp.gamma += h * rate[0];
  jm.gamma -= h * rate[0];
  for (int k = 0; k < 4; k++) {
    jp.theta[k] += h * rate[k + 1];
    jm.theta[k] -= h * rate[k + 1];
  }
  assert_int_equal(twm_mass_bodies(&c, &j, &b), TWB_OK);
  assert_int_equal(twm_mass_bodies(&c, &jp, &bp), TWB_OK);
  assert_int_equal(twm_mass_bodies(&c, &jm, &bm), TWB_OK);
  for (int i = 0; i < 6; i++)
    for (int d = 0; d < 3; d++)
      assert_double_equal(b.body[i].vel[d], (bp.body[i].com[d] - bm.body[i].com[d]) / (2 * h),
                         1e-7);
}

/* Mirror y -> -y with an off-centre leg CoM (arm inboard, y = -0.25 on the
 * left leg): (gamma, FL, FR, RL, RR) -> (-gamma, FR, FL, RR, RL) mirrors each
 * body: CoM y negated, inertia products with y negated. */
static void test_mirror(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j, jm;
  twm_bodyset b, bm;
  static const int mirror[6] = {0, 1, 2 + TWM_FR, 2 + TWM_FL, 2 + TWM_RR, 2 + TWM_RL};
  const double D[3] = {1, -1, 1};
  kin_simple_chassis(&c);
  c.leg.com[1] = -0.25;
  c.leg.com[2] = 0.1;
  kin_joints(&j, 0.3, 0.1, 0.4, -0.2, 0.6);
  kin_joints(&jm, -0.3, 0.4, 0.1, 0.6, -0.2);
  assert_int_equal(twm_mass_bodies(&c, &j, &b), TWB_OK);
  assert_int_equal(twm_mass_bodies(&c, &jm, &bm), TWB_OK);
  for (int i = 0; i < 6; i++) {
    const twm_body_state *s = &b.body[i], *t = &bm.body[mirror[i]];
    for (int d = 0; d < 3; d++) {
      assert_double_equal(t->com[d], D[d] * s->com[d], TOL);
      for (int e = 0; e < 3; e++)
        assert_double_equal(t->inertia[d][e], D[d] * D[e] * s->inertia[d][e], TOL);
    }
  }
  /* the left arm sits inboard: its CoM is nearer the centre line than a */
  assert_true(b.body[2 + TWM_FL].com[1] < 1.0 && b.body[2 + TWM_FR].com[1] > -1.0);
}

static void test_bad_args(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j;
  twm_bodyset b;
  kin_simple_chassis(&c);
  kin_joints(&j, 0, 0, 0, 0, 0);
  j.theta_dot[2] = NAN;
  assert_int_equal(twm_mass_bodies(&c, &j, &b), TWB_EINVAL);
  assert_int_equal(twm_mass_bodies(&c, NULL, &b), TWB_EINVAL);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_leg_bodies_zero),  cmocka_unit_test(test_totals_by_hand),
    cmocka_unit_test(test_parallel_axis),    cmocka_unit_test(test_rear_rotated),
    cmocka_unit_test(test_joint_velocities), cmocka_unit_test(test_velocity_is_derivative),
    cmocka_unit_test(test_mirror),           cmocka_unit_test(test_bad_args),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
