/* test_kin_estimate: sensor-only contact estimation (leg moment balance,
 * gravity-aligned frame) against hand cases: level, rolled and pitched
 * 10 deg, one wheel unloaded, the load threshold. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "kin_fixture.h"
#include "twm_estimate.h"
#include "twm_kin.h"
#include "twm_mass.h"
#include "twb_math.h"

#define TOL 1e-9
/* Simple chassis: lumped leg 300 kg with CoM 0.8 m along the arm, lever
 * 0.5 m; with the legs horizontal (theta = 0) and level ground the contact is
 * L1 = 1 m ahead of (or behind) the pivot, so N = 0.5 F + 300 g 0.8. */
#define LEG_WEIGHT_MOMENT (300.0 * 9.81 * 0.8)

typedef struct est_out {
  double p[4][3];
  int in[4];
  double N[4];
} est_out;

static int run(const twm_joints *j, const double g[3], const double F[4], est_out *o)
{
  twm_chassis c;
  kin_simple_chassis(&c);
  twm_est_sensors in = {.have_f = 0};
  memcpy(in.down_O, g, sizeof in.down_O);
  memcpy(in.cyl_force, F, sizeof in.cyl_force);
  return twm_estimate_contacts(&c, j, &in, o->p, o->in, o->N, NULL);
}

static void test_level(void **state)
{
  (void)state;
  twm_joints j;
  est_out o;
  const double g[3] = {0, 0, -1}, F[4] = {1e4, 1e4, 1e4, 1e4};
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(run(&j, g, F, &o), TWB_OK);
  const double x[4] = {2, 2, -3, -3}, y[4] = {1, -1, 1, -1};
  for (int k = 0; k < 4; k++) {
    assert_double_equal(o.N[k], 5000.0 + LEG_WEIGHT_MOMENT, TOL);
    assert_int_equal(o.in[k], 1);
    assert_v3(o.p[k], x[k], y[k], 0.0, TOL); /* centre 0.5 m up, r = 0.5 m */
  }
}

/* Legs horizontal (theta = 0): a forward traction tau / r at the contact,
 * r below the pivot, has the moment tau about it; the normal force's
 * lever is L1. So a drive torque tau takes tau / L1 off each front wheel's
 * estimate and adds it to each rear one (their wheels trail their pivots). */
static void test_drive_torque(void **state)
{
  (void)state;
  twm_joints j;
  twm_chassis c;
  est_out o0, o;
  const double g[3] = {0, 0, -1}, F[4] = {1e4, 1e4, 1e4, 1e4}, tau = 2000.0;
  twm_est_sensors in = {.have_f = 0};
  kin_simple_chassis(&c);
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(run(&j, g, F, &o0), TWB_OK);
  memcpy(in.down_O, g, sizeof in.down_O);
  memcpy(in.cyl_force, F, sizeof in.cyl_force);
  for (int k = 0; k < 4; k++)
    in.drive_torque[k] = tau;
  assert_int_equal(twm_estimate_contacts(&c, &j, &in, o.p, o.in, o.N, NULL), TWB_OK);
  for (int k = 0; k < 4; k++)
    assert_double_equal(o.N[k] - o0.N[k], (k < TWM_RL ? -tau : tau) / c.L1, 1e-3); /* N, of 2 kN */
}

/* In a bounce's free fall the accelerometer reads zero: the legs weigh
 * nothing relative to the frame, so a cylinder force of zero means no load
 * (statically it would mean the wheel carries the leg's weight). */
