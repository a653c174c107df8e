/* test_kin_poe: screw exponentials, transform algebra, wheel centres by POE,
 * poses O <-> G, against hand-derived closed forms. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tw_test.h"

#include "kin_fixture.h"
#include "twm_kin.h"

#define TOL 1e-12

static void assert_T(const double T[4][4], const double E[4][4])
{
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 4; k++)
      assert_double_equal(T[i][k], E[i][k], TOL);
}

static void test_exp_zero_is_identity(void **state)
{
  (void)state;
  const double w[3] = {0.0, 0.6, 0.8}, q[3] = {3.0, -1.0, 2.0};
  const double I[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  double T[4][4];
  twm_screw_exp(w, q, 0.0, T);
  assert_T(TWM_CT44(T), I);
}

/* 90 deg about z through q = (1, 2, 0): R = Rz(90), p = q - R q = (3, 1, 0);
 * the point (2, 2, 0), one metre in +x from q, goes to q + (0, 1, 0). */
static void test_exp_z_through_point(void **state)
{
  (void)state;
  const double w[3] = {0, 0, 1}, q[3] = {1, 2, 0};
  const double E[4][4] = {{0, -1, 0, 3}, {1, 0, 0, 1}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  double T[4][4], p[3] = {2, 2, 0};
  twm_screw_exp(w, q, M_PI / 2, T);
  assert_T(TWM_CT44(T), E);
  twm_T_apply(TWM_CT44(T), p, p);
  assert_v3(p, 1, 3, 0, TOL);
  double on_axis[3] = {1, 2, 5};
  twm_T_apply(TWM_CT44(T), on_axis, on_axis);
  assert_v3(on_axis, 1, 2, 5, TOL);
}

/* About y through the origin: R = [[c, 0, s], [0, 1, 0], [-s, 0, c]], p = 0:
 * x turns toward -z (the leg convention: larger theta, wheel lower). */
static void test_exp_y(void **state)
{
  (void)state;
  const double w[3] = {0, 1, 0}, q[3] = {0, 0, 0}, th = 30 * TWB_RAD_PER_DEG;
  const double c = cos(th), s = sin(th);
  const double E[4][4] = {{c, 0, s, 0}, {0, 1, 0, 0}, {-s, 0, c, 0}, {0, 0, 0, 1}};
  double T[4][4];
  twm_screw_exp(w, q, th, T);
  assert_T(TWM_CT44(T), E);
}

/* 120 deg about (1, 1, 1)/sqrt 3 cycles the axes: x -> y -> z -> x. */
static void test_exp_diagonal_axis(void **state)
{
  (void)state;
  const double k = 1.0 / sqrt(3.0), w[3] = {k, k, k}, q[3] = {0, 0, 0};
  const double E[4][4] = {{0, 0, 1, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 0, 1}};
  double T[4][4];
  twm_screw_exp(w, q, 2 * M_PI / 3, T);
  assert_T(TWM_CT44(T), E);
}

/* Same axis: exp(a) exp(b) = exp(a + b); and T_mul agrees with applying the
 * factors in turn. */
/* exp([xi] theta) by the general sums, written out as docs/kinematics.md
 * has them (R = I + sin K + (1 - cos) K^2, p = (I - R) q): the reference
 * twm_screw_exp's shortcut for the chassis' axes must match bit for bit. */
static void screw_exp_reference(const double w[3], const double q[3], double theta, double T[4][4])
{
  const double K[3][3] = {{0.0, -w[2], w[1]}, {w[2], 0.0, -w[0]}, {-w[1], w[0], 0.0}};
  double K2[3][3] = {{-w[2] * w[2] - w[1] * w[1], w[1] * w[0], w[2] * w[0]},
                     {w[0] * w[1], -w[2] * w[2] - w[0] * w[0], w[2] * w[1]},
                     {w[0] * w[2], w[1] * w[2], -w[1] * w[1] - w[0] * w[0]}};
  double s = sin(theta), c1 = 1.0 - cos(theta);
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 4; k++)
      T[i][k] = i == k ? 1.0 : 0.0;
  if (theta == 0.0)
    return;
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      T[i][k] += s * K[i][k] + c1 * K2[i][k];
  for (int i = 0; i < 3; i++)
    T[i][3] = q[i] - (T[i][0] * q[0] + T[i][1] * q[1] + T[i][2] * q[2]);
}

