/* twp_vehicle: one articulated four-wheel-legged chassis as an ODE multibody
 * system in its own world: 6 bodies (front and rear frame, four leg arms
 * each carrying its wheel), articulation and leg hinges with motors, soft
 * tyre contacts that carry the wheel drive (the wheels' spin is kinematic);
 * its actuators, its ideal sensors and the simulator's truth. */
#ifndef TWP_VEHICLE_H
#define TWP_VEHICLE_H

#include <stddef.h>
#include <stdint.h>

#include "tiltwin.h"
#include "twm_types.h"
#include "twp_ground.h"
#include "twp_scenario.h"

/* twp_vehicle_step results besides 0. */
#define TWP_STEP_TIPPED 1   /* the chassis passed the tip-over angle; stop stepping it */

typedef struct twp_vehicle twp_vehicle;

/* Actuator commands from outside (ActuatorCommand): a non-finite target
 * leaves that actuator to the scenario schedule. Modes as TWP_MODE_*. */
typedef struct twp_command {
  int leg_mode[4];        /* TWP_MODE_HOLD..TWP_MODE_ACCEL */
  double leg_target[4];   /* rad, rad/s or rad/s^2 */
  int steer_mode;         /* TWP_MODE_HOLD..TWP_MODE_ACCEL */
  double steer_target;    /* rad, rad/s or rad/s^2 */
  double drive_torque[4]; /* N m per wheel */
} twp_command;

/* Builds the vehicle of scenario s with chassis c on ground g (both must
 * outlive it) and id. Returns 0 or TWB_EPHYS / TWB_ENOMEM with a one-line
 * reason (naming the scenario field when it is one) in err. */
int twp_vehicle_create(const twm_chassis *c, const twp_scenario *s, const twp_ground *g, uint32_t id,
                       twp_vehicle **out, char *err, size_t errlen);

void twp_vehicle_destroy(twp_vehicle *v);

/* Advances one step of s->step seconds: schedule, actuators, contacts, ODE.
 * Returns 0, TWP_STEP_TIPPED or TWB_EODE (ODE's reason on stderr). */
int twp_vehicle_step(twp_vehicle *v);

/* 1 when the vehicle has tipped over (|tilt| beyond its scenario's
 * tipover angle: the step that got there returned TWP_STEP_TIPPED), else 0. */
int twp_vehicle_tipped(const twp_vehicle *v);

/* Simulated time since the vehicle's start, s (a whole number of steps). */
double twp_vehicle_time(const twp_vehicle *v);

/* How the direct solver's steps went (physics_step): steps whose
 * speculative unbounded solve was kept, and tries that broke a bound and
 * were solved again with all bounds. Both 0 with quickstep or
 * "speculative": false. */
typedef struct twp_solver_stats {
  long long kept;
  long long failed;
} twp_solver_stats;
void twp_vehicle_solver_stats(const twp_vehicle *v, twp_solver_stats *out);

/* Ideal sensor values (no faults) and the truth at the current instant;
 * seq, t_ns and active_faults are left for the caller. */
void twp_vehicle_sense(const twp_vehicle *v, tiltwin_ChassisState *st, tiltwin_PlantTruth *tr);

/* Takes over the actuators a command names (see twp_command). */
void twp_vehicle_command(twp_vehicle *v, const twp_command *cmd);

/* Actuator and plant faults. Leg faults: stall (locked), force factor
 * (weaken; 1 restores), collapse (no force). Tyre stiffness/damping factor
 * (1 restores). A payload of mass (kg) fixed at pos (m, front frame O), or
 * mass 0 to remove it. Returns 0 or TWB_EINVAL / TWB_ENOMEM. */
int twp_vehicle_leg_stall(twp_vehicle *v, int leg, int on);
int twp_vehicle_leg_force(twp_vehicle *v, int leg, double factor);
int twp_vehicle_tyre_factor(twp_vehicle *v, int wheel, double factor);
int twp_vehicle_payload(twp_vehicle *v, double mass, const double pos[3]);

/* Whole-machine mass (kg) and CoM in G (m), payload included. */
void twp_vehicle_com(const twp_vehicle *v, double *mass, double com[3]);

/* CoM (m) of the machine in the front frame O, payload included. */
void twp_vehicle_com_O(const twp_vehicle *v, double com_O[3]);

/* Wheel centres (m) in the front frame O, from the ODE bodies. */
void twp_vehicle_wheel_centres_O(const twp_vehicle *v, double centre_O[4][3]);

/* The chassis and scenario the vehicle was built from. */
const twm_chassis *twp_vehicle_chassis(const twp_vehicle *v);

/* twp_tyre_slides of the vehicle's scenario's tyres. */
int twp_vehicle_tyres_slide(const twp_vehicle *v);

/* N s/m, the vertical damping of each of its tyres (the scenario's, else the chassis's). */
double twp_vehicle_tyre_damping(const twp_vehicle *v);

/* Current joint angles and rates (gamma, theta; accelerations zero). */
void twp_vehicle_joints(const twp_vehicle *v, twm_joints *j);

/* Table tilt angle (rad) now: the gravity tilt of a tilt table, else 0. */
double twp_vehicle_table_tilt(const twp_vehicle *v);

/* Tyre k (0..3) after the last step. */
typedef struct twp_tyre_state {
  double fz;         /* N, normal force */
  double fx, fy;     /* N, contact force along the rolling direction and the lateral n x roll */
  double tan_alpha;  /* 1, lateral slip: wheel centre's lateral over longitudinal speed (0 lifted) */
  double deflection; /* m, largest tyre deflection of its contacts (0 lifted) */
  int bottomed;      /* the rim bottomed (deflection at the section height) */
} twp_tyre_state;
void twp_vehicle_tyre(const twp_vehicle *v, int k, twp_tyre_state *out);

/* Episodes the plant reports (docs/plant.md, "Log"): a leg cylinder at its
 * relief pressure (its force limit), a leg on its hard stop, the
 * articulation on its stop, a tyre's rim bottomed. */
enum { TWP_EV_LEG_RELIEF = 0, TWP_EV_LEG_STOP, TWP_EV_ARTIC_STOP, TWP_EV_TYRE_BOTTOMING, TWP_EV_KINDS };

typedef struct twp_vehicle_event {
  int kind;    /* TWP_EV_* */
  int wheel;   /* leg or wheel 0..3; -1 for the articulation */
  int start;   /* 1: the episode starts, 0: it ends */
  double peak; /* at the end: the episode's largest cylinder force (N, relief), hinge torque
                  about its axis (N m, stops) or tyre normal force (N, bottoming); else 0 */
} twp_vehicle_event;

/* Moves up to max queued events (oldest first) into out and returns how
 * many; the queue holds the steps since the last call (at most one start or
 * end per episode a step). */
int twp_vehicle_events(twp_vehicle *v, twp_vehicle_event *out, int max);

/* Ends every open episode (queued as events), as when the run stops. */
void twp_vehicle_end_episodes(twp_vehicle *v);

/* Name of an event kind ("leg_relief", "leg_stop", "artic_stop", "tyre_bottoming"). */
const char *twp_event_name(int kind);

#endif
