/* trp_model: the twin's tilt model (twm_predict_chassis, the function the
 * twin engine calls) about the paper's tilting axis, the line through the
 * tilting side's wheels, from one sensor state, under gravity alone (the
 * paper's model: no inertial load, tyres rigid). */
#ifndef TRP_MODEL_H
#define TRP_MODEL_H

#include "tiltwin.h"
#include "twm_tilt.h"
#include "twm_types.h"

typedef struct trp_model_in {
  const twm_chassis *chassis;
  const tiltwin_ChassisState *state; /* the sensor state at the start */
  double leg_acc[TWM_NWHEELS];       /* rad/s^2, prescribed leg accelerations */
  double steer_acc;                  /* rad/s^2, prescribed steering acceleration */
  int side;                          /* +1: tilting left (about FL-RL), -1: right (FR-RR) */
  int method;                        /* TWM_TILT_CVODE or TWM_TILT_FIXED (0.1 s) */
  double horizon;                    /* s */
  int nout;                          /* trajectory samples, 2..TWM_TILT_MAXOUT */
  int steers;                        /* 1: the tyres hold the machine to its path, so it yaws
                                        with the articulation as it drives on (twm_turn); 0:
                                        they cannot (no cornering stiffness): the frame stands */
} trp_model_in;

typedef struct trp_model_out {
  int wheel_a, wheel_b; /* the axis: the tilting side's wheels */
  int wheel_c;          /* the lifted side's lower wheel (it lands first) */
  double phi0;          /* rad, tilt about the axis at the start, outward positive: O's z axis
                           from vertical (twm_attitude_tilt, as the twin and monitor measure it) */
  double rate0;         /* rad/s, tilt rate about the axis at the start, outward positive */
  double peak;          /* rad, predicted peak tilt (same reference as phi0) */
  double t_peak;        /* s after the start */
  int tips;             /* predicted to tip over within the horizon */
  int n;                /* trajectory samples kept */
  twm_tilt_sample traj[TWM_TILT_MAXOUT]; /* at horizon / (nout - 1) spacing from the start (t in s
                                            after it, phi rad and phi_dot rad/s outward) */
} trp_model_out;

/* Predicts the tilt about the tilting side's edge: axis along the tilting
 * side's wheel centres made horizontal, start tilt and rate from the IMU
 * attitude and gyro about it, joints from the state with the prescribed
 * accelerations. Returns 0, or TWB_EINVAL (bad input), TWB_EGEOM
 * (degenerate geometry), TWB_ESOLVER. */
int trp_model_side(twm_tilt_solver *sol, const trp_model_in *in, trp_model_out *out);

#endif