static void test_free_fall(void **state)
{
  (void)state;
  twm_joints j;
  twm_chassis c;
  est_out o;
  twm_est_sensors in = {.down_O = {0, 0, -1}, .have_f = 1};
  kin_simple_chassis(&c);
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(twm_estimate_contacts(&c, &j, &in, o.p, o.in, o.N, NULL), TWB_OK);
  for (int k = 0; k < 4; k++) {
    assert_double_equal(o.N[k], 0.0, TOL);
    assert_int_equal(o.in[k], 0);
  }
  in.f_O[2] = c.gravity; /* at rest the accelerometer reads +g up: the static case */
  assert_int_equal(twm_estimate_contacts(&c, &j, &in, o.p, o.in, o.N, NULL), TWB_OK);
  for (int k = 0; k < 4; k++)
    assert_double_equal(o.N[k], LEG_WEIGHT_MOMENT, TOL);
}

/* The frame pitching up at the rate's rate alpha about O's y (nose down,
 * omega_dot = (0, alpha, 0)), at rest otherwise: a leg's CoM at r feels
 * alpha x r = (alpha z, 0, -alpha x) relative to O, so under the effective
 * gravity (-alpha z, 0, alpha x - g) it weighs 300 (g - alpha x) on its
 * 0.8 m lever (the horizontal part acts along the arm): x = 1.8 m for the
 * front legs, -2.8 m for the rear. The leg also turns with the frame: its
 * 46 kg m^2 about its CoM and y (arm 2 + 100 x 0.4^2, wheel 20 + 200 x
 * 0.2^2) ask alpha 46 N m about the swing axis, +y in front (wheel down),
 * -y behind, on the normal force's lever L1 = 1 m. With no cylinder force
 * N = 240 (g - alpha x) -/+ 46 alpha; a roll rate w = 3 rad/s about x adds
 * w^2 (0, y, z) outward, of which only the vertical part acts on these
 * levers: N = 240 (g - 9 x 0.5). */
static void test_frame_rotation(void **state)
{
  (void)state;
  twm_joints j;
  twm_chassis c;
  est_out o;
  twm_est_sensors in = {.down_O = {0, 0, -1}, .have_f = 1, .omega_dot_O = {0, 2.0, 0}};
  kin_simple_chassis(&c);
  in.f_O[2] = c.gravity;
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(twm_estimate_contacts(&c, &j, &in, o.p, o.in, o.N, NULL), TWB_OK);
  for (int k = 0; k < 4; k++)
    assert_double_equal(o.N[k], 300.0 * 0.8 * (c.gravity - 2.0 * (k < 2 ? 1.8 : -2.8)) - (k < 2 ? 1 : -1) * 46.0 * 2.0,
                        1e-6);
  twm_est_sensors still = in;
  memset(still.omega_dot_O, 0, sizeof still.omega_dot_O);
  still.omega_O[0] = 3.0;
  est_out r; /* the legs' CoMs 0.5 m above O (the pivots' height) */
  assert_int_equal(twm_estimate_contacts(&c, &j, &still, r.p, r.in, r.N, NULL), TWB_OK);
  for (int k = 0; k < 4; k++)
    assert_double_equal(r.N[k], 300.0 * 0.8 * (c.gravity - 9.0 * 0.5), 1e-6);
  in.omega_dot_O[1] = NAN;
  assert_int_equal(twm_estimate_contacts(&c, &j, &in, o.p, o.in, o.N, NULL), TWB_EINVAL);
}

/* R(t) p = exp([a t + b t^2 / 2]x) p (Rodrigues): the frame turning at a,
 * its rate's rate b, to second order in t. */
static void turned(const double a[3], const double b[3], double t, const double p[3], double out[3])
{
  double u[3];
  for (int i = 0; i < 3; i++)
    u[i] = a[i] * t + 0.5 * b[i] * t * t;
  double phi = twb_norm(u);
  if (phi == 0.0) {
    memcpy(out, p, 3 * sizeof(double));
    return;
  }
  for (int i = 0; i < 3; i++)
    u[i] /= phi;
  twb_rotate(u, phi, p, out);
}

/* Leg k at time t of the motion below, in the inertial frame (O's at t =
 * 0): its CoM and its angular momentum about it. */
