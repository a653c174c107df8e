/* test_model_bounce: the chassis as a free multibody on its tyres
 * (twm_bounce) against closed forms: a throw is a parabola with constant
 * angular momentum, a drop on undamped tyres keeps its energy, on damped
 * tyres it settles on the loads of the lever rule. */
#include <math.h>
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
#include "twm_bounce.h"
#include "twm_kin.h"
#include "twm_mass.h"
#include "twm_predict.h"

#define NOUT 101

typedef struct mass_props {
  double M, com_O[3], I_O[3][3], wheel_O[4][3];
} mass_props;

static mass_props still_mass(const twm_chassis *c, const twm_joints *j)
{
  mass_props p;
  twm_bodyset bs;
  assert_int_equal(twm_mass_bodies(c, j, &bs), TWB_OK);
  twm_mass_total(&bs, &p.M, p.com_O, p.I_O);
  memcpy(p.wheel_O, bs.wheel_centre, sizeof p.wheel_O);
  return p;
}

static twm_bounce_start level_start(const twm_chassis *c, double com_z)
{
  twm_bounce_start st;
  memset(&st, 0, sizeof st);
  for (int k = 0; k < TWM_NWHEELS; k++)
    st.j0.theta[k] = c->leg_angle0;
  st.att_q[0] = 1.0;
  st.com[2] = com_z;
  twm_ground_flat(&st.ground);
  st.tyre_k = c->tyre_kz;
  return st;
}

/* Angular momentum about the CoM in Gl and the rotation's kinetic energy. */
static void spin_of(const mass_props *p, const twm_bounce_sample *s, double L[3], double *E)
{
  static const double zero[3] = {0.0, 0.0, 0.0};
  twm_pose P;
  double Lb[3];
  twm_pose_from_quat(s->att_q, zero, &P);
  twb_mv(TWB_CM33(p->I_O), s->gyro, Lb);
  twb_mv(TWB_CM33(P.R), Lb, L);
  *E = 0.5 * twb_dot(s->gyro, Lb);
}

/* Thrown clear of the ground: the CoM flies a parabola, the angular momentum
 * about it and the rotation's energy stay (a torque-free body). */
static void test_throw_is_ballistic(void **state)
{
  fixture *f = *state;
  twm_bounce_solver *s;
  twm_bounce_sample out[NOUT];
  twm_bounce_start st = level_start(&f->c, 3.0);
  mass_props p = still_mass(&f->c, &st.j0);
  double v0[3], wxc[3], L0[3], L1[3], E0, E1, T = 0.5;
  st.vel_O[0] = 5.0;
  st.vel_O[2] = 2.0;
  st.gyro[0] = 1.2;
  st.gyro[1] = -0.4;
  st.gyro[2] = 0.3;
  assert_int_equal(twm_bounce_create(&s), TWB_OK);
  assert_int_equal(twm_bounce_run(s, &f->c, &st, T, NOUT, out), TWB_OK);
  twb_cross(st.gyro, p.com_O, wxc);
  twb_axpy(st.vel_O, 1.0, wxc, v0); /* level start: O axes are Gl's */
  for (int i = 0; i < 3; i++) {
    double g = i == 2 ? f->c.gravity : 0.0;
    assert_double_equal(out[NOUT - 1].com[i], st.com[i] + v0[i] * T - 0.5 * g * T * T, 1e-7);
    assert_double_equal(out[NOUT - 1].com_vel[i], v0[i] - g * T, 1e-7);
  }
  spin_of(&p, &out[0], L0, &E0);
  spin_of(&p, &out[NOUT - 1], L1, &E1);
  for (int i = 0; i < 3; i++)
    assert_double_equal(L1[i], L0[i], 1e-6 * twb_norm(L0));
  assert_double_equal(E1, E0, 1e-6 * E0);
  for (int k = 0; k < TWM_NWHEELS; k++)
    assert_true(out[NOUT - 1].load[k] == 0.0);
  twm_bounce_destroy(s);
}

/* Thrown with the legs and the articulation moving (internal motion): the
 * CoM still flies the parabola of its own initial velocity, and the total
 * angular momentum about it (the front frame's rotation plus the joints'
 * share) stays, while the inertia it is carried by changes. */
