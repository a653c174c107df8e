/* test_model_predict: the chassis tilt prediction with prescribed leg and
 * steering motion: joint profiles, agreement with the rigid-body model when
 * nothing moves, mirror symmetry, CVODE vs a fine fixed step, and the
 * physical trends of leg and steering actions. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "tw_test.h"

#include "model_fixture.h"
#include "chassis_fixture.h"
#include "twm_chassis.h"
#include "twm_kin.h"
#include "twm_mass.h"
#include "twm_predict.h"

#define W0 (60 * TWB_RAD_PER_DEG) /* initial tilt rate: an obstacle strike, illustrative */

/* Tilting to the right (about FR-RR, FL lifted) or its mirror to the left. */
static twm_chassis_tilt stance(const fixture *f, int right)
{
  twm_chassis_tilt ct;
  memset(&ct, 0, sizeof ct);
  ct.chassis = &f->c;
  ct.wheel_a = right ? TWM_FR : TWM_FL;
  ct.wheel_b = right ? TWM_RR : TWM_RL;
  ct.wheel_c = right ? TWM_FL : TWM_FR;
  for (int k = 0; k < TWM_NWHEELS; k++)
    ct.j0.theta[k] = f->c.leg_angle0;
  return ct;
}

static twm_prediction run(fixture *f, const twm_chassis_tilt *ct, const twm_tilt_config *cfg)
{
  twm_prediction p;
  assert_int_equal(twm_predict_chassis(f->sol, ct, 0.0, W0, 3.0, 64, cfg, &p), TWB_OK);
  return p;
}

/* From theta0 = 20 deg at 60 deg/s^2: the 20 deg/s limit is reached after
 * 1/3 s at 20 + 10/3 deg; the 45 deg stop after (45 - 20 - 10/3) / 20 s more. */
static void test_joint_profile(void **state)
{
  fixture *f = *state;
  twm_joints j0, j;
  memset(&j0, 0, sizeof j0);
  j0.theta[0] = 20 * TWB_RAD_PER_DEG;
  j0.theta_ddot[0] = 60 * TWB_RAD_PER_DEG;
  j0.gamma_ddot = -30 * TWB_RAD_PER_DEG;
  twm_predict_joints_at(&f->c, &j0, 0.2, &j);
  assert_double_equal(j.theta[0], 20 * TWB_RAD_PER_DEG + 0.5 * 60 * TWB_RAD_PER_DEG * 0.04, 1e-12);
  assert_double_equal(j.theta_dot[0], 12 * TWB_RAD_PER_DEG, 1e-12);
  assert_double_equal(j.theta_ddot[0], 60 * TWB_RAD_PER_DEG, 1e-12);
  twm_predict_joints_at(&f->c, &j0, 1.0, &j);
  assert_double_equal(j.theta[0], (20 + 10.0 / 3 + 20 * (1.0 - 1.0 / 3)) * TWB_RAD_PER_DEG, 1e-12);
  assert_double_equal(j.theta_dot[0], 20 * TWB_RAD_PER_DEG, 1e-12);
  assert_double_equal(j.theta_ddot[0], 0.0, 0.0);
  twm_predict_joints_at(&f->c, &j0, 2.0, &j);
  assert_double_equal(j.theta[0], 45 * TWB_RAD_PER_DEG, 1e-12);
  assert_double_equal(j.theta_dot[0], 0.0, 0.0);
  assert_double_equal(j.gamma_dot, -20 * TWB_RAD_PER_DEG, 1e-12); /* steering rate limit */
  assert_double_equal(j.theta[1], 0.0, 0.0);           /* untouched joints stay */
}

/* Nothing moves: the chassis is one rigid body, so the prediction equals
 * twm_predict_rigid on the level stance's support with the total mass. */
