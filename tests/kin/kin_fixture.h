/* kin_fixture: a small hand-checkable chassis, joint setter and vector
 * assert shared by the tests/kin tests. */
#ifndef KIN_FIXTURE_H
#define KIN_FIXTURE_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "twm_types.h"
#include "twb_math.h"

/* Round numbers so that every expected value below can be worked by hand:
 * a = 1, b1 = 1, b2 = 2, pivot 0.5 m above O, legs 1 m, tyres r = 0.5 m.
 * Leg arm 100 kg with CoM 0.4 m along the arm, wheel 200 kg at its centre:
 * lumped leg 300 kg with CoM 0.8 m along the arm. */
static inline void kin_simple_chassis(twm_chassis *c)
{
  memset(c, 0, sizeof *c);
  strcpy(c->name, "simple");
  c->gravity = 9.81;
  c->a = 1.0;
  c->b1 = 1.0;
  c->b2 = 2.0;
  c->pivot_z = 0.5;
  c->L1 = 1.0;
  c->r = 0.5;
  c->tyre_width = 0.4;
  c->leg_angle0 = 0.0;
  c->leg_angle_min = -0.5;
  c->leg_angle_max = 0.8;
  c->artic_max = 0.7;
  c->front = (twm_body){1000.0, {0.5, 0.0, 0.5}, {{100, 0, 0}, {0, 200, 0}, {0, 0, 300}}};
  c->rear = (twm_body){1000.0, {-1.0, 0.0, 0.2}, {{100, 0, 0}, {0, 200, 0}, {0, 0, 250}}};
  c->leg = (twm_body){100.0, {0.4, 0.0, 0.0}, {{1, 0, 0}, {0, 2, 0}, {0, 0, 2.5}}};
  c->wheel = (twm_body){200.0, {0.0, 0.0, 0.0}, {{10, 0, 0}, {0, 20, 0}, {0, 0, 10}}};
  c->tyre_kz = 1.0e6;
  c->tyre_cz = 1.0e4;
  c->tyre_mu = 0.7;
  c->tyre_section_height = 0.32;
  c->leg_cyl_lever = 0.5;
  c->leg_cyl_fmax = 1.0e5;
  c->leg_rate_max = 0.5;
  c->steer_torque_max = 1.0e5;
  c->steer_rate_max = 0.5;
  c->drive_torque_max = 1.0e4;
}

static inline void kin_joints(twm_joints *j, double gamma, double t0, double t1, double t2,
                              double t3)
{
  memset(j, 0, sizeof *j);
  j->gamma = gamma;
  j->theta[0] = t0;
  j->theta[1] = t1;
  j->theta[2] = t2;
  j->theta[3] = t3;
}

/* Asserts a == (x, y, z) component by component within tol. */
static inline void assert_v3(const double a[3], double x, double y, double z, double tol)
{
  assert_float_equal(a[0], x, tol);
  assert_float_equal(a[1], y, tol);
  assert_float_equal(a[2], z, tol);
}

#endif