static void leg_motion(const twm_chassis *c, const double theta0[4], const double theta_dot[4], const double w0[3],
                       const double wd[3], int k, double t, double com[3], double L[3])
{
  twm_joints j;
  twm_bodyset b;
  double P[3], axis[3], wb[3], col[3], R[3][3], I[3][3];
  kin_joints(&j, 0, theta0[0] + theta_dot[0] * t, theta0[1] + theta_dot[1] * t, theta0[2] + theta_dot[2] * t,
             theta0[3] + theta_dot[3] * t);
  assert_int_equal(twm_mass_poses(c, &j, &b), TWB_OK);
  const twm_body_state *leg = &b.body[TWM_BODY_LEG0 + k];
  turned(w0, wd, t, leg->com, com);
  twm_kin_pivot0(c, k, P, axis);
  turned(w0, wd, t, axis, wb);
  for (int i = 0; i < 3; i++)
    wb[i] = w0[i] + wd[i] * t + theta_dot[k] * wb[i];
  for (int m = 0; m < 3; m++) { /* R, column by column */
    double e[3] = {0, 0, 0};
    e[m] = 1.0;
    turned(w0, wd, t, e, col);
    for (int i = 0; i < 3; i++)
      R[i][m] = col[i];
  }
  twb_rotate_tensor(TWB_CM33(R), TWB_CM33(leg->inertia), I);
  twb_mv(TWB_CM33(I), wb, L);
}

/* Every leg in the air, swinging at its own rate on a frame that turns
 * about all three axes at once and speeds up about them, O at rest: the
 * cylinder force each needs comes from the legs' own Newton-Euler
 * equations, differentiated numerically in the inertial frame (the
 * moment about the pivot, d(I w_b)/dt + r x m (a - g), along the swing
 * axis), independently of the estimate's algebra. The estimate must read
 * no load on any wheel (leaving out the leg's turning with the frame, or
 * only its gyroscopic and Coriolis parts, fails it). */
static void test_frame_turning_legs_in_air(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j;
  est_out o;
  const double theta0[4] = {0.3, -0.2, 0.25, 0.1}, theta_dot[4] = {0.2, -0.3, 0.1, 0.4};
  const double w0[3] = {0.4, -0.3, 0.2}, wd[3] = {1.0, 2.0, -0.5}, dt = 1e-4;
  kin_simple_chassis(&c);
  const double g[3] = {0, 0, -c.gravity};
  twm_est_sensors in = {.down_O = {0, 0, -1}, .have_f = 1, .f_O = {0, 0, c.gravity}};
  memcpy(in.omega_O, w0, sizeof in.omega_O);
  memcpy(in.omega_dot_O, wd, sizeof in.omega_dot_O);
  for (int k = 0; k < 4; k++) {
    double cm[3][3], L[2][3], dL[3], a[3], P[3], axis[3], r[3], fa[3], M[3], m = c.leg.mass + c.wheel.mass;
    leg_motion(&c, theta0, theta_dot, w0, wd, k, -dt, cm[0], L[0]);
    leg_motion(&c, theta0, theta_dot, w0, wd, k, 0.0, cm[1], r);
    leg_motion(&c, theta0, theta_dot, w0, wd, k, dt, cm[2], L[1]);
    twm_kin_pivot0(&c, k, P, axis);
    for (int i = 0; i < 3; i++) {
      dL[i] = (L[1][i] - L[0][i]) / (2.0 * dt);
      a[i] = (cm[2][i] - 2.0 * cm[1][i] + cm[0][i]) / (dt * dt);
      r[i] = cm[1][i] - P[i];
      fa[i] = m * (a[i] - g[i]);
    }
    twb_cross(r, fa, M);
    in.cyl_force[k] = (twb_dot(axis, dL) + twb_dot(axis, M)) / c.leg_cyl_lever;
  }
  kin_joints(&j, 0, theta0[0], theta0[1], theta0[2], theta0[3]);
  memcpy(j.theta_dot, theta_dot, sizeof j.theta_dot);
  assert_int_equal(twm_estimate_contacts(&c, &j, &in, o.p, o.in, o.N, NULL), TWB_OK);
  for (int k = 0; k < 4; k++) {
    assert_double_equal(o.N[k], 0.0, 1e-2); /* N, against cylinder forces of kN */
    assert_int_equal(o.in[k], 0);
  }
}

