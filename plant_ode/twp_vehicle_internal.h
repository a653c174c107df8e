/* twp_vehicle_int: what the files of the vehicle share and nothing outside
 * them may use: the vehicle's record, its control and contact records, and
 * the twp__ functions each file gives the others (twp_body.c, twp_actuator.c,
 * twp_contact.c, twp_solve.c, twp_sense.c, twp_vehicle.c). */
#ifndef TWP_VEHICLE_INTERNAL_H
#define TWP_VEHICLE_INTERNAL_H

#include <math.h>

#include <ode/ode.h>

#include "twb_error.h"
#include "twp_ode.h"
#include "twp_vehicle.h"

/* ODE is built in double precision: its vectors (dReal *) go to twb_math.h
 * and into double[3] as they are. */
_Static_assert(_Generic((dReal)0, double: 1, default: 0), "the plant needs ODE built with dDOUBLE");

#define TWP_MAX_BODIES 7 /* two frames, four legs with their wheels, the payload */
#define TWP_N_MOTORS 5   /* articulation (0), four legs (1 + k); the drive is in the contacts */

typedef struct twp__joint_ctl {
  int mode;        /* TWP_MODE_HOLD..TWP_MODE_ACCEL */
  double value;    /* rad (hold, position), rad/s (rate), rad/s^2 (accel) */
  double t_end;    /* s, when the action ends and the joint holds */
  double rate_cmd; /* rad/s, integrated rate of an ACCEL action */
  int commanded;   /* an outside command owns the joint */
} twp__joint_ctl;

typedef struct twp__wheel_drive {
  int mode;        /* TWP_MODE_SPEED, _TORQUE or _COAST */
  double value;    /* m/s or N m */
  double t_end;    /* s, when the action ends and the wheel coasts */
  int commanded;
} twp__wheel_drive;

/* One tyre contact as the step builds it (twp__make_contacts). */
typedef struct twp__tyre_contact {
  double roll[3]; /* 1, rolling direction: axle x n, normalised */
  double lever;   /* m, wheel centre to contact point (the loaded rolling radius) */
  double cosine;  /* 1, |axle x n|: 1 unless the wheel leans against the surface */
  double t1[3];   /* 1, ODE's friction direction 1: roll when driven, else lateral */
  double lim1;    /* N, absolute bound of direction 1, or 0: mu times the normal force */
  int two;        /* direction 2 (n x t1) is a friction row too */
  double lat[3];  /* 1, lateral direction n x roll */
  double vx;      /* m/s, wheel centre's velocity along roll before the step */
  double tan_alpha; /* 1, lateral slip: its velocity along lat over |vx| (at least TWP__V_SLIP_MIN) */
  double depth;   /* m, the tyre's deflection at this contact */
} twp__tyre_contact;

/* Longitudinal speed (m/s) below which the lateral slip is taken over this
 * speed instead (the slip of a tyre at rest is not defined). */
#define TWP__V_SLIP_MIN 0.01

/* An event episode being watched (twp_episode.c). */
typedef struct twp__episode {
  int on;      /* the episode is open */
  double peak; /* N or N m, the largest magnitude since it began */
  double off;  /* s, how long the condition has not held while open */
} twp__episode;

#define TWP__EVQ 16 /* queued events: at most one start or end per episode a step (13) */

struct twp_vehicle {
  const twm_chassis *c;
  const twp_scenario *s;
  const twp_ground *g;
  uint32_t id;
  dWorldID world;
  dJointGroupID contacts;
  dBodyID front, rear, leg[4], payload; /* leg k carries wheel k (its spin is kinematic) */
  dGeomID tyre[4];              /* wheel k's sphere, on leg body k */
  dJointID artic, leg_j[4], payload_j;
  dJointFeedback fb_artic, fb_leg[4], fb_contact[4][2];
  dJointFeedback fb_row[4][2][3]; /* the speculative solve's rows of each contact (normal, t1, t2) */
  dJointID row_j[4][2][3];      /* their double-ball joints on leg k, disabled while unused (twp_contact.c) */
  int n_rows[4][2];             /* how many of them */
  dContactGeom contact_geom[4][2];
  twp__tyre_contact tc[4][2];
  double axle_b[4][3];          /* 1, wheel k's axle in leg body k's frame */
  double spin_rate[4];          /* rad/s, wheel spin relative to its leg (positive drives forward) */
  double drive_t[4];            /* N m, drive torque: the tyre's force along its rolling direction times its lever */
  double slip_stiffness;        /* N, tyre longitudinal slip stiffness (force per unit slip) */
  int n_contacts[4];            /* contact joints of each tyre in this step (0..2) */
  double gamma0, theta0[4];     /* rad, joint angles at creation (hinge zero) */
  double com_front_O[3];        /* m, front frame CoM in O */
  twp__joint_ctl leg_ctl[4], steer_ctl;
  twp__wheel_drive drive[4];
  unsigned char started[TWP_MAX_ACTIONS];
  int stalled[4];
  double leg_factor[4];         /* 1, cylinder force factor */
  double tyre_factor[4];        /* 1, tyre stiffness and damping factor */
  double payload_mass;          /* kg */
  long long n;                  /* steps taken */
  double phi;                   /* rad, table tilt */
  double phi_dot;               /* rad/s, its rate */
  double gvec[3];               /* m/s^2, gravity in G */
  double vO_prev[3];            /* m/s, velocity of O in G at the previous step */
  double aO[3];                 /* m/s^2, acceleration of O in G over the last step */
  double vcom_prev[3];          /* m/s, velocity of the CoM in G at the previous step */
  double acom[3];               /* m/s^2, acceleration of the CoM in G over the last step (truth) */
  int touching[4];              /* a contact joint existed in the last step */
  double contact_pos[4][3];     /* m, contact points in G */
  double fn[4];                 /* N, normal forces */
  double f_roll[4], f_lat[4];   /* N, contact force along the rolling and lateral directions */
  double tan_alpha[4];          /* 1, lateral slip at the first contact (0 when lifted) */
  double deflection[4];         /* m, the tyre's largest deflection in the last step (0 when lifted) */
  int bottomed[4];              /* the rim bottomed in the last step */
  double tyre_cz;               /* N s/m, tyre damping: the scenario's or the chassis's */
  twp__episode ep[TWP_EV_KINDS][4]; /* event episodes; the articulation's is [TWP_EV_ARTIC_STOP][0] */
  twp_vehicle_event evq[TWP__EVQ];
  int n_ev;
  unsigned long ode_seed;       /* ODE's own RNG (quickstep ordering), per vehicle */
  double motor_fmax[TWP_N_MOTORS]; /* N m, force limits of the motors this step (speculative step) */
  double motor_q[TWP_N_MOTORS];    /* rad, their hinge angles at the start of this step (twp__apply_actuators) */
  unsigned char relaxed[TWP_N_MOTORS]; /* motor i's limit was lifted for the first solve */
  unsigned char tyre_relaxed[4]; /* tyre k's contacts were unbounded rows in it */
  int hold[TWP_N_MOTORS + 4];   /* steps left in which motor i / tyre k (TWP_N_MOTORS + k) keeps its bounds in it */
  twp_solver_stats solver;      /* speculative solves kept and failed */
  twp_ode_diag diag;
};

