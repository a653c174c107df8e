/* twm_attitude: the IMU attitude seen in the twin's gravity-aligned frame Gl
 * (z up, x the heading made horizontal, origin at O; twm_estimate_frame),
 * and the tilt about a tilt axis measured from it. The twin and the monitor
 * both use these, so a predicted and a measured tilt mean the same thing. */
#ifndef TWM_ATTITUDE_H
#define TWM_ATTITUDE_H

/* Rotation R (O -> Gl) from the attitude quaternion q (w, x, y, z; body/O ->
 * G, normalised here): the yaw drops out. Returns 0 or TWB_EINVAL. */
int twm_attitude_frame(const double q_wxyz[4], double R[3][3]);

/* Tilt (rad, (-pi, pi]) of O's z axis from vertical, right-handed about the
 * horizontal tip axis u (unit, in Gl; for a polygon edge, twm_edge.tip_axis,
 * which is -axis_dir on the wire). Zero when O is level. Returns 0 or
 * TWB_EINVAL (degenerate quaternion or axis). */
int twm_attitude_tilt(const double q_wxyz[4], const double u[3], double *tilt);

/* Rate of that tilt (rad/s): the body rate gyro (rad/s, O axes) projected on
 * u in Gl. Returns 0 or TWB_EINVAL. */
int twm_attitude_tilt_rate(const double q_wxyz[4], const double gyro[3], const double u[3], double *rate);

/* Roll (rad, (-pi, pi]) of a frame with axes y and z (unit, G) relative
 * to the ground plane of unit normal n: atan2(y . n, z . n), the plant's
 * truth tilt; its rate under the frame's angular velocity w (rad/s, G) into
 * *rate when rate is not NULL. */
double twm_frame_roll(const double y[3], const double z[3], const double n[3], const double w[3], double *rate);

/* The constant body rate w (rad/s, O axes) that turns attitude q0 into q1
 * (both w, x, y, z; body/O -> G, normalised here) in dt s: the rotation
 * vector of conj(q0) q1 over dt, the shorter way round. What a gyro reads on
 * average between two attitudes, so the two can be checked against each other.
 * Returns 0 or TWB_EINVAL (degenerate quaternion, dt not > 0). */
int twm_attitude_body_rate(const double q0_wxyz[4], const double q1_wxyz[4], double dt, double w[3]);

#endif