static void test_exp_axes_bitwise(void **state)
{
  (void)state;
  const double axes[4][3] = {{0.0, 1.0, 0.0}, {0.0, -1.0, 0.0}, {0.0, 0.0, 1.0}, {0.6, 0.0, 0.8}};
  const double q[3] = {1.85, -1.1, 0.45};
  const double special[] = {0.0, -0.0, 1e-300, -1e-300, 1e-9, M_PI, -M_PI, 2 * M_PI, 0.5 * M_PI, 1e6};
  for (int a = 0; a < 4; a++) {
    for (int i = -400; i <= 400 + (int)(sizeof special / sizeof special[0]); i++) {
      double th = i <= 400 ? 0.0137 * i : special[i - 401], T[4][4], E[4][4];
      twm_screw_exp(axes[a], q, th, T);
      screw_exp_reference(axes[a], q, th, E);
      assert_memory_equal(T, E, sizeof T);
    }
  }
}

static void test_composition(void **state)
{
  (void)state;
  const double w[3] = {0, 0, 1}, q[3] = {1, 2, 0}, wy[3] = {0, 1, 0}, qy[3] = {0.5, 0, 1};
  double A[4][4], B[4][4], C[4][4], S[4][4];
  twm_screw_exp(w, q, 0.3, A);
  twm_screw_exp(w, q, 0.9, B);
  twm_screw_exp(w, q, 1.2, S);
  twm_T_mul(TWM_CT44(A), TWM_CT44(B), C);
  assert_T(TWM_CT44(C), TWM_CT44(S));
  twm_screw_exp(wy, qy, -0.7, B);
  twm_T_mul(TWM_CT44(A), TWM_CT44(B), C);
  double p[3] = {0.3, -2.0, 1.7}, r1[3], r2[3];
  twm_T_apply(TWM_CT44(B), p, r1);
  twm_T_apply(TWM_CT44(A), r1, r1);
  twm_T_apply(TWM_CT44(C), p, r2);
  assert_v3(r2, r1[0], r1[1], r1[2], TOL);
}

/* Zero angles: c_k = (s (b + L1), l a, pivot_z). */
static void test_centres_zero(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j;
  double cen[4][3];
  kin_simple_chassis(&c);
  kin_joints(&j, 0, 0, 0, 0, 0);
  assert_int_equal(twm_kin_wheel_centres(&c, &j, cen), TWB_OK);
  assert_v3(cen[TWM_FL], 2, 1, 0.5, TOL);
  assert_v3(cen[TWM_FR], 2, -1, 0.5, TOL);
  assert_v3(cen[TWM_RL], -3, 1, 0.5, TOL);
  assert_v3(cen[TWM_RR], -3, -1, 0.5, TOL);
}

/* Front: P + L1 (cos th, 0, -sin th). Rear: Rz(gamma) (-(b2 + L1 cos th), l a,
 * pivot_z - L1 sin th), the articulation turning the whole rear leg. */
static void test_centres_angles(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j;
  double cen[4][3];
  const double g = 20 * TWB_RAD_PER_DEG, t0 = 30 * TWB_RAD_PER_DEG, t1 = -10 * TWB_RAD_PER_DEG, t2 = 40 * TWB_RAD_PER_DEG,
               t3 = 5 * TWB_RAD_PER_DEG;
  kin_simple_chassis(&c);
  kin_joints(&j, g, t0, t1, t2, t3);
  assert_int_equal(twm_kin_wheel_centres(&c, &j, cen), TWB_OK);
  assert_v3(cen[TWM_FL], 1 + cos(t0), 1, 0.5 - sin(t0), TOL);
  assert_v3(cen[TWM_FR], 1 + cos(t1), -1, 0.5 - sin(t1), TOL);
  const double th[2] = {t2, t3}, l[2] = {1, -1};
  for (int i = 0; i < 2; i++) {
    double x = -(2 + cos(th[i])), y = l[i];
    assert_v3(cen[TWM_RL + i], cos(g) * x - sin(g) * y, sin(g) * x + cos(g) * y,
              0.5 - sin(th[i]), TOL);
  }
  /* positive gamma swings the rear to the right (-y): the machine steers right */
  assert_true(cen[TWM_RL][1] < 1.0 && cen[TWM_RR][1] < -1.0);
}

