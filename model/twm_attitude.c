/* twm_attitude: attitude in the gravity-aligned frame and tilt about an axis. */
#include "twm_attitude.h"

#include <math.h>

#include "twm_estimate.h"
#include "twm_kin.h"
#include "twm_types.h"
#include "twb_math.h"

int twm_attitude_frame(const double q_wxyz[4], double R[3][3])
{
  static const double zero[3] = {0.0, 0.0, 0.0};
  double n2 = 0.0, down_O[3];
  twm_pose pose;
  for (int i = 0; i < 4; i++)
    n2 += q_wxyz[i] * q_wxyz[i];
  if (!(n2 > 1e-18) || !isfinite(n2))
    return TWB_EINVAL;
  twm_pose_from_quat(q_wxyz, zero, &pose);
  for (int i = 0; i < 3; i++) /* down_O = R_OG^T (0, 0, -1) */
    down_O[i] = -pose.R[2][i];
  return twm_estimate_frame(down_O, R);
}

/* u made a unit vector; 0 when it is degenerate. */
static int unit_axis(const double u[3], double out[3])
{
  double n = twb_norm(u);
  if (!(n > 1e-9) || !isfinite(n))
    return 0;
  for (int i = 0; i < 3; i++)
    out[i] = u[i] / n;
  return 1;
}

int twm_attitude_tilt(const double q_wxyz[4], const double u[3], double *tilt)
{
  static const double zhat[3] = {0.0, 0.0, 1.0};
  double R[3][3], a[3], side[3];
  if (!unit_axis(u, a) || twm_attitude_frame(q_wxyz, R) != TWB_OK)
    return TWB_EINVAL;
  double zb[3] = {R[0][2], R[1][2], R[2][2]}; /* O's z axis in Gl */
  twb_cross(a, zhat, side);                  /* where a turn +phi about a moves the top */
  *tilt = atan2(twb_dot(zb, side), twb_dot(zb, zhat));
  return TWB_OK;
}

int twm_attitude_tilt_rate(const double q_wxyz[4], const double gyro[3], const double u[3], double *rate)
{
  double R[3][3], a[3], w[3];
  if (!unit_axis(u, a) || twm_attitude_frame(q_wxyz, R) != TWB_OK)
    return TWB_EINVAL;
  twb_mv(TWB_CM33(R), gyro, w);
  *rate = twb_dot(w, a);
  return TWB_OK;
}

int twm_attitude_body_rate(const double q0_wxyz[4], const double q1_wxyz[4], double dt, double w[3])
{
  const double *a = q0_wxyz, *b = q1_wxyz;
  double na = 0.0, nb = 0.0;
  for (int i = 0; i < 4; i++) {
    na += a[i] * a[i];
    nb += b[i] * b[i];
  }
  if (!(na > 1e-18) || !(nb > 1e-18) || !isfinite(na + nb) || !(dt > 0.0) || !isfinite(dt))
    return TWB_EINVAL;
  double d[4] = {a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], /* conj(a) b */
                 a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2],
                 a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1],
                 a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0]};
  if (d[0] < 0.0) /* q and -q are one attitude: take the rotation of at most pi */
    for (int i = 0; i < 4; i++)
      d[i] = -d[i];
  double vn = sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
  double angle = 2.0 * atan2(vn, d[0]);
  double k = vn > 1e-15 ? angle / (vn * dt) : 2.0 / (d[0] * dt); /* small angle: 2 v / w */
  for (int i = 0; i < 3; i++)
    w[i] = k * d[i + 1];
  return TWB_OK;
}

double twm_frame_roll(const double y[3], const double z[3], const double n[3], const double w[3], double *rate)
{
  double a = twb_dot(y, n), b = twb_dot(z, n), wy[3], wz[3];
  if (rate != NULL) {
    twb_cross(w, y, wy);
    twb_cross(w, z, wz);
    *rate = (twb_dot(wy, n) * b - a * twb_dot(wz, n)) / (a * a + b * b);
  }
  return atan2(a, b);
}