/* Rolled 10 deg, left side up: gravity in O is (0, -sin 10, -cos 10). All
 * wheels on the cross slope, so the ground normal is O's z and the contacts
 * stay at c - r z in O. Each wheel carries a normal force N0 along O's z
 * and a side force along O's y, the leg's swing axis, which turns nothing
 * about it; the weight's lever is 0.8 cos 10. So the cylinder that holds the
 * leg pushes F = (N0 L1 - 300 g 0.8 cos 10) / 0.5, and the estimate is N0
 * itself, the normal force (taken along gravity it would read N0 / cos 10,
 * 1.5 % high). In Gl: p = (x, y cos 10, y sin 10). */
static void test_rolled_10deg(void **state)
{
  (void)state;
  twm_joints j;
  est_out o;
  const double a = 10 * TWB_RAD_PER_DEG, ca = cos(a), sa = sin(a), N0 = 2e4;
  const double f = (N0 - LEG_WEIGHT_MOMENT * ca) / 0.5;
  const double g[3] = {0, -sa, -ca}, F[4] = {f, f, f, f};
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(run(&j, g, F, &o), TWB_OK);
  const double x[4] = {2, 2, -3, -3}, y[4] = {1, -1, 1, -1};
  for (int k = 0; k < 4; k++) {
    assert_double_equal(o.N[k], N0, 1e-8);
    assert_int_equal(o.in[k], 1);
    assert_v3(o.p[k], x[k], y[k] * ca, y[k] * sa, TOL);
  }
}

/* Pitched 10 deg nose-down: gravity in O is (sin 10, 0, -cos 10), the
 * ground normal O's z (the wheel centres' plane). The contact (+-1, 0,
 * -0.5) from a pivot has the normal force's lever L1 = 1 about it, front
 * and rear alike (along gravity the levers would be cos 10 -+ 0.5 sin 10:
 * the tyre's radius leans downhill); the weight's lever is 0.8 cos 10 on
 * both, so equal cylinder forces mean equal normal forces. */
static void test_pitched_10deg(void **state)
{
  (void)state;
  twm_joints j;
  est_out o;
  const double a = 10 * TWB_RAD_PER_DEG, ca = cos(a), sa = sin(a);
  const double g[3] = {sa, 0, -ca}, F[4] = {1e4, 1e4, 1e4, 1e4};
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(run(&j, g, F, &o), TWB_OK);
  for (int k = 0; k < 4; k++)
    assert_double_equal(o.N[k], 5000.0 + LEG_WEIGHT_MOMENT * ca, 1e-8);
  /* Gl: x_l = (cos 10, 0, sin 10) in O; front contact (2, 1, 0) -> x 2 cos 10, z -2 sin 10 */
  assert_v3(o.p[TWM_FL], 2 * ca, 1, -2 * sa, TOL);
  assert_v3(o.p[TWM_RR], -3 * ca, -1, 3 * sa, TOL);
}

/* Front-right wheel hanging free (lowered leg over a hole, theta = 0.3):
 * its cylinder holds only the leg, F = -300 g 0.8 / 0.5, so N = 0 and it is
 * not in contact; the ground normal comes from the three loaded wheels
 * (level), so their contacts are unchanged. */