/* Leg pivot frames: origin at the current pivot, axes turned by the joints:
 * front-left at theta: [Ry(theta) | P]; rear-right with gamma:
 * [Rz(gamma) Ry(-theta) | Rz(gamma) P]; zero angles: pure translation. */
static void test_leg_frames(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j;
  double T[4][4];
  const double g = 25 * TWB_RAD_PER_DEG, th = 35 * TWB_RAD_PER_DEG, ct = cos(th), st = sin(th);
  const double cg = cos(g), sg = sin(g);
  kin_simple_chassis(&c);
  kin_joints(&j, 0, 0, 0, 0, 0);
  twm_kin_leg_transform(&c, &j, TWM_RL, T);
  const double E0[4][4] = {{1, 0, 0, -2}, {0, 1, 0, 1}, {0, 0, 1, 0.5}, {0, 0, 0, 1}};
  assert_T(TWM_CT44(T), E0);
  kin_joints(&j, g, th, 0, 0, th);
  twm_kin_leg_transform(&c, &j, TWM_FL, T);
  const double E1[4][4] = {{ct, 0, st, 1}, {0, 1, 0, 1}, {-st, 0, ct, 0.5}, {0, 0, 0, 1}};
  assert_T(TWM_CT44(T), E1);
  twm_kin_leg_transform(&c, &j, TWM_RR, T);
  /* Rz(g) Ry(-th) = [[cg ct, -sg, -cg st], [sg ct, cg, -sg st], [st, 0, ct]];
   * pivot (-2, -1, 0.5) -> (-2 cg + sg, -2 sg - cg, 0.5) */
  const double E2[4][4] = {{cg * ct, -sg, -cg * st, -2 * cg + sg},
                           {sg * ct, cg, -sg * st, -2 * sg - cg},
                           {st, 0, ct, 0.5},
                           {0, 0, 0, 1}};
  assert_T(TWM_CT44(T), E2);
  double x[3] = {-1.0, 0, 0}, cen[4][3], p[3]; /* wheel centre: (s L1, 0, 0) */
  twm_T_apply(TWM_CT44(T), x, p);
  assert_int_equal(twm_kin_wheel_centres(&c, &j, cen), TWB_OK);
  assert_v3(p, cen[TWM_RR][0], cen[TWM_RR][1], cen[TWM_RR][2], TOL);
}

/* Mirror y -> -y maps (gamma, FL, FR, RL, RR) to (-gamma, FR, FL, RR, RL). */
static void test_centres_mirror(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j, jm;
  double cen[4][3], cm[4][3];
  static const int mirror[4] = {TWM_FR, TWM_FL, TWM_RR, TWM_RL};
  kin_simple_chassis(&c);
  kin_joints(&j, 0.3, 0.1, 0.4, -0.2, 0.6);
  kin_joints(&jm, -0.3, 0.4, 0.1, 0.6, -0.2);
  assert_int_equal(twm_kin_wheel_centres(&c, &j, cen), TWB_OK);
  assert_int_equal(twm_kin_wheel_centres(&c, &jm, cm), TWB_OK);
  for (int k = 0; k < 4; k++)
    assert_v3(cm[mirror[k]], cen[k][0], -cen[k][1], cen[k][2], TOL);
}