static void test_rigid_when_joints_still(void **state)
{
  fixture *f = *state;
  twm_chassis_tilt ct = stance(f, 1);
  twm_prediction pc = run(f, &ct, NULL), pr;
  double cen[4][3], com[3], I[3][3], m;
  twm_bodyset b;
  twm_support s;
  assert_int_equal(twm_kin_wheel_centres(&f->c, &ct.j0, cen), TWB_OK);
  assert_int_equal(twm_mass_bodies(&f->c, &ct.j0, &b), TWB_OK);
  twm_mass_total(&b, &m, com, I);
  for (int k = 0; k < 4; k++)
    cen[k][2] -= f->c.r; /* level stance: O axes are ground axes */
  assert_int_equal(twm_support_build(CP3(cen), NULL, 4, com, &s), TWB_OK);
  int edge = -1;
  for (int i = 0; i < s.n; i++)
    if (s.edge[i].from == TWM_FR && s.edge[i].to == TWM_RR)
      edge = i;
  assert_true(edge >= 0);
  assert_int_equal(twm_predict_rigid(f->sol, &s, edge, m, CP3(I), NULL, f->c.gravity, 0.0, W0, 3.0,
                                     64, NULL, &pr),
                   TWB_OK);
  assert_double_equal(pc.peak_tilt, pr.peak_tilt, 1e-9);
  assert_double_equal(pc.time_to_peak, pr.time_to_peak, 1e-7);
  assert_double_equal(pc.run.t_touch, pr.run.t_touch, 1e-7);
}

/* The chassis is mirror-symmetric about its x-z plane: tilting right while
 * lifting the right legs and steering left equals the mirror to the left. */
static void test_mirror_symmetry(void **state)
{
  fixture *f = *state;
  twm_chassis_tilt r = stance(f, 1), l = stance(f, 0);
  r.j0.theta_ddot[TWM_FR] = r.j0.theta_ddot[TWM_RR] = 60 * TWB_RAD_PER_DEG;
  l.j0.theta_ddot[TWM_FL] = l.j0.theta_ddot[TWM_RL] = 60 * TWB_RAD_PER_DEG;
  r.j0.gamma_ddot = -30 * TWB_RAD_PER_DEG; /* gamma < 0 steers left (docs/kinematics.md) */
  l.j0.gamma_ddot = 30 * TWB_RAD_PER_DEG;
  twm_prediction pr = run(f, &r, NULL), pl = run(f, &l, NULL);
  assert_double_equal(pr.peak_tilt, pl.peak_tilt, 1e-9);
  assert_double_equal(pr.time_to_peak, pl.time_to_peak, 1e-7);
  assert_int_equal(pr.run.n, pl.run.n);
  for (int i = 0; i < pr.run.n; i++)
    assert_double_equal(pr.run.sample[i].phi, pl.run.sample[i].phi, 1e-8);
}

/* With legs moving (and hitting their rate limit), CVODE and a 1e-4 s
 * fixed step agree to the fixed step's first-order error. */
static void test_cvode_vs_fine_fixed_step(void **state)
{
  fixture *f = *state;
  twm_chassis_tilt ct = stance(f, 1);
  twm_tilt_config cfg = twm_tilt_default_config();
  ct.j0.theta_ddot[TWM_FR] = ct.j0.theta_ddot[TWM_RR] = 60 * TWB_RAD_PER_DEG;
  twm_prediction c = run(f, &ct, NULL);
  cfg.method = TWM_TILT_FIXED;
  cfg.dt_fixed = 1e-4;
  twm_prediction x = run(f, &ct, &cfg);
  assert_double_equal(x.peak_tilt, c.peak_tilt, cfg.dt_fixed * W0);
  assert_double_equal(x.run.t_touch, c.run.t_touch, 1e-3);
}

/* The Chebyshev interpolants reproduce the direct evaluation: legs and
 * steering moving, through the rate-limit kinks. */
