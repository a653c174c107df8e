/* twm_bounce: the chassis as one free multibody on its four tyres, for tyres
 * that make no lateral force (the paper's ADAMS tyre: Fiala without
 * cornering stiffness). The rigid tilt about an edge (twm_tilt) holds the
 * edge in the ground; thrown by a strike, such a machine leaves it, flies and
 * lands on its springs, which no rotation about a fixed line can follow. Here
 * the six bodies move as one free system: its joints prescribed as in
 * twm_predict (twm_predict_joints_at), the ground a twm_ground (a plane or
 * slope with bumps), each tyre a unilateral spring and damper along the
 * ground's normal at its wheel centre's foot (the plant's sphere: deflection
 * r - the centre's distance to the ground), no force along the ground.
 * docs/model.md section 4.7. */
#ifndef TWM_BOUNCE_H
#define TWM_BOUNCE_H

#include "twm_ground.h"
#include "twm_types.h"

#define TWM_BOUNCE_MAXOUT 256

/* Where the run starts, in the ground frame Gl (z up; any yaw). */
typedef struct twm_bounce_start {
  twm_joints j0;      /* joints at t = 0 with their rates and prescribed accelerations */
  double att_q[4];    /* 1, attitude (w, x, y, z) rotating O into Gl */
  double gyro[3];     /* rad/s, angular velocity of the front frame, O axes */
  double com[3];      /* m, the machine's CoM, Gl */
  double vel_O[3];    /* m/s, velocity of O's origin, O axes (ChassisState.vel) */
  twm_ground ground;  /* the ground, in the frame of com and att_q */
  double tyre_k;      /* N/m per tyre, > 0 */
  double tyre_c;      /* N s/m per tyre, >= 0 */
} twm_bounce_start;

/* The machine at one time of the run. */
typedef struct twm_bounce_sample {
  double t;       /* s from the start */
  double att_q[4]; /* 1, attitude of O in Gl (w, x, y, z), unit */
  double gyro[3]; /* rad/s, angular velocity of O, O axes */
  double com[3];  /* m, CoM, Gl */
  double com_vel[3]; /* m/s, CoM velocity, Gl */
  double load[TWM_NWHEELS]; /* N, tyre normal forces */
  double wheel[TWM_NWHEELS][3]; /* m, wheel centres, Gl */
} twm_bounce_sample;

typedef struct twm_bounce_solver twm_bounce_solver;

/* A solver for runs of twm_bounce_run (Dormand-Prince, twm_rk), reused run to run. Returns 0
 * (caller owns *out, freed with twm_bounce_destroy), TWB_EINVAL or TWB_ENOMEM. */
int twm_bounce_create(twm_bounce_solver **out);
void twm_bounce_destroy(twm_bounce_solver *s);

/* Runs the machine from st for horizon s (> 0) and writes nout (2 to
 * TWM_BOUNCE_MAXOUT) samples horizon / (nout - 1) apart into out, the first at
 * t = 0. Returns 0, TWB_EINVAL (bad argument, non-finite input) or
 * TWB_ESOLVER (the integrator failed: too many steps, a step too small). */
int twm_bounce_run(twm_bounce_solver *s, const twm_chassis *c, const twm_bounce_start *st, double horizon,
                   int nout, twm_bounce_sample *out);

#endif