static void test_centres_bad_args(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j;
  double cen[4][3];
  kin_simple_chassis(&c);
  kin_joints(&j, NAN, 0, 0, 0, 0);
  assert_int_equal(twm_kin_wheel_centres(&c, &j, cen), TWB_EINVAL);
  kin_joints(&j, 0, 0, INFINITY, 0, 0);
  assert_int_equal(twm_kin_wheel_centres(&c, &j, cen), TWB_EINVAL);
  assert_int_equal(twm_kin_wheel_centres(NULL, &j, cen), TWB_EINVAL);
}

/* q = (cos 45, 0, 0, sin 45) is Rz(90): O's x axis points along G's y. */
static void test_pose_from_quat(void **state)
{
  (void)state;
  const double h = sqrt(0.5), q[4] = {h, 0, 0, h}, t[3] = {10, 20, 1};
  twm_pose P;
  double x[3] = {1, 0, 0}, g[3];
  twm_pose_from_quat(q, t, &P);
  twm_pose_to_G(&P, x, g);
  assert_v3(g, 10, 21, 1, TOL);
  const double q2[4] = {2 * h, 0, 0, 2 * h}; /* not unit: normalised first */
  twm_pose_from_quat(q2, t, &P);
  twm_pose_to_G(&P, x, g);
  assert_v3(g, 10, 21, 1, TOL);
}

/* O -> G -> O is the identity, for a general attitude. */
static void test_pose_round_trip(void **state)
{
  (void)state;
  const double q[4] = {0.9, 0.1, -0.3, 0.2}, t[3] = {-4, 7, 2.5};
  twm_pose P;
  double p[3] = {1.5, -0.25, 3.0}, g[3], back[3];
  twm_pose_from_quat(q, t, &P);
  twm_pose_to_G(&P, p, g);
  twm_pose_to_O(&P, g, back);
  assert_v3(back, p[0], p[1], p[2], TOL);
  twm_pose_to_O(&P, p, g);
  twm_pose_to_G(&P, g, back);
  assert_v3(back, p[0], p[1], p[2], TOL);
}

/* A quaternion from a rotation matrix and back: every branch of Shepperd's
 * choice (trace largest, then each diagonal entry), the half turns included,
 * gives the matrix again to 1e-15 and a unit quaternion with w >= 0. */
static void test_quat_from_R(void **state)
{
  (void)state;
  static const double zero[3] = {0.0, 0.0, 0.0};
  static const double q_in[][4] = {{1, 0, 0, 0},       {0.9, 0.3, -0.2, 0.1}, {0.1, 0.9, 0.3, -0.2},
                                   {0.1, -0.3, 0.9, 0.2}, {0.05, 0.2, -0.1, 0.95}, {0, 1, 0, 0},
                                   {0, 0, 1, 0},       {0, 0, 0, 1},          {-0.5, 0.5, 0.5, 0.5}};
  for (size_t c = 0; c < sizeof q_in / sizeof q_in[0]; c++) {
    twm_pose P, Q;
    double q[4], n = 0.0;
    twm_pose_from_quat(q_in[c], zero, &P);
    twm_quat_from_R(TWB_CM33(P.R), q);
    for (int i = 0; i < 4; i++)
      n += q[i] * q[i];
    assert_double_equal(n, 1.0, 1e-15);
    assert_true(q[0] >= 0.0);
    twm_pose_from_quat(q, zero, &Q);
    for (int r = 0; r < 3; r++)
      for (int k = 0; k < 3; k++)
        assert_double_equal(Q.R[r][k], P.R[r][k], 1e-15);
  }
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_exp_zero_is_identity), cmocka_unit_test(test_exp_z_through_point),
    cmocka_unit_test(test_exp_y),               cmocka_unit_test(test_exp_diagonal_axis),
    cmocka_unit_test(test_composition),         cmocka_unit_test(test_centres_zero),
    cmocka_unit_test(test_exp_axes_bitwise),
    cmocka_unit_test(test_centres_angles),      cmocka_unit_test(test_leg_frames),
    cmocka_unit_test(test_centres_mirror),
    cmocka_unit_test(test_centres_bad_args),    cmocka_unit_test(test_pose_from_quat),
    cmocka_unit_test(test_pose_round_trip),
    cmocka_unit_test(test_quat_from_R),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