static void test_one_wheel_unloaded(void **state)
{
  (void)state;
  twm_joints j;
  est_out o;
  const double th = 0.3, g[3] = {0, 0, -1};
  const double F[4] = {1e4, -LEG_WEIGHT_MOMENT * cos(th) / 0.5, 1e4, 1e4};
  kin_joints(&j, 0, 0, th, 0, 0);
  assert_int_equal(run(&j, g, F, &o), TWB_OK);
  assert_int_equal(o.in[TWM_FR], 0);
  assert_double_equal(o.N[TWM_FR], 0.0, 1e-9);
  assert_int_equal(o.in[TWM_FL] + o.in[TWM_RL] + o.in[TWM_RR], 3);
  assert_v3(o.p[TWM_FL], 2, 1, 0, TOL);
  assert_v3(o.p[TWM_RR], -3, -1, 0, TOL);
  assert_v3(o.p[TWM_FR], 1 + cos(th), -1, -sin(th), TOL);
}

/* The ground last seen (the hint) against the plane of the loaded wheel
 * centres, on the level case of test_one_wheel_unloaded (FL, RL, RR loaded,
 * their centres on a level plane): a hint rolled 20 deg from that plane with
 * a limit of 10 deg for this sample's turn keeps the hint as the ground, so
 * each contact is c - r h; a hint 5 deg off, or no limit, lets the level
 * plane through; with all four wheels loaded on one plane (test_level) that
 * plane is the ground whatever the hint, unless the four are doubted (not
 * all loaded the sample before), when the limit holds for them too; a hint
 * steeper than 45 deg is no hint. */
static void hint_case(int fr_loaded, int doubt_coplanar, double roll, double max_turn, double expect_roll)
{
  twm_joints j;
  twm_chassis c;
  est_out o;
  const double th = fr_loaded ? 0.0 : 0.3;
  twm_est_sensors in = {.down_O = {0, 0, -1}, .have_f = 0};
  const double cyl[4] = {1e4, fr_loaded ? 1e4 : -LEG_WEIGHT_MOMENT * cos(th) / 0.5, 1e4, 1e4};
  kin_simple_chassis(&c);
  kin_joints(&j, 0, 0, th, 0, 0);
  memcpy(in.cyl_force, cyl, sizeof cyl);
  in.ground_hint_O[1] = -2.0 * sin(roll); /* any length */
  in.ground_hint_O[2] = 2.0 * cos(roll);
  in.max_ground_turn = max_turn;
  in.doubt_coplanar = doubt_coplanar;
  assert_int_equal(twm_estimate_contacts(&c, &j, &in, o.p, o.in, o.N, NULL), TWB_OK);
  assert_int_equal(o.in[TWM_FL] + o.in[TWM_RL] + o.in[TWM_RR], 3);
  assert_int_equal(o.in[TWM_FR], fr_loaded);
  /* FL's centre is (2, 1, 0.5), r = 0.5: its contact c - r n */
  assert_v3(o.p[TWM_FL], 2, 1 + 0.5 * sin(expect_roll), 0.5 - 0.5 * cos(expect_roll), 1e-9);
}

static void test_ground_hint(void **state)
{
  (void)state;
  const double lim = 10 * TWB_RAD_PER_DEG;
  hint_case(0, 0, 20 * TWB_RAD_PER_DEG, lim, 20 * TWB_RAD_PER_DEG); /* three loaded, a 20 deg turn: the hint */
  hint_case(0, 0, 5 * TWB_RAD_PER_DEG, lim, 0.0);           /* a 5 deg turn: the fitted level plane */
  hint_case(0, 0, 20 * TWB_RAD_PER_DEG, 0.0, 0.0);          /* no limit: the fitted plane */
  hint_case(1, 0, 20 * TWB_RAD_PER_DEG, lim, 0.0);          /* four coplanar: their plane */
  hint_case(1, 1, 20 * TWB_RAD_PER_DEG, lim, 20 * TWB_RAD_PER_DEG); /* ... doubted (new): the hint */
  hint_case(1, 1, 5 * TWB_RAD_PER_DEG, lim, 0.0);           /* ... doubted, within the limit: their plane */
  hint_case(0, 0, 50 * TWB_RAD_PER_DEG, lim, 0.0);          /* steeper than 45 deg: ignored */
}