static void test_interpolated_equals_exact(void **state)
{
  fixture *f = *state;
  twm_chassis_tilt ct = stance(f, 1);
  ct.j0.theta_ddot[TWM_FR] = ct.j0.theta_ddot[TWM_RR] = 60 * TWB_RAD_PER_DEG;
  ct.j0.theta_ddot[TWM_FL] = -60 * TWB_RAD_PER_DEG;
  ct.j0.gamma_ddot = -30 * TWB_RAD_PER_DEG;
  twm_prediction fast = run(f, &ct, NULL);
  ct.exact_coeffs = 1;
  twm_prediction exact = run(f, &ct, NULL);
  /* to the solver's own accuracy (rtol 1e-8): the step sequences differ */
  assert_double_equal(fast.peak_tilt, exact.peak_tilt, 1e-8);
  assert_double_equal(fast.time_to_peak, exact.time_to_peak, 1e-7);
  assert_double_equal(fast.run.t_touch, exact.run.t_touch, 1e-7);
  assert_int_equal(fast.run.n, exact.run.n);
  for (int i = 0; i < fast.run.n; i++)
    assert_double_equal(fast.run.sample[i].phi, exact.run.sample[i].phi, 1e-7);
}

static double peak_with(fixture *f, const int legs[4], double leg_acc, double steer_acc)
{
  twm_chassis_tilt ct = stance(f, 1);
  for (int k = 0; k < TWM_NWHEELS; k++)
    ct.j0.theta_ddot[k] = legs[k] * leg_acc;
  ct.j0.gamma_ddot = steer_acc;
  return run(f, &ct, NULL).peak_tilt;
}

/* Peak tilt (rad) tilting right with the articulation at gamma (rad),
 * gamma_dot (rad/s) and gamma_ddot (rad/s^2) at the start, legs still. */
static double peak_steering(fixture *f, double gamma, double gamma_dot, double gamma_ddot)
{
  twm_chassis_tilt ct = stance(f, 1);
  ct.j0.gamma = gamma;
  ct.j0.gamma_dot = gamma_dot;
  ct.j0.gamma_ddot = gamma_ddot;
  return run(f, &ct, NULL).peak_tilt;
}

/* The paper's three comparisons, tilting right (FL lifted): lifting the
 * tilting-side legs (theta up: that frame side rises) lowers the peak,
 * shortening them raises it; shortening the other side helps a little,
 * lifting it hurts a little; lifting the tilting side beats shortening the
 * other side; all as the paper finds. Steering is the other way round from
 * the paper: steering to the tilting side (right, gamma > 0) swings the
 * rear's mass toward the tip axis and raises the peak, steering away lowers
 * it (docs/model.md section 6: the model has no turn, only the tilt). */
static void test_paper_trends(void **state)
{
  fixture *f = *state;
  const int none[4] = {0, 0, 0, 0}, tilt_side[4] = {0, 1, 0, 1}, other_side[4] = {1, 0, 1, 0};
  double base = peak_with(f, none, 0, 0), a = 60 * TWB_RAD_PER_DEG, toward = 30 * TWB_RAD_PER_DEG;
  assert_true(peak_with(f, tilt_side, a, 0) < base);
  assert_true(peak_with(f, tilt_side, -a, 0) > base);
  assert_true(peak_with(f, other_side, -a, 0) < base);
  assert_true(peak_with(f, other_side, a, 0) > base);
  assert_true(peak_with(f, none, 0, toward) > base);
  assert_true(peak_with(f, none, 0, -toward) < base);
  assert_true(peak_with(f, tilt_side, a, 0) < peak_with(f, other_side, -a, 0));
}

/* Where the model's steering effect comes from (docs/model.md section 6):
 * not from where the articulation puts the mass. Tilting right, the
 * machine already turned to the right (gamma = +4 deg, the articulation at
 * the peak of a 30 deg/s^2 start) or turning right at a steady 15 deg/s
 * tilts less than straight (the tail swings the rear wheel on the axis
 * outward more than the CoM); starting the turn from rest at 30 deg/s^2
 * tilts more: the effect is the articulation's acceleration. */
static void test_steering_effect_is_the_acceleration(void **state)
{
  fixture *f = *state;
  double d = TWB_RAD_PER_DEG, base = peak_steering(f, 0, 0, 0);
  assert_true(peak_steering(f, 4 * d, 0, 0) < base);
  assert_true(peak_steering(f, -4 * d, 0, 0) > base);
  assert_true(peak_steering(f, 0, 15 * d, 0) < base);
  assert_true(peak_steering(f, 0, 0, 30 * d) > base);
}

