/* test_model_turn: the articulated machine's yaw kinematics (twm_turn)
 * against their closed forms and the no-side-slip constraint they come
 * from, and the prediction's moving frame: a straight run changes nothing,
 * a steady turn is a constant lateral load on the CoM. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "twb_math.h"

#include "chassis_fixture.h"
#include "twm_chassis.h"
#include "twm_kin.h"
#include "twm_mass.h"
#include "twm_predict.h"
#include "twm_turn.h"

#define V 5.0 /* m/s, the paper's driving speed */

static twm_joints joints(const fixture *f, double gamma, double gamma_dot)
{
  twm_joints j;
  memset(&j, 0, sizeof j);
  for (int k = 0; k < TWM_NWHEELS; k++)
    j.theta[k] = f->c.leg_angle0;
  j.gamma = gamma;
  j.gamma_dot = gamma_dot;
  return j;
}

static void axles(const fixture *f, const twm_joints *j, double cen[4][3], double *L_f, double *L_r)
{
  assert_int_equal(twm_kin_wheel_centres(&f->c, j, cen), TWB_OK);
  twm_turn_axles((const double(*)[3])cen, j->gamma, L_f, L_r);
}

/* A steady turn: -v / R_f with docs/kinematics.md's R_f (gamma > 0 right:
 * clockwise); the front axle's acceleration v^2 / R_f toward the centre. */
static void test_steady_turn(void **state)
{
  fixture *f = *state;
  double cen[4][3], L_f, L_r, a[3], axle[3] = {0};
  for (int s = -1; s <= 1; s += 2) {
    double g = s * 20 * TWB_RAD_PER_DEG;
    twm_joints j = joints(f, g, 0.0);
    axles(f, &j, cen, &L_f, &L_r);
    assert_double_equal(L_f, 1.546, 1e-3); /* docs/kinematics.md, legs at 20 deg */
    assert_double_equal(L_r, 2.546, 1e-3);
    double R_f = (L_f * cos(g) + L_r) / sin(g), w = twm_turn_yaw_rate(V, g, 0.0, L_f, L_r);
    assert_double_equal(w, -V / R_f, 1e-12);
    assert_true(s > 0 ? w < 0.0 : w > 0.0);
    axle[0] = L_f;
    twm_turn_accel(V, w, 0.0, axle, axle, a);
    assert_double_equal(a[0], 0.0, 0.0);
    assert_double_equal(a[1], -V * V / R_f, 1e-12); /* toward the centre at (L_f, -R_f) */
  }
}

/* The yaw rate is the one that keeps the rear axle from slipping sideways:
 * its velocity (the front frame's motion plus the rear frame's turn about
 * the articulation) has no component along the rear axle. */
static void test_no_side_slip(void **state)
{
  fixture *f = *state;
  const double cases[][2] = {{0.2, 0.0}, {-0.3, 0.4}, {0.1, -0.25}, {0.0, 0.3}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    double g = cases[i][0], gd = cases[i][1], cen[4][3], L_f, L_r;
    twm_joints j = joints(f, g, gd);
    axles(f, &j, cen, &L_f, &L_r);
    double w = twm_turn_yaw_rate(V, g, gd, L_f, L_r);
    /* rear axle centre P = -L_r (cos g, sin g); front axle at (L_f, 0) moves at (V, 0) */
    double px = -L_r * cos(g), py = -L_r * sin(g);
    double vx = V - w * py - gd * py, vy = w * (px - L_f) + gd * px;
    double lateral = -sin(g) * vx + cos(g) * vy; /* along the rear frame's y */
    assert_double_equal(lateral, 0.0, 1e-12);
  }
}

/* twm_turn_yaw_accel is the time derivative of the yaw rate. */
static void test_yaw_accel(void **state)
{
  (void)state;
  double g = 0.15, gd = -0.2, gdd = 0.5, L_f = 1.5, L_r = 2.5, h = 1e-5;
  double wp = twm_turn_yaw_rate(V, g + h * gd + 0.5 * h * h * gdd, gd + h * gdd, L_f, L_r);
  double wm = twm_turn_yaw_rate(V, g - h * gd + 0.5 * h * h * gdd, gd - h * gdd, L_f, L_r);
  assert_double_equal(twm_turn_yaw_accel(V, g, gd, gdd, L_f, L_r), (wp - wm) / (2 * h), 1e-7);
}