/* Threshold: 0.05 m g / 4 = 0.05 3200 9.81 / 4 = 392.4 N. A wheel with
 * 300 N is free, one with 500 N is loaded. */
static void test_threshold(void **state)
{
  (void)state;
  twm_joints j;
  est_out o;
  const double g[3] = {0, 0, -1};
  const double F[4] = {(300.0 - LEG_WEIGHT_MOMENT) / 0.5, (500.0 - LEG_WEIGHT_MOMENT) / 0.5, 1e4,
                       1e4};
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(run(&j, g, F, &o), TWB_OK);
  assert_double_equal(o.N[TWM_FL], 300.0, 1e-9);
  assert_int_equal(o.in[TWM_FL], 0);
  assert_int_equal(o.in[TWM_FR], 1);
}

/* Rolling the machine right-side-down and swapping left/right forces
 * mirrors loads and contacts. */
static void test_mirror(void **state)
{
  (void)state;
  twm_joints j;
  est_out o, m;
  const double g[3] = {0.05, -0.2, -0.97}, gm[3] = {0.05, 0.2, -0.97};
  const double F[4] = {2e4, 3e4, 1.5e4, 4e4}, Fm[4] = {3e4, 2e4, 4e4, 1.5e4};
  static const int mir[4] = {TWM_FR, TWM_FL, TWM_RR, TWM_RL};
  kin_joints(&j, 0, 0.1, 0.1, 0.1, 0.1);
  assert_int_equal(run(&j, g, F, &o), TWB_OK);
  assert_int_equal(run(&j, gm, Fm, &m), TWB_OK);
  for (int k = 0; k < 4; k++) {
    assert_double_equal(m.N[mir[k]], o.N[k], 1e-8);
    assert_v3(m.p[mir[k]], o.p[k][0], -o.p[k][1], o.p[k][2], 1e-12);
  }
}

static void test_frame(void **state)
{
  (void)state;
  double R[3][3];
  const double g2[3] = {0, 0, -2}, zero[3] = {0, 0, 0}, bad[3] = {NAN, 0, -1};
  assert_int_equal(twm_estimate_frame(g2, R), TWB_OK);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      assert_double_equal(R[i][k], i == k ? 1.0 : 0.0, TOL);
  const double gx[3] = {-1, 0, 0}; /* nose straight up: x_l from O's y */
  assert_int_equal(twm_estimate_frame(gx, R), TWB_OK);
  assert_v3(R[2], 1, 0, 0, TOL);
  assert_v3(R[1], 0, 1, 0, TOL);
  assert_int_equal(twm_estimate_frame(zero, R), TWB_EINVAL);
  assert_int_equal(twm_estimate_frame(bad, R), TWB_EINVAL);
}

static void test_bad_input(void **state)
{
  (void)state;
  twm_joints j;
  est_out o;
  const double g[3] = {0, 0, -1}, zero[3] = {0, 0, 0};
  const double F[4] = {1e4, 1e4, 1e4, 1e4}, Fbad[4] = {1e4, NAN, 1e4, 1e4};
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(run(&j, zero, F, &o), TWB_EINVAL);
  assert_int_equal(run(&j, g, Fbad, &o), TWB_EINVAL);
  kin_joints(&j, 0, M_PI / 2, 0, 0, 0); /* FL wheel right under its pivot */
  assert_int_equal(run(&j, g, F, &o), TWB_EGEOM);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_level),       cmocka_unit_test(test_rolled_10deg),
    cmocka_unit_test(test_pitched_10deg), cmocka_unit_test(test_one_wheel_unloaded),
    cmocka_unit_test(test_threshold),   cmocka_unit_test(test_mirror),
    cmocka_unit_test(test_frame),       cmocka_unit_test(test_bad_input),
    cmocka_unit_test(test_drive_torque), cmocka_unit_test(test_free_fall),
    cmocka_unit_test(test_ground_hint),  cmocka_unit_test(test_frame_rotation),
    cmocka_unit_test(test_frame_turning_legs_in_air),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