/* Bit for bit the same double (NaN included). */
static void assert_same_bits(double a, double b)
{
  assert_memory_equal(&a, &b, sizeof a);
}

static void assert_same_prediction(const twm_prediction *a, const twm_prediction *b)
{
  assert_int_equal(a->run.n, b->run.n);
  for (int k = 0; k < a->run.n; k++) {
    assert_same_bits(a->run.sample[k].phi, b->run.sample[k].phi);
    assert_same_bits(a->run.sample[k].phi_dot, b->run.sample[k].phi_dot);
    assert_same_bits(a->run.sample[k].energy, b->run.sample[k].energy);
  }
  assert_int_equal(a->tips_over, b->tips_over);
  assert_same_bits(a->time_to_tip, b->time_to_tip);
  assert_same_bits(a->peak_tilt, b->peak_tilt);
  assert_same_bits(a->time_to_peak, b->time_to_peak);
  assert_int_equal(a->run.steps, b->run.steps);
}

/* The caller's bodies (ct.bodies0) change nothing, whatever velocities they
 * carry: standing still, turning at 3 m/s, or with a leg moving, the
 * prediction from the poses, and from bodies moving at other rates than
 * j0's, is the one that builds its own, to the bit. */
static void test_given_bodies_change_nothing(void **state)
{
  fixture *f = *state;
  for (int c = 0; c < 3; c++) {
    twm_chassis_tilt ct = stance(f, 1);
    twm_joints moving;
    twm_bodyset poses, fast;
    ct.j0.gamma = 4 * TWB_RAD_PER_DEG;
    if (c == 1) {
      ct.speed = 3.0;
      ct.turn_change_only = 1;
    } else if (c == 2) {
      ct.j0.theta_ddot[TWM_FL] = 60 * TWB_RAD_PER_DEG;
    }
    twm_prediction own = run(f, &ct, NULL);
    moving = ct.j0;
    moving.gamma_dot = 0.2;
    for (int k = 0; k < TWM_NWHEELS; k++)
      moving.theta_dot[k] = 0.3;
    assert_int_equal(twm_mass_poses(&f->c, &ct.j0, &poses), TWB_OK);
    assert_int_equal(twm_mass_bodies(&f->c, &moving, &fast), TWB_OK);
    ct.bodies0 = &poses;
    twm_prediction from_poses = run(f, &ct, NULL);
    ct.bodies0 = &fast;
    twm_prediction from_fast = run(f, &ct, NULL);
    assert_same_prediction(&own, &from_poses);
    assert_same_prediction(&own, &from_fast);
  }
}

static void test_bad_arguments(void **state)
{
  fixture *f = *state;
  twm_chassis_tilt ct = stance(f, 1);
  twm_prediction p;
  ct.wheel_b = ct.wheel_a;
  assert_int_equal(twm_predict_chassis(f->sol, &ct, 0, W0, 3, 64, NULL, &p), TWB_EINVAL);
  ct = stance(f, 1);
  ct.wheel_c = 7;
  assert_int_equal(twm_predict_chassis(f->sol, &ct, 0, W0, 3, 64, NULL, &p), TWB_EINVAL);
  ct = stance(f, 1);
  ct.j0.theta[0] = NAN;
  assert_int_not_equal(twm_predict_chassis(f->sol, &ct, 0, W0, 3, 64, NULL, &p), TWB_OK);
  ct = stance(f, 1);
  assert_int_equal(twm_predict_chassis(NULL, &ct, 0, W0, 3, 64, NULL, &p), TWB_EINVAL);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_joint_profile),          cmocka_unit_test(test_rigid_when_joints_still),
      cmocka_unit_test(test_mirror_symmetry),        cmocka_unit_test(test_cvode_vs_fine_fixed_step),
      cmocka_unit_test(test_paper_trends),           cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_interpolated_equals_exact), cmocka_unit_test(test_steering_effect_is_the_acceleration),
      cmocka_unit_test(test_given_bodies_change_nothing),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