static twm_chassis_tilt stance(const fixture *f, double gamma)
{
  twm_chassis_tilt ct;
  memset(&ct, 0, sizeof ct);
  ct.chassis = &f->c;
  ct.wheel_a = TWM_FR;
  ct.wheel_b = TWM_RR;
  ct.wheel_c = TWM_FL;
  ct.j0 = joints(f, gamma, 0.0);
  ct.g_eff_O[2] = -f->c.gravity;
  return ct;
}

static twm_prediction run(fixture *f, const twm_chassis_tilt *ct)
{
  twm_prediction p;
  assert_int_equal(twm_predict_chassis(f->sol, ct, 0.0, 40 * TWB_RAD_PER_DEG, 2.0, 41, NULL, &p), TWB_OK);
  return p;
}

/* Driving straight on (gamma = 0, nothing moving) the frame does not
 * accelerate: the prediction is the standing one to the bit. */
static void test_straight_run_changes_nothing(void **state)
{
  fixture *f = *state;
  twm_chassis_tilt ct = stance(f, 0.0);
  twm_prediction still = run(f, &ct);
  ct.speed = V;
  twm_prediction moving = run(f, &ct);
  assert_int_equal(still.run.n, moving.run.n);
  assert_memory_equal(still.run.sample, moving.run.sample, (size_t)still.run.n * sizeof still.run.sample[0]);
}

/* A steady left turn (gamma = -10 deg) while tilting right: the machine's
 * acceleration at its CoM, (0, v w, 0) - w^2 d, is a constant load; the
 * prediction equals the standing one under g - a. The centrifugal load
 * pushes right, so it tilts further. With turn_change_only the load of now
 * is the caller's: nothing changes. */
static void test_steady_turn_is_a_lateral_load(void **state)
{
  fixture *f = *state;
  double g = -10 * TWB_RAD_PER_DEG, cen[4][3], L_f, L_r, mass, com[3], I[3][3], a[3], axle[3];
  twm_chassis_tilt ct = stance(f, g);
  twm_bodyset b;
  twm_prediction base = run(f, &ct);
  axles(f, &ct.j0, cen, &L_f, &L_r);
  assert_int_equal(twm_mass_bodies(&f->c, &ct.j0, &b), TWB_OK);
  twm_mass_total(&b, &mass, com, I);
  for (int i = 0; i < 3; i++)
    axle[i] = 0.5 * (cen[TWM_FL][i] + cen[TWM_FR][i]);
  twm_turn_accel(V, twm_turn_yaw_rate(V, g, 0.0, L_f, L_r), 0.0, axle, com, a);
  assert_true(a[1] > 0.95 && a[1] < 1.2); /* v^2 / R_f = 25 / 23.43 m, to the left */
  twm_chassis_tilt loaded = ct;
  for (int i = 0; i < 3; i++)
    loaded.g_eff_O[i] -= a[i];
  twm_prediction want = run(f, &loaded);
  ct.speed = V;
  twm_prediction got = run(f, &ct);
  assert_double_equal(got.peak_tilt, want.peak_tilt, 1e-9);
  assert_int_equal(got.tips_over, want.tips_over);
  assert_true(got.peak_tilt > base.peak_tilt + 1e-3);
  ct.turn_change_only = 1;
  twm_prediction same = run(f, &ct);
  assert_double_equal(same.peak_tilt, base.peak_tilt, 1e-12);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test_setup_teardown(test_steady_turn, setup, teardown),
    cmocka_unit_test_setup_teardown(test_no_side_slip, setup, teardown),
    cmocka_unit_test(test_yaw_accel),
    cmocka_unit_test_setup_teardown(test_straight_run_changes_nothing, setup, teardown),
    cmocka_unit_test_setup_teardown(test_steady_turn_is_a_lateral_load, setup, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
