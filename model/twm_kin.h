/* twm_kin: screw-theory (product of exponentials) kinematics of the chassis:
 * wheel centres in O, poses O <-> G, ground contact points. Conventions:
 * docs/kinematics.md and twm_types.h. */
#ifndef TWM_KIN_H
#define TWM_KIN_H

#include "twm_ground.h"
#include "twm_types.h"

/* C before C23 does not convert double[4][4] to const double[4][4]
 * implicitly; wrap non-const arguments of the functions below in these. */
#define TWM_CT44(T) ((const double(*)[4])(T))

/* Homogeneous transform exp([xi] theta) of a revolute joint with unit axis w
 * through point q, turning by theta (rad, right hand about w). The twist is
 * xi = (w, v) with v = -w x q (angular part first); T = [R, (I - R) q; 0 1]
 * with R = I + sin(theta)[w] + (1 - cos(theta))[w]^2. w must be unit. */
void twm_screw_exp(const double w[3], const double q[3], double theta, double T[4][4]);

/* C = A B for 4x4 homogeneous transforms (C may alias neither A nor B). */
void twm_T_mul(const double A[4][4], const double B[4][4], double C[4][4]);

/* out = R p + t for T = [R t; 0 1] (out may alias p). */
void twm_T_apply(const double T[4][4], const double p[3], double out[3]);

/* Wheel centres (m) in frame O for the joint angles in j:
 * c_k = exp(xi_gamma gamma) exp(xi_k theta_k) c_k(0) for rear legs (no
 * articulation factor for front legs), xi_gamma about the z axis through O,
 * xi_k about (0, s_k, 0) through the pivot P_k(0). Returns 0 or TWB_EINVAL
 * (NULL or non-finite angle). */
int twm_kin_wheel_centres(const twm_chassis *c, const twm_joints *j, double centre_O[4][3]);

/* Frame poses in O. twm_kin_rear_transform: the rear frame's, exp(xi_gamma
 * gamma), a turn by gamma about the z axis through O (origin O; for this
 * frame pose and POE displacement coincide). twm_kin_leg_transform: leg k's
 * pivot frame, T_k = g_k Trans(P_k(0)) with the POE displacement
 * g_k = [exp(xi_gamma gamma)] exp(xi_k theta_k) (articulation factor for
 * rear legs only): origin at the current pivot, axes = O's axes carried by
 * the joints (at zero angles T_k is the pure translation to P_k(0)). A point
 * with coordinates x in that frame is at T_k x in O; the wheel centre is at
 * x = (s_k L1, 0, 0). k in 0..3; j must be finite. */
void twm_kin_leg_transform(const twm_chassis *c, const twm_joints *j, int k, double T[4][4]);
/* twm_kin_leg_transform with the rear frame's pose Trear =
 * twm_kin_rear_transform(j->gamma) already at hand (read for rear legs
 * only; the same bits): who needs several legs turns gamma once. */
void twm_kin_leg_transform_at(const twm_chassis *c, const twm_joints *j, int k, const double Trear[4][4],
                              double T[4][4]);
void twm_kin_rear_transform(double gamma, double T[4][4]);

/* Leg-k pivot P_k(0) (m, in O at gamma = 0) and swing axis w_k(0) = (0, s_k, 0). */
void twm_kin_pivot0(const twm_chassis *c, int k, double P[3], double w[3]);

/* Point from O to G: pG = R pO + t (pG may alias pO). */
void twm_pose_to_G(const twm_pose *P, const double pO[3], double pG[3]);

/* Point from G to O: pO = R^T (pG - t) (pO may alias pG). */
void twm_pose_to_O(const twm_pose *P, const double pG[3], double pO[3]);

/* Pose from a unit quaternion (w, x, y, z) rotating O into G and the position
 * t (m) of O in G. The quaternion is normalised first; a zero quaternion
 * gives the identity rotation. */
void twm_pose_from_quat(const double q_wxyz[4], const double t[3], twm_pose *P);

/* The unit quaternion (w, x, y, z, w >= 0) of a rotation matrix R (proper,
 * orthonormal): twm_pose_from_quat's inverse (Shepperd: from the largest of
 * the four squared components, so no division by a small one). */
void twm_quat_from_R(const double R[3][3], double q_wxyz[4]);

/* Contact point under each wheel in G, p = c - r n with n the ground normal at
 * the foot of the normal through the wheel centre c (the tyre meets the
 * ground perpendicularly; found by a short fixed-point iteration, exact on a
 * plane). in_contact[k] = 1 when the tyre reaches the ground within tol (m):
 * distance from c to the ground along n <= r + tol. Returns 0 or TWB_EINVAL. */
int twm_kin_contacts(const twm_chassis *c, const twm_pose *P, const twm_joints *j,
                     const twm_ground *g, double p_G[4][3], int in_contact[4], double tol);

#endif