static void test_throw_with_moving_joints(void **state)
{
  fixture *f = *state;
  twm_bounce_solver *s;
  twm_bounce_sample out[NOUT];
  twm_bounce_start st = level_start(&f->c, 3.0);
  double L[2][3], v0[3], T = 0.6;
  for (int k = 0; k < TWM_NWHEELS; k++)
    st.j0.theta_dot[k] = (k % 2 ? 0.3 : -0.2);
  st.j0.theta_ddot[TWM_FL] = 0.5;
  st.j0.gamma_dot = 0.25;
  st.gyro[0] = 0.7;
  st.vel_O[0] = 4.0;
  st.vel_O[2] = 3.0; /* up: clear of the ground for the whole run */
  assert_int_equal(twm_bounce_create(&s), TWB_OK);
  assert_int_equal(twm_bounce_run(s, &f->c, &st, T, NOUT, out), TWB_OK);
  for (int e = 0; e < 2; e++) {
    const twm_bounce_sample *o = &out[e ? NOUT - 1 : 0];
    static const double zero[3] = {0.0, 0.0, 0.0};
    twm_joints j;
    twm_bodyset bs;
    twm_pose P;
    double M = 0.0, c[3] = {0}, cd[3] = {0}, Lb[3] = {0};
    twm_predict_joints_at(&f->c, &st.j0, o->t, &j);
    assert_int_equal(twm_mass_bodies(&f->c, &j, &bs), TWB_OK);
    for (int k = 0; k < bs.n; k++) {
      M += bs.body[k].mass;
      twb_axpy(c, bs.body[k].mass, bs.body[k].com, c);
      twb_axpy(cd, bs.body[k].mass, bs.body[k].vel, cd);
    }
    for (int i = 0; i < 3; i++) {
      c[i] /= M;
      cd[i] /= M;
    }
    for (int k = 0; k < bs.n; k++) { /* each body's momentum about the CoM, O axes */
      const twm_body_state *b = &bs.body[k];
      double w[3], Iw[3], d[3], v[3], wxd[3], dxv[3];
      twb_axpy(o->gyro, 1.0, b->omega, w);
      twb_mv(TWB_CM33(b->inertia), w, Iw);
      twb_sub(b->com, c, d);
      twb_cross(o->gyro, d, wxd);
      for (int i = 0; i < 3; i++)
        v[i] = wxd[i] + b->vel[i] - cd[i];
      twb_cross(d, v, dxv);
      for (int i = 0; i < 3; i++)
        Lb[i] += Iw[i] + b->mass * dxv[i];
    }
    twm_pose_from_quat(o->att_q, zero, &P);
    twb_mv(TWB_CM33(P.R), Lb, L[e]);
    if (e == 0) {
      double wxc[3];
      twb_cross(st.gyro, c, wxc);
      for (int i = 0; i < 3; i++)
        v0[i] = st.vel_O[i] + wxc[i] + cd[i];
    }
  }
  for (int i = 0; i < 3; i++) {
    double g = i == 2 ? f->c.gravity : 0.0;
    assert_double_equal(L[1][i], L[0][i], 1e-6 * twb_norm(L[0]));
    assert_double_equal(out[NOUT - 1].com_vel[i], v0[i] - g * T, 1e-7);
  }
  assert_true(fabs(out[NOUT - 1].gyro[0] - st.gyro[0]) > 1e-3); /* the rate did change */
  twm_bounce_destroy(s);
}

/* Total energy of a sample on undamped tyres: translation, rotation, height,
 * the tyres' springs. */
static double energy_of(const twm_chassis *c, const mass_props *p, const twm_bounce_sample *s, double k)
{
  double L[3], E_rot, E = 0.0;
  spin_of(p, s, L, &E_rot);
  E = 0.5 * p->M * twb_dot(s->com_vel, s->com_vel) + E_rot + p->M * c->gravity * s->com[2];
  for (int w = 0; w < TWM_NWHEELS; w++)
    E += 0.5 * s->load[w] * s->load[w] / k;
  return E;
}

/* Dropped 0.15 m with a roll and pitch rate on undamped tyres: it bounces
 * and rocks, touching and leaving the ground, and keeps its energy. */
