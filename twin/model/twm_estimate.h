/* twm_estimate: wheel contacts and wheel loads from sensors alone (joint
 * angles, IMU attitude, leg cylinder forces), for the twin that knows no
 * ground map. */
#ifndef TWM_ESTIMATE_H
#define TWM_ESTIMATE_H

#include "twm_types.h"

/* A wheel counts as carrying load when its estimated load exceeds this
 * fraction of m g / 4 (reasons: docs/kinematics.md, "Contact estimation"). */
#define TWM_EST_LOAD_FRACTION 0.05

/* Rotation R from O into the gravity-aligned frame Gl: z_l = -gravity_O
 * (up), x_l = O's x axis made horizontal (heading kept), y_l = z_l x x_l;
 * origin at O. pGl = R pO. gravity_O need not be unit but must be non-zero
 * and finite. Returns 0 or TWM_EINVAL. */
int twm_estimate_frame(const double gravity_O[3], double R[3][3]);

/* Contacts and wheel loads from sensors. gravity_O: the "down" direction in
 * O (from the IMU attitude); cyl_force: leg cylinder forces (N, positive
 * pushing the wheel toward the ground). Outputs: p_Gl contact points (m) in
 * the frame of twm_estimate_frame(); wheel_load (N, vertical ground reaction
 * from the static moment balance of each leg about its pivot, including
 * the leg's and wheel's own weight); in_contact = load above
 * TWM_EST_LOAD_FRACTION m g / 4. The ground normal under the wheels is taken
 * as the normal of the plane through the loaded wheel centres (3 or 4) when
 * it is within 45 deg of vertical, else vertical.
 * Returns 0, TWM_EINVAL (NULL, non-finite or zero input) or TWM_EGEOM (a
 * wheel's contact is vertically under its pivot, so its load is unknown). */
int twm_estimate_contacts(const twm_chassis *c, const twm_joints *j, const double gravity_O[3],
                          const double cyl_force[4], double p_Gl[4][3], int in_contact[4],
                          double wheel_load[4]);

#endif
