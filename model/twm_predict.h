/* twm_predict: tilt prediction over a horizon from the current state, for a
 * rigid body about a support edge or for the articulated chassis with
 * prescribed leg and steering accelerations. Uses twm_tilt. */
#ifndef TWM_PREDICT_H
#define TWM_PREDICT_H

#include "twm_support.h"
#include "twm_tilt.h"

/* What a prediction reports. */
typedef struct twm_prediction {
  twm_tilt_result run;   /* trajectory (fixed spacing, <= 64 samples) and events */
  double peak_tilt;      /* rad, max phi over the horizon (>= phi0) */
  double time_to_peak;   /* s */
  int tips_over;         /* 1 when the CoM crosses the axis within the horizon */
  double time_to_tip;    /* s, NaN when it does not tip */
} twm_prediction;

/* A rigid body tilting about edge `edge` of the support s (s->com is its
 * CoM): mass (kg), inertia about the CoM (kg m^2, G axes), CoM acceleration
 * accel (m/s^2, G, may be NULL) added as an inertial load, gravity (m/s^2).
 * Starts at phi0 (rad) with phi_dot0 (rad/s, positive tipping outward) and
 * predicts over horizon (s) with nout samples, using cfg_in for method and
 * tolerances (NULL: defaults). Returns 0 or a TWB_E* code. */
int twm_predict_rigid(twm_tilt_solver *sol, const twm_support *s, int edge, double mass,
                      const double inertia[3][3], const double accel[3], double gravity,
                      double phi0, double phi_dot0, double horizon, int nout,
                      const twm_tilt_config *cfg_in, twm_prediction *out);

/* Bodies b (all in one ground-fixed frame, z up, with their current
 * joint-induced velocities, e.g. twm_mass_bodies moved to G) tilting about
 * the axis through axis_point (m) along the unit tip axis u (positive phi
 * tips outward), with the joint motion frozen at its current rates (J, B
 * and the CoM constant over the horizon). g_eff: effective gravity g - a
 * (m/s^2) in that frame. Returns 0 or a TWB_E* code. */
int twm_predict_bodies(twm_tilt_solver *sol, const twm_bodyset *b, const double axis_point[3],
                       const double u[3], const double g_eff[3], double phi0, double phi_dot0,
                       double horizon, int nout, const twm_tilt_config *cfg_in,
                       twm_prediction *out);

/* The chassis tilting about the line through the contacts of wheels
 * wheel_a and wheel_b (TWM_FL..); wheel_c (on the lifted side) fixes the
 * ground plane at t = 0 (the plane of the three wheel centres is r above
 * it). phi is the body's roll about that axis relative to the ground; the
 * lifted side's legs move where it touches down (docs/model.md section 5).
 * The joints j0 hold the current angles, rates and the prescribed
 * accelerations (gamma_ddot, theta_ddot), kept until a rate limit
 * (leg_rate_max, steer_rate_max) or a stop of the chassis is reached.
 * g_eff_O: effective gravity g - a (m/s^2: gravity minus the CoM
 * acceleration, i.e. minus an accelerometer's specific force) in O at the
 * start, when the chassis is tilted by phi0 (all zero: level ground and the
 * chassis's gravity). */
typedef struct twm_chassis_tilt {
  const twm_chassis *chassis;
  twm_joints j0;
  int wheel_a, wheel_b, wheel_c;
  double g_eff_O[3]; /* m/s^2, in O at t = 0 */
  double speed;      /* m/s, forward speed of the front axle (constant over the horizon): the
                        machine then yaws with the articulation (twm_turn) and the tilt feels
                        that motion's acceleration at the CoM; 0: the frame stands */
  int turn_change_only; /* 1: only the change of that acceleration from t = 0 enters (g_eff_O
                           holds the measured load of now, the twin's case) */
  int exact_coeffs;  /* 1: rebuild the bodies at every solver request (reference, slow);
                        0: degree-10 Chebyshev interpolants (11 nodes) per smooth segment (<= 0.5 s) */
  const twm_bodyset *bodies0; /* the bodies at j0's angles (twm_mass_poses suffices: their velocities
                                 are not read), when the caller has them: not built again for the
                                 turn's baseline, nor at t = 0 while no joint moves; NULL: built */
} twm_chassis_tilt;

/* Prediction for the chassis (see twm_chassis_tilt). Returns 0 or a TWB_E*
 * code (TWB_EGEOM when the three wheels are collinear). */
int twm_predict_chassis(twm_tilt_solver *sol, const twm_chassis_tilt *ct, double phi0,
                        double phi_dot0, double horizon, int nout, const twm_tilt_config *cfg_in,
                        twm_prediction *out);

/* Joint state at time t (s) of the prescribed motion from j0: constant
 * accelerations, clamped by the chassis rate limits and stops. */
void twm_predict_joints_at(const twm_chassis *c, const twm_joints *j0, double t, twm_joints *out);

#endif
