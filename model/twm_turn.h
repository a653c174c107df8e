/* twm_turn: the articulated machine driving: its front frame's yaw from the
 * articulation (both axles rolling without side slip) and the acceleration
 * field of that planar motion, the moving frame's load on the tilt (the
 * paper's driving direction coordinate). Frame O (docs/kinematics.md): x
 * forward, y left, z up; gamma > 0 steers right. SI; derivation in
 * docs/model.md section 5. */
#ifndef TWM_TURN_H
#define TWM_TURN_H

#include "twm_types.h"

/* Articulation axis to the front axle (L_f, along O's x) and to the rear
 * axle (L_r, along the rear frame's -x), m, from the wheel centres cen (m,
 * in O) at articulation angle gamma (rad). */
void twm_turn_axles(const double cen[TWM_NWHEELS][3], double gamma, double *L_f, double *L_r);

/* The front frame's yaw rate (rad/s, counter-clockwise about z) when its
 * axle moves forward at v (m/s): -(v sin g + L_r g') / (L_f cos g + L_r);
 * -v / R_f in a steady turn, R_f = (L_f cos g + L_r) / sin g. */
double twm_turn_yaw_rate(double v, double gamma, double gamma_dot, double L_f, double L_r);

/* Its time derivative (rad/s^2) at constant v and axle distances, with the
 * articulation's acceleration gamma_ddot (rad/s^2). */
double twm_turn_yaw_accel(double v, double gamma, double gamma_dot, double gamma_ddot, double L_f, double L_r);

/* Acceleration (m/s^2, O axes, in O's xy plane) of the front frame's point
 * p (m, in O) while the front axle centre axle (m, in O) moves forward at a
 * constant v (m/s) and the frame yaws at w (rad/s) with w_dot (rad/s^2):
 * v w y + w_dot z x d - w^2 d, d = p - axle in the xy plane. */
void twm_turn_accel(double v, double w, double w_dot, const double axle[3], const double p[3], double out[3]);

#endif
