/* twmon_tilt: measured tilt (the model's definition), world-to-level frame change, line geometry. */
#include "twmon_tilt.h"

#include <math.h>
#include <string.h>

#include "twb_math.h"
#include "twm_attitude.h"
#include "twm_estimate.h"
#include "twm_kin.h"
#include "twm_types.h"

#define DEGENERATE 1e-9

/* Unit copy of v in out: 0, or TWB_EINVAL when v is not finite or too short. */
static int unit3(const double v[3], double out[3])
{
  memcpy(out, v, 3 * sizeof *out);
  double n = twb_unit(out);
  return isfinite(n) && n >= DEGENERATE ? 0 : TWB_EINVAL;
}

int twmon_measured_tilt(const double att_q[4], const double axis_dir[3], double *tilt)
{
  double t;
  if (twm_attitude_tilt(att_q, axis_dir, &t) != TWB_OK || !isfinite(t))
    return TWB_EINVAL;
  *tilt = t;
  return 0;
}

int twmon_measured_tilt_rate(const double att_q[4], const double gyro[3], const double axis_dir[3],
                             double *rate)
{
  double r;
  if (twm_attitude_tilt_rate(att_q, gyro, axis_dir, &r) != TWB_OK || !isfinite(r))
    return TWB_EINVAL;
  *rate = r;
  return 0;
}

int twmon_world_to_level(const double att_q[4], const double v[3], double out[3])
{
  static const double origin[3] = {0.0, 0.0, 0.0};
  double R[3][3], vo[3];
  twm_pose pose;
  if (twm_attitude_frame(att_q, R) != TWB_OK) /* also rejects a degenerate att_q */
    return TWB_EINVAL;
  twm_pose_from_quat(att_q, origin, &pose); /* R_OG */
  twm_pose_to_O(&pose, v, vo);              /* R_OG^T v */
  twb_mv(TWB_CM33(R), vo, out);
  return 0;
}

double twmon_angle_between(const double a[3], const double b[3])
{
  double ua[3], ub[3], c[3];
  if (unit3(a, ua) != 0 || unit3(b, ub) != 0)
    return -1.0;
  twb_cross(ua, ub, c);
  return atan2(twb_norm(c), twb_dot(ua, ub));
}

double twmon_line_distance(const double p1[3], const double d1[3], const double p2[3], const double d2[3])
{
  double u1[3], u2[3], n[3], dp[3], t[3];
  if (unit3(d1, u1) != 0 || unit3(d2, u2) != 0)
    return -1.0;
  twb_sub(p2, p1, dp);
  twb_cross(u1, u2, n);
  double nn = twb_norm(n);
  if (nn > 1e-9)
    return fabs(twb_dot(dp, n)) / nn;
  twb_cross(dp, u1, t); /* parallel: distance of p2 from line 1 */
  return twb_norm(t);
}

int twmon_ground_normal(const tiltwin_TwinEstimate *e, double n[3])
{
  static const double down[3] = {0.0, 0.0, -1.0};
  int loaded[4];
  double t[3], twist;
  for (int k = 0; k < 4; k++)
    loaded[k] = e->in_contact[k];
  if (twm_estimate_wheel_plane(TWB_CM33(e->contact), loaded, down, t, &twist) == 0 || !(t[2] >= M_SQRT1_2))
    return 0;
  memcpy(n, t, sizeof t);
  return 1;
}

double twmon_plane_tilt(const double n[3], const double axis_dir[3])
{
  double side[3] = {axis_dir[1], -axis_dir[0], 0.0}; /* axis_dir x z: where a tilt moves the top */
  return atan2(twb_dot(n, side), n[2]);
}
