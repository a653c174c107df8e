/* twmon_tilt: the plant's measured tilt about the twin's critical axis, and the
 * line geometry the validation mode compares against the truth. Pure math. */
#ifndef TWMON_TILT_H
#define TWMON_TILT_H

/* Measured tilt of the front frame about the tilt axis with unit direction
 * axis_dir (gravity-aligned frame, z up; the contract orders the support
 * polygon clockwise seen from above, so tipping outward over an edge is a
 * right-hand rotation about -axis_dir). att_q is the IMU attitude body->G
 * (w, x, y, z; normalised here). Let u = -axis_dir, z_b the body z axis in G,
 * and P the projection onto the plane normal to u: the tilt is the signed
 * angle from P e_z to P z_b, right-handed about u, in rad, (-pi, pi].
 * Zero when the front frame is level. Returns 0, or -1 when axis_dir or att_q
 * is degenerate (norm below 1e-9) or not finite; *tilt is then untouched. */
int twmon_measured_tilt(const double att_q[4], const double axis_dir[3], double *tilt);

/* Rate of that tilt: the body angular rate gyro (rad/s, body frame) turned
 * into G by att_q and projected on u = -axis_dir, in rad/s. Returns 0, or -1
 * on degenerate input as above. */
int twmon_measured_tilt_rate(const double att_q[4], const double gyro[3], const double axis_dir[3],
                             double *rate);

/* Angle between two directions (need not be unit), rad in [0, pi]; -1 when
 * either is degenerate. */
double twmon_angle_between(const double a[3], const double b[3]);

/* Shortest distance between the lines p1 + s d1 and p2 + s d2 (m), parallel
 * lines included; -1 when a direction is degenerate. */
double twmon_line_distance(const double p1[3], const double d1[3], const double p2[3], const double d2[3]);

#endif
