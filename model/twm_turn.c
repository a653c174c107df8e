/* twm_turn: yaw kinematics of the articulated machine and the acceleration
 * field of its planar motion. */
#include "twm_turn.h"

#include <math.h>

void twm_turn_axles(const double cen[TWM_NWHEELS][3], double gamma, double *L_f, double *L_r)
{
  double fx = 0.5 * (cen[TWM_FL][0] + cen[TWM_FR][0]);
  double rx = 0.5 * (cen[TWM_RL][0] + cen[TWM_RR][0]), ry = 0.5 * (cen[TWM_RL][1] + cen[TWM_RR][1]);
  *L_f = fx;
  *L_r = -(rx * cos(gamma) + ry * sin(gamma)); /* the rear frame's x axis is Rz(gamma) x */
}

double twm_turn_yaw_rate(double v, double gamma, double gamma_dot, double L_f, double L_r)
{
  return -(v * sin(gamma) + L_r * gamma_dot) / (L_f * cos(gamma) + L_r);
}

double twm_turn_yaw_accel(double v, double gamma, double gamma_dot, double gamma_ddot, double L_f, double L_r)
{
  double n = v * sin(gamma) + L_r * gamma_dot, d = L_f * cos(gamma) + L_r;
  double n_dot = v * cos(gamma) * gamma_dot + L_r * gamma_ddot, d_dot = -L_f * sin(gamma) * gamma_dot;
  return -(n_dot * d - n * d_dot) / (d * d);
}

void twm_turn_accel(double v, double w, double w_dot, const double axle[3], const double p[3], double out[3])
{
  double dx = p[0] - axle[0], dy = p[1] - axle[1];
  out[0] = -w_dot * dy - w * w * dx;
  out[1] = v * w + w_dot * dx - w * w * dy;
  out[2] = 0.0;
}