static void test_undamped_drop_keeps_energy(void **state)
{
  fixture *f = *state;
  twm_bounce_solver *s;
  twm_bounce_sample out[NOUT];
  twm_bounce_start st = level_start(&f->c, 0.0);
  mass_props p = still_mass(&f->c, &st.j0);
  double E0, lowest = INFINITY;
  int touched = 0, left = 0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    lowest = fmin(lowest, p.wheel_O[k][2] - p.com_O[2]);
  st.com[2] = f->c.r - lowest + 0.15; /* the lowest wheel 0.15 m above the ground */
  st.gyro[0] = 0.8;
  st.gyro[1] = 0.2;
  assert_int_equal(twm_bounce_create(&s), TWB_OK);
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 2.0, NOUT, out), TWB_OK);
  E0 = energy_of(&f->c, &p, &out[0], st.tyre_k);
  for (int i = 1; i < NOUT; i++) {
    int on = 0;
    assert_double_equal(energy_of(&f->c, &p, &out[i], st.tyre_k), E0, 1e-6 * p.M * f->c.gravity);
    for (int k = 0; k < TWM_NWHEELS; k++)
      on += out[i].load[k] > 0.0;
    touched |= on > 0;
    left |= touched && on < TWM_NWHEELS;
  }
  assert_true(touched && left);
  twm_bounce_destroy(s);
}

/* Dropped on damped tyres it comes to rest: the loads carry its weight,
 * split between the axles by the lever rule about the CoM. */
static void test_damped_drop_settles(void **state)
{
  fixture *f = *state;
  twm_bounce_solver *s;
  twm_bounce_sample out[NOUT];
  twm_bounce_start st = level_start(&f->c, 0.0);
  mass_props p = still_mass(&f->c, &st.j0);
  double xf = p.wheel_O[TWM_FL][0], xr = p.wheel_O[TWM_RL][0], W = p.M * f->c.gravity, front, rear;
  st.com[2] = f->c.r - (p.wheel_O[TWM_FL][2] - p.com_O[2]) + 0.05;
  st.tyre_c = f->c.tyre_cz;
  assert_int_equal(twm_bounce_create(&s), TWB_OK);
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 6.0, NOUT, out), TWB_OK);
  front = out[NOUT - 1].load[TWM_FL] + out[NOUT - 1].load[TWM_FR];
  rear = out[NOUT - 1].load[TWM_RL] + out[NOUT - 1].load[TWM_RR];
  assert_double_equal(front + rear, W, 1e-3 * W);
  /* the pitch it settles at moves the levers by well under a millimetre */
  assert_double_equal(front, W * (p.com_O[0] - xr) / (xf - xr), 2e-3 * W);
  assert_double_equal(out[NOUT - 1].load[TWM_FL], out[NOUT - 1].load[TWM_FR], 1e-3 * W);
  assert_true(twb_norm(out[NOUT - 1].com_vel) < 1e-3);
  twm_bounce_destroy(s);
}

/* Bad input: one line of contract each. */
static void test_bad_input(void **state)
{
  fixture *f = *state;
  twm_bounce_solver *s;
  twm_bounce_sample out[NOUT];
  twm_bounce_start st = level_start(&f->c, 2.0);
  assert_int_equal(twm_bounce_create(&s), TWB_OK);
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 0.0, NOUT, out), TWB_EINVAL);
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 1.0, 1, out), TWB_EINVAL);
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 1.0, TWM_BOUNCE_MAXOUT + 1, out), TWB_EINVAL);
  st.com[0] = NAN;
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 1.0, NOUT, out), TWB_EINVAL);
  st.com[0] = 0.0;
  st.ground.slope_x = INFINITY;
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 1.0, NOUT, out), TWB_EINVAL);
  st.ground.slope_x = 0.0;
  st.ground.n_obstacles = TWM_GROUND_MAX_OBSTACLES + 1;
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 1.0, NOUT, out), TWB_EINVAL);
  twm_ground_flat(&st.ground);
  st.tyre_k = 0.0;
  assert_int_equal(twm_bounce_run(s, &f->c, &st, 1.0, NOUT, out), TWB_EINVAL);
  twm_bounce_destroy(s);
  assert_int_equal(twm_bounce_create(NULL), TWB_EINVAL);
  twm_bounce_destroy(NULL);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test_setup_teardown(test_throw_is_ballistic, setup, teardown),
    cmocka_unit_test_setup_teardown(test_throw_with_moving_joints, setup, teardown),
    cmocka_unit_test_setup_teardown(test_undamped_drop_keeps_energy, setup, teardown),
    cmocka_unit_test_setup_teardown(test_damped_drop_settles, setup, teardown),
    cmocka_unit_test_setup_teardown(test_bad_input, setup, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
