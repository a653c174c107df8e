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
 * and finite. Returns 0 or TWB_EINVAL. */
int twm_estimate_frame(const double gravity_O[3], double R[3][3]);

/* What the machine's sensors say, for the contact estimate. */
typedef struct twm_est_sensors {
  double down_O[3];       /* gravity's direction in O, from the IMU attitude (need not be unit) */
  int have_f;             /* 1: f_O holds the accelerometer reading; 0: static, g along down_O */
  double f_O[3];          /* m/s^2, IMU specific force a - g in O */
  double cyl_force[4];    /* N, leg cylinder forces, positive pushing the wheel toward the ground */
  double drive_torque[4]; /* N m, wheel drive torques, positive driving forward (zeros: none) */
  double theta_ddot[4];   /* rad/s^2, leg swing accelerations (at the sample's time; zeros: none) */
  double omega_O[3];      /* rad/s, the front frame's body rate (the gyro, O axes; zeros: none) */
  double omega_dot_O[3];  /* rad/s^2, its rate of change (at the sample's time; zeros: none) */
  double ground_hint_O[3]; /* the ground's up normal in O when fewer than three wheels are loaded
                              (the last one fitted, say); zeros: vertical */
  double max_ground_turn;  /* rad, the most a fitted ground may turn from the hint in this sample
                              (the ground's turn rate times the time since the hint's sample);
                              <= 0: no limit */
  int doubt_coplanar;      /* 1: four loaded wheel centres on one plane are held to that limit
                              too (they were not all loaded in the sample before: a glitch
                              of the leg balances in a throw, not new ground); 0: they show
                              the ground by themselves */
} twm_est_sensors;

/* Contacts and wheel loads from sensors. Each leg and wheel is balanced
 * about its pivot in the frame's accelerating reference: cylinder torque,
 * the leg's weight under the effective gravity at its own CoM, g - a = -f
 * less the frame's rotation there, omega_dot x r + omega x (omega x r) with
 * r from the IMU at O (so a leg in a bounce's free fall weighs nothing, and a
 * rear leg swung up by a strike's roll acceleration is not taken for loaded), the traction of the drive torque at
 * the contact, the ground's normal reaction, the leg's own swing
 * acceleration times its inertia about the pivot, and its turning with the
 * frame (its inertia about its CoM under omega_dot, with the gyroscopic and
 * Coriolis terms). Outputs:
 * p_Gl contact points (m) in the frame of twm_estimate_frame(down_O);
 * wheel_load (N, that normal reaction); in_contact = load above
 * TWM_EST_LOAD_FRACTION m g / 4. The ground normal under the wheels is taken
 * as the normal of the plane through the loaded wheel centres (3 or 4), or
 * the hint with fewer, when within 45 deg of vertical, else vertical; it is
 * written to normal_O (unit, up, in O; may be NULL). Returns 0, TWB_EINVAL
 * (NULL, non-finite or zero input) or TWB_EGEOM (a wheel's contact is
 * vertically under its pivot, so its load is unknown). */
int twm_estimate_contacts(const twm_chassis *c, const twm_joints *j, const twm_est_sensors *in,
                          double p_Gl[4][3], int in_contact[4], double wheel_load[4], double normal_O[3]);

/* The same with the bodies at j given (twm_mass_bodies(c, j) or
 * twm_mass_poses(c, j): their velocities are not read; the caller needs
 * them too: computed once). Same returns; TWB_EINVAL for NULL bodies. */
int twm_estimate_contacts_at(const twm_chassis *c, const twm_joints *j, const twm_bodyset *bodies,
                             const twm_est_sensors *in, double p_Gl[4][3], int in_contact[4], double wheel_load[4],
                             double normal_O[3]);

/* Unit normal t of the plane through the loaded points p[k] (wheel centres,
 * or contacts: the same plane shifted), oriented against down (need not be
 * unit): for four, the cross product of the diagonals FL-RR and FR-RL, exact
 * when they are coplanar, with *twist the distance between the diagonals (m;
 * 0 for three). Returns how many are loaded (3 or 4), or 0 when fewer or
 * the plane is degenerate (t and *twist then unspecified). The twin fits its
 * ground with it, the monitor reads the twin's ground from an estimate. */
int twm_estimate_wheel_plane(const double p[4][3], const int loaded[4], const double down[3], double t[3],
                             double *twist);

#endif