/* x clamped to [-lim, lim]. */
static inline double twp__clamp(double x, double lim)
{
  return fmax(-lim, fmin(lim, x));
}

/* ------------------------------------------------------------ twp_body.c */

/* Places the bodies, joints, row joints and tyre geoms of v (v->c, s, g,
 * world set) for the initial joints j0 and wheel centres centre_O (m, O):
 * O over the scenario's position, z along the ground normal, the lowest tyre
 * pressed in by its static deflection. R gets the initial attitude of O in G.
 * Returns 0 or TWB_ENOMEM. */
int twp__build_bodies(twp_vehicle *v, const twm_joints *j0, const double centre_O[4][3], double R[3][3]);

/* The vehicle's bodies in b (the payload last, when there is one); returns
 * how many. */
int twp__body_list(const twp_vehicle *v, dBodyID b[TWP_MAX_BODIES]);

/* ------------------------------------------------------------ twp_actuator.c */

/* Every joint held at j0 and every wheel driven at speed (m/s), no fault. */
void twp__init_controls(twp_vehicle *v, const twm_joints *j0, double speed);

/* Starts the scenario actions due at time t (s). */
void twp__run_schedule(twp_vehicle *v, double t);

/* Sets the motors for the step of h (s) at time t (s) and records their
 * hinge angles in motor_q; ends the drive actions due. */
void twp__apply_actuators(twp_vehicle *v, double t, double h);

/* Leg k's angle theta_k and the articulation angle gamma now, rad. */
double twp__leg_angle(const twp_vehicle *v, int k);
double twp__artic_angle(const twp_vehicle *v);

/* ------------------------------------------------------------ twp_contact.c */

/* Where each tyre touches the ground this step (contact_geom, n_contacts). */
void twp__find_contacts(twp_vehicle *v);

/* Contact joints (or, for a tyre in tyre_relaxed, unbounded rows) of the
 * contacts found, for the step of h (s), and the torque drive's force.
 * Returns 0 or TWB_EODE. */
int twp__make_contacts(twp_vehicle *v, double h);

/* Empties the step's contact joints and disables the row joints. */
void twp__clear_contacts(twp_vehicle *v);

/* After a speculative solve: each relaxed contact's force (the sum of its
 * rows') into its contact feedback, as a contact joint would give it. */
void twp__gather_rows(twp_vehicle *v);

/* After the step: normal forces, contact points, drive torques and wheel
 * spins; then clears the contacts. */
void twp__read_contacts(twp_vehicle *v);

/* Tyre friction coefficient on this ground, 1. */
double twp__tyre_mu(const twp_vehicle *v);

/* ------------------------------------------------------------ twp_solve.c */

/* Contacts and one ODE step of h (s), the speculative first solve where it
 * applies (twp_solve.c). Returns 0 or TWB_EODE. */
int twp__physics_step(twp_vehicle *v, double h);

/* ------------------------------------------------------------ twp_episode.c */

/* After a step: starts and ends the event episodes (relief, stops,
 * bottoming) and queues them. */
void twp__watch_episodes(twp_vehicle *v);

/* ------------------------------------------------------------ twp_sense.c */

/* Position (m) and velocity (m/s) of O in G; either may be NULL. */
void twp__point_O(const twp_vehicle *v, double pos[3], double vel[3]);
/* Mass (kg), CoM (m) and CoM velocity (m/s) of all bodies, in G; vel may be NULL. */
void twp__com_motion(const twp_vehicle *v, double *mass, double com[3], double vel[3]);

/* Torque (N m) that joint j's feedback fb puts on its body1 about the hinge axis. */
double twp__hinge_torque(dJointID j, const dJointFeedback *fb);

/* Roll of the front frame relative to the ground plane (rad); its rate
 * (rad/s) in *rate when rate is not NULL. */
double twp__tilt(const twp_vehicle *v, double *rate);

#endif
