/* twmon_tilt: the plant's measured tilt about the twin's critical axis, and the
 * frame change and line geometry the validation mode compares against the
 * truth. Pure math (the tilt itself is the model's twm_attitude). */
#ifndef TWMON_TILT_H
#define TWMON_TILT_H

#include "twb_error.h"
#include "tiltwin.h"

/* Measured tilt of the front frame O about the tilt axis axis_dir, as the
 * contract defines it (docs/topics.md): axis_dir is a unit vector in the
 * twin's heading-free frame Gl (z up, x the heading made horizontal) oriented
 * so that tipping outward is a right-hand rotation about it; the tilt is the
 * angle of O's z axis from vertical, right-handed about axis_dir, rad in
 * (-pi, pi], zero when O is level. att_q is the IMU attitude O -> G (w, x, y,
 * z; normalised here; its yaw drops out). This is the model's own definition
 * (twm_attitude_tilt), so the twin's predicted and the monitor's measured
 * tilt mean the same. Returns 0, or TWB_EINVAL on a degenerate or
 * non-finite quaternion or axis; *tilt is then untouched. */
int twmon_measured_tilt(const double att_q[4], const double axis_dir[3], double *tilt);

/* Rate of that tilt: the body rate gyro (rad/s, O axes) turned into Gl and
 * projected on axis_dir, in rad/s (twm_attitude_tilt_rate). Returns 0, or
 * TWB_EINVAL on degenerate or non-finite input. */
int twmon_measured_tilt_rate(const double att_q[4], const double gyro[3], const double axis_dir[3],
                             double *rate);

/* The ground under the machine as estimate e shows it: the unit upward
 * normal (Gl) of the plane through the contacts the twin takes for loaded (the
 * twin's own fit, twm_estimate_wheel_plane: the diagonals' cross product
 * for four; the contacts lie at
 * the wheel centres less one common offset, so this is the plane of the
 * loaded wheel centres and turns with the tyres' deflection). Returns 1, or 0
 * when fewer than three are loaded or the plane is further than 45 deg from
 * level (then the twin did not believe it either); *n is then untouched. */
int twmon_ground_normal(const tiltwin_TwinEstimate *e, double n[3]);

/* Tilt of a plane with unit upward normal n (Gl) about the tilt axis
 * axis_dir, the contract's definition applied to n instead of O's z axis:
 * rad, zero for a level plane. */
double twmon_plane_tilt(const double n[3], const double axis_dir[3]);

/* A vector of the world frame G (such as PlantTruth's axis_dir) expressed in
 * the heading-free frame Gl of attitude att_q: out = R_OGl R_OG^T v.
 * Returns 0, or TWB_EINVAL on a degenerate quaternion. */
int twmon_world_to_level(const double att_q[4], const double v[3], double out[3]);

/* Angle between two directions (need not be unit), rad in [0, pi]; -1 when
 * either is degenerate. */
double twmon_angle_between(const double a[3], const double b[3]);

/* Shortest distance between the lines p1 + s d1 and p2 + s d2 (m), parallel
 * lines included; -1 when a direction is degenerate. */
double twmon_line_distance(const double p1[3], const double d1[3], const double p2[3], const double d2[3]);

#endif
