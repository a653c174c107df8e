/* twm_kin: product-of-exponentials kinematics of the four-wheel-legged
 * articulated chassis (derivation: docs/kinematics.md). */
#include "twm_kin.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "twb_math.h"

/* Contact search: iterations of the normal-foot fixed point and its step tolerance (m). */

static void T_identity(double T[4][4])
{
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 4; k++)
      T[i][k] = (i == k) ? 1.0 : 0.0;
}

/* K^2 for K = [w]x, the sums of K K without its zero terms (in the same
 * order: dropping a +-0 term changes no value the caller sees). */
static void skew_squared(const double w[3], double K2[3][3])
{
  K2[0][0] = -w[2] * w[2] - w[1] * w[1];
  K2[1][1] = -w[2] * w[2] - w[0] * w[0];
  K2[2][2] = -w[1] * w[1] - w[0] * w[0];
  K2[0][1] = w[1] * w[0];
  K2[0][2] = w[2] * w[0];
  K2[1][0] = w[0] * w[1];
  K2[1][2] = w[2] * w[1];
  K2[2][0] = w[0] * w[2];
  K2[2][1] = w[1] * w[2];
}

/* R of exp([w] theta) for the chassis' own axes, (0, +-1, 0) (the legs) and
 * (0, 0, 1) (the articulation), s = sin(theta), c1 = 1 - cos(theta) finite:
 * twm_screw_exp's sums I + s K + c1 K^2 without their zero terms, bit for bit.
 * There a diagonal entry is 1 + (+-0 + c1 (-1)) = 1 - c1, or 1 + (+-0) = 1; an
 * entry with one nonzero term x is 0 + (x + +-0) = x + 0.0 (x itself, or +0
 * for x = -0); one with none is 0 + (+-0) = +0 (the identity's zeros stay).
 * Returns 0 when w is not such an axis (the general sums then). */
static int axis_rotation(const double w[3], double s, double c1, double T[4][4])
{
  if (w[0] == 0.0 && w[2] == 0.0 && (w[1] == 1.0 || w[1] == -1.0)) { /* about y: rows x and z turn */
    T[0][0] = 1.0 - c1;
    T[0][2] = s * w[1] + 0.0;
    T[2][0] = s * -w[1] + 0.0;
    T[2][2] = 1.0 - c1;
    return 1;
  }
  if (w[0] == 0.0 && w[1] == 0.0 && w[2] == 1.0) { /* about z */
    T[0][0] = 1.0 - c1;
    T[0][1] = -s + 0.0;
    T[1][0] = s + 0.0;
    T[1][1] = 1.0 - c1;
    return 1;
  }
  return 0;
}

void twm_screw_exp(const double w[3], const double q[3], double theta, double T[4][4])
{
  const double K[3][3] = {{0.0, -w[2], w[1]}, {w[2], 0.0, -w[0]}, {-w[1], w[0], 0.0}};
  double s, c1, K2[3][3];
  T_identity(T);
  if (theta == 0.0)
    return; /* exactly what the general case gives: I, no translation */
  s = sin(theta);
  c1 = 1.0 - cos(theta);
  if (!isfinite(theta) || !axis_rotation(w, s, c1, T)) {
    skew_squared(w, K2);
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 3; k++)
        T[i][k] += s * K[i][k] + c1 * K2[i][k];
  }
  for (int i = 0; i < 3; i++) /* p = (I - R) q */
    T[i][3] = q[i] - (T[i][0] * q[0] + T[i][1] * q[1] + T[i][2] * q[2]);
}

void twm_T_mul(const double A[4][4], const double B[4][4], double C[4][4])
{
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 4; k++)
      C[i][k] = A[i][0] * B[0][k] + A[i][1] * B[1][k] + A[i][2] * B[2][k] + A[i][3] * B[3][k];
}

void twm_T_apply(const double T[4][4], const double p[3], double out[3])
{
  double t[3];
  for (int i = 0; i < 3; i++)
    t[i] = T[i][0] * p[0] + T[i][1] * p[1] + T[i][2] * p[2] + T[i][3];
  for (int i = 0; i < 3; i++)
    out[i] = t[i];
}

void twm_kin_pivot0(const twm_chassis *c, int k, double P[3], double w[3])
{
  double s = (k == TWM_FL || k == TWM_FR) ? 1.0 : -1.0;
  double l = (k == TWM_FL || k == TWM_RL) ? 1.0 : -1.0;
  P[0] = s * (s > 0 ? c->b1 : c->b2);
  P[1] = l * c->a;
  P[2] = c->pivot_z;
  w[0] = 0.0;
  w[1] = s;
  w[2] = 0.0;
}

void twm_kin_rear_transform(double gamma, double T[4][4])
{
  static const double z[3] = {0.0, 0.0, 1.0}, o[3] = {0.0, 0.0, 0.0};
  twm_screw_exp(z, o, gamma, T);
}

void twm_kin_leg_transform_at(const twm_chassis *c, const twm_joints *j, int k, const double Trear[4][4],
                              double T[4][4])
{
  double P[3], w[3], g[4][4];
  twm_kin_pivot0(c, k, P, w);
  twm_screw_exp(w, P, j->theta[k], g);
  if (k == TWM_RL || k == TWM_RR) {
    double gl[4][4];
    memcpy(gl, g, sizeof gl);
    twm_T_mul(Trear, TWM_CT44(gl), g);
  }
  /* T = g Trans(P), written out: R stays, the translation is R P + p (the
   * same sums, in the same order, as the product with the translation). */
  for (int i = 0; i < 3; i++) {
    for (int m = 0; m < 3; m++)
      T[i][m] = g[i][m];
    T[i][3] = g[i][0] * P[0] + g[i][1] * P[1] + g[i][2] * P[2] + g[i][3];
  }
  T[3][0] = T[3][1] = T[3][2] = 0.0;
  T[3][3] = 1.0;
}

