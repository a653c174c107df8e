/* twm_types: the plain value types the tiltwin model library shares between
 * its modules (chassis parameters, kinematics, support, margins, dynamics).
 * Pure C: no DDS, no ODE. All quantities SI. */
#ifndef TWM_TYPES_H
#define TWM_TYPES_H

#include <stddef.h>

#include "twb_error.h"

#define TWM_NWHEELS 4
#define TWM_NBODIES 6 /* front frame, rear frame, four wheel-legs (arm + wheel) */

/* Wheel / leg index, the same on the wire (idl/tiltwin.idl). */
enum { TWM_FL = 0, TWM_FR = 1, TWM_RL = 2, TWM_RR = 3 };

/* One rigid body's mass properties in its own body frame. */
typedef struct twm_body {
  double mass;          /* kg */
  double com[3];        /* m, CoM in the body frame (see each twm_chassis field for the frame) */
  double inertia[3][3]; /* kg m^2, about the CoM, body-frame axes; symmetric positive definite */
} twm_body;

/* Chassis parameters, in the paper's notation where it has one. Frames:
 * chassis frame O (x forward, y left, z up) fixed to the front frame, origin
 * on the articulation axis (vertical, through O). The rear frame turns about
 * that axis by the articulation angle gamma (positive: counter-clockwise
 * seen from above, the rear's tail swings to the right, -y, and the machine
 * steers right: the axle lines meet on -y; docs/kinematics.md).
 *
 * Wheel-leg k has its pivot at P_k = (s_k b, l_k a, pivot_z) in its frame's
 * coordinates, with s = +1, b = b1 for front legs and s = -1, b = b2 for rear
 * legs (rear coordinates turn with gamma), l = +1 left, -1 right. The leg
 * swings about the lateral axis (0, 1, 0) through P_k; at swing angle theta_k
 * the wheel centre is P_k + L1 (s_k cos theta_k, 0, -sin theta_k).
 * Larger theta puts the wheel lower, which lifts that corner of the frame
 * ("lifting" a leg in the paper's sense); smaller theta shortens the leg. */
typedef struct twm_chassis {
  char name[64];            /* label from the file */
  double gravity;           /* m/s^2 */
  double a;                 /* m, half track: centre line to each wheel plane */
  double b1;                /* m, O to the front leg pivots, along x */
  double b2;                /* m, O to the rear leg pivots, along -x of the rear frame */
  double pivot_z;           /* m, height of the leg pivots above O */
  double L1;                /* m, leg length, pivot to wheel centre */
  double r;                 /* m, tyre radius */
  double tyre_width;        /* m */
  double leg_angle0;        /* rad, swing angle of the nominal level stance */
  double leg_angle_min;     /* rad, swing stop (leg shortest) */
  double leg_angle_max;     /* rad, swing stop (leg longest) */
  double artic_max;         /* rad, articulation stop, symmetric */
  twm_body front;           /* front frame, in O */
  twm_body rear;            /* rear frame, in the rear frame (origin O, turns with gamma) */
  twm_body leg;             /* one leg arm without wheel, in the leg frame (origin P_k, x toward the wheel at theta = 0 for a front leg) */
  twm_body wheel;           /* one wheel with tyre, origin at the wheel centre, y along the axle */
  double tyre_kz;           /* N/m, vertical tyre stiffness */
  double tyre_cz;           /* N s/m, vertical tyre damping */
  double tyre_mu;           /* 1, tyre-ground friction coefficient */
  double tyre_section_height; /* m, tyre section height, rim to tread: the deflection where the rim bottoms */
  double leg_cyl_lever;     /* m, moment arm of a leg cylinder about its pivot */
  double leg_cyl_fmax;      /* N, leg cylinder force limit */
  double leg_rate_max;      /* rad/s, leg swing rate limit */
  double steer_torque_max;  /* N m, articulation actuator torque limit */
  double steer_rate_max;    /* rad/s, articulation rate limit */
  double drive_torque_max;  /* N m, per wheel */
} twm_chassis;

/* Joint state of the chassis mechanism (5 DOF inside the machine). */
typedef struct twm_joints {
  double gamma;              /* rad, articulation angle */
  double gamma_dot;          /* rad/s */
  double gamma_ddot;         /* rad/s^2 (prescribed input) */
  double theta[TWM_NWHEELS];      /* rad, leg swing angles */
  double theta_dot[TWM_NWHEELS];  /* rad/s */
  double theta_ddot[TWM_NWHEELS]; /* rad/s^2 (prescribed input) */
} twm_joints;

/* Pose of the chassis frame O in the ground frame G: p_G = R p_O + t. */
typedef struct twm_pose {
  double R[3][3]; /* rotation O -> G */
  double t[3];    /* m, position of O in G */
} twm_pose;

/* One body's mass properties and motion relative to the chassis frame, in a
 * common frame (O or G, as the producing function states). */
typedef struct twm_body_state {
  double mass;          /* kg */
  double com[3];        /* m */
  double inertia[3][3]; /* kg m^2 about the body's CoM, common-frame axes */
  double vel[3];        /* m/s, CoM velocity from joint motion only */
  double omega[3];      /* rad/s, angular velocity from joint motion only */
} twm_body_state;

typedef struct twm_bodyset {
  int n;                               /* bodies in use, <= TWM_NBODIES */
  twm_body_state body[TWM_NBODIES];
  double wheel_centre[TWM_NWHEELS][3]; /* m, wheel centres in O at the same joints (twm_mass_bodies
                                          fills them, as twm_kin_wheel_centres would) */
} twm_bodyset;

#endif
