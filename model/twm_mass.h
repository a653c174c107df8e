/* twm_mass: mass properties of the six chassis bodies in frame O for given
 * joint angles, their joint-induced velocities, and the totals. */
#ifndef TWM_MASS_H
#define TWM_MASS_H

#include "twm_types.h"

/* Body order in a twm_bodyset. Leg body k (TWM_BODY_LEG0 + k, k = TWM_FL..)
 * lumps the leg arm and its wheel. */
enum { TWM_BODY_FRONT = 0, TWM_BODY_REAR = 1, TWM_BODY_LEG0 = 2 };

/* The six bodies in frame O at joints j: mass (kg), CoM (m), inertia about
 * the own CoM in O axes (kg m^2), and the CoM velocity (m/s) and angular
 * velocity (rad/s) caused by gamma_dot and theta_dot alone, relative to the
 * front frame. The chassis leg/wheel data describe the front-left leg (leg
 * frame: x along the arm toward the wheel, y left, z up at theta = 0); the
 * other legs are its mirror images: leg k maps local (u, v, w) to pivot-based
 * O axes diag(s_k, l_k, 1) before swinging (s = +1 front, l = +1 left).
 * Also the wheel centres at j (out->wheel_centre, bit for bit those of
 * twm_kin_wheel_centres: the leg transforms are at hand here already).
 * Returns 0 or TWB_EINVAL (NULL or non-finite joints). */
int twm_mass_bodies(const twm_chassis *c, const twm_joints *j, twm_bodyset *out);

/* twm_mass_bodies without the joint-induced velocities (vel and omega zero;
 * every other field the same bits), for who needs the poses and mass
 * properties alone (the contact estimate, the totals). Same returns. */
int twm_mass_poses(const twm_chassis *c, const twm_joints *j, twm_bodyset *out);

/* Total mass (kg), CoM (m) and inertia about the total CoM (kg m^2, parallel
 * axis theorem) of the bodies in b, in b's frame. Any output may be NULL.
 * Zero total mass gives zeros. */
void twm_mass_total(const twm_bodyset *b, double *mass, double com[3], double inertia[3][3]);

#endif