void twm_kin_leg_transform(const twm_chassis *c, const twm_joints *j, int k, double T[4][4])
{
  double Trear[4][4];
  if (k == TWM_RL || k == TWM_RR)
    twm_kin_rear_transform(j->gamma, Trear);
  twm_kin_leg_transform_at(c, j, k, TWM_CT44(Trear), T);
}

static int joints_finite(const twm_joints *j)
{
  if (!isfinite(j->gamma))
    return 0;
  for (int k = 0; k < TWM_NWHEELS; k++)
    if (!isfinite(j->theta[k]))
      return 0;
  return 1;
}

int twm_kin_wheel_centres(const twm_chassis *c, const twm_joints *j, double centre_O[4][3])
{
  double Trear[4][4];
  if (!c || !j || !centre_O || !joints_finite(j))
    return TWB_EINVAL;
  twm_kin_rear_transform(j->gamma, Trear); /* once for both rear legs */
  for (int k = 0; k < TWM_NWHEELS; k++) {
    double P[3], w[3], T[4][4];
    twm_kin_pivot0(c, k, P, w);
    double c0[3] = {w[1] * c->L1, 0.0, 0.0}; /* in the pivot frame; w[1] = s_k */
    twm_kin_leg_transform_at(c, j, k, TWM_CT44(Trear), T);
    twm_T_apply(TWM_CT44(T), c0, centre_O[k]);
  }
  return TWB_OK;
}

void twm_pose_to_G(const twm_pose *P, const double pO[3], double pG[3])
{
  twb_mv(P->R, pO, pG);
  twb_axpy(pG, 1.0, P->t, pG);
}

void twm_pose_to_O(const twm_pose *P, const double pG[3], double pO[3])
{
  double d[3];
  twb_axpy(pG, -1.0, P->t, d);
  twb_mtv(P->R, d, pO);
}

void twm_pose_from_quat(const double q_wxyz[4], const double t[3], twm_pose *P)
{
  double n = sqrt(q_wxyz[0] * q_wxyz[0] + q_wxyz[1] * q_wxyz[1] + q_wxyz[2] * q_wxyz[2] +
                  q_wxyz[3] * q_wxyz[3]);
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
  if (n > 0.0 && isfinite(n)) {
    w = q_wxyz[0] / n;
    x = q_wxyz[1] / n;
    y = q_wxyz[2] / n;
    z = q_wxyz[3] / n;
  }
  P->R[0][0] = 1 - 2 * (y * y + z * z);
  P->R[0][1] = 2 * (x * y - w * z);
  P->R[0][2] = 2 * (x * z + w * y);
  P->R[1][0] = 2 * (x * y + w * z);
  P->R[1][1] = 1 - 2 * (x * x + z * z);
  P->R[1][2] = 2 * (y * z - w * x);
  P->R[2][0] = 2 * (x * z - w * y);
  P->R[2][1] = 2 * (y * z + w * x);
  P->R[2][2] = 1 - 2 * (x * x + y * y);
  for (int i = 0; i < 3; i++)
    P->t[i] = t[i];
}

int twm_kin_contacts(const twm_chassis *c, const twm_pose *P, const twm_joints *j,
                     const twm_ground *g, double p_G[4][3], int in_contact[4], double tol)
{
  double centre[4][3];
  if (!P || !g || !p_G || !in_contact || !isfinite(tol))
    return TWB_EINVAL;
  int rc = twm_kin_wheel_centres(c, j, centre);
  if (rc != TWB_OK)
    return rc;
  for (int k = 0; k < TWM_NWHEELS; k++) {
    double cG[3], n[3];
    twm_pose_to_G(P, centre[k], cG);
    double d = twm_ground_foot(g, cG, n);
    twb_axpy(cG, -c->r, n, p_G[k]);
    in_contact[k] = d <= c->r + tol;
  }
  return TWB_OK;
}

void twm_quat_from_R(const double R[3][3], double q[4])
{
  double tr = R[0][0] + R[1][1] + R[2][2], s;
  if (tr >= R[0][0] && tr >= R[1][1] && tr >= R[2][2]) {
    s = 2.0 * sqrt(1.0 + tr);
    q[0] = 0.25 * s;
    q[1] = (R[2][1] - R[1][2]) / s;
    q[2] = (R[0][2] - R[2][0]) / s;
    q[3] = (R[1][0] - R[0][1]) / s;
  } else if (R[0][0] >= R[1][1] && R[0][0] >= R[2][2]) {
    s = 2.0 * sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);
    q[0] = (R[2][1] - R[1][2]) / s;
    q[1] = 0.25 * s;
    q[2] = (R[0][1] + R[1][0]) / s;
    q[3] = (R[0][2] + R[2][0]) / s;
  } else if (R[1][1] >= R[2][2]) {
    s = 2.0 * sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]);
    q[0] = (R[0][2] - R[2][0]) / s;
    q[1] = (R[0][1] + R[1][0]) / s;
    q[2] = 0.25 * s;
    q[3] = (R[1][2] + R[2][1]) / s;
  } else {
    s = 2.0 * sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]);
    q[0] = (R[1][0] - R[0][1]) / s;
    q[1] = (R[0][2] + R[2][0]) / s;
    q[2] = (R[1][2] + R[2][1]) / s;
    q[3] = 0.25 * s;
  }
  if (q[0] < 0.0)
    for (int i = 0; i < 4; i++)
      q[i] = -q[i];
}
