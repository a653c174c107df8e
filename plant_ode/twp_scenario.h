/* twp_scenario: scenario files (JSON, config/scenarios/, format in
 * docs/plant.md): initial pose and speed, ground, actuator schedule, faults,
 * fleet, timing. A file may "extends" a base file and override parts of it. */
#ifndef TWP_SCENARIO_H
#define TWP_SCENARIO_H

#include <stddef.h>
#include <stdint.h>

#include "twm_ground.h"

#define TWP_MAX_ACTIONS 64
#define TWP_MAX_FAULTS 32
#define TWP_PATH_MAX 512

/* What an action drives. */
enum { TWP_ACT_LEG = 0, TWP_ACT_STEER = 1, TWP_ACT_DRIVE = 2 };

/* How its value is meant. Legs and steering: HOLD (keep the angle of the
 * moment), POSITION (rad), RATE (rad/s), ACCEL (rad/s^2, from the rate of the
 * moment). Drive: SPEED (m/s at the tyre), TORQUE (N m per wheel), COAST. */
enum {
  TWP_MODE_HOLD = 0,
  TWP_MODE_POSITION,
  TWP_MODE_RATE,
  TWP_MODE_ACCEL,
  TWP_MODE_SPEED,
  TWP_MODE_TORQUE,
  TWP_MODE_COAST
};

/* One scheduled actuator action; after `duration` the actuator holds. */
typedef struct twp_action {
  double t;        /* s, start, after the vehicle's own start */
  double duration; /* s, > 0; INFINITY: until the next action on it */
  int target;      /* TWP_ACT_* */
  unsigned mask;   /* legs or wheels it acts on, bit k = index k (steering: 1) */
  int mode;        /* TWP_MODE_* */
  double value;    /* rad, rad/s, rad/s^2, m/s or N m by mode (signs resolved) */
} twp_action;

/* Fault kinds; the active-fault bit of kind k is 1u << k (docs/faults.md). */
enum {
  TWP_FAULT_SENSOR_BIAS = 0,
  TWP_FAULT_SENSOR_NOISE,
  TWP_FAULT_SENSOR_FREEZE,
  TWP_FAULT_LEG_STALL,
  TWP_FAULT_LEG_WEAKEN,
  TWP_FAULT_LEG_COLLAPSE,
  TWP_FAULT_TYRE_LOSS,
  TWP_FAULT_PAYLOAD_SHIFT,
  TWP_FAULT_DROP_SAMPLES,
  TWP_FAULT_DELAY_SAMPLES,
  TWP_FAULT_KINDS
};

/* Sensors a sensor fault can hit. */
enum { TWP_SENS_GYRO = 0, TWP_SENS_ACCEL, TWP_SENS_ATTITUDE, TWP_SENS_LEG_ANGLE, TWP_SENS_ARTIC_ANGLE, TWP_SENS_KINDS };

typedef struct twp_fault {
  int kind;        /* TWP_FAULT_* */
  double t;        /* s, onset after the vehicle's start */
  double duration; /* s, > 0; INFINITY: to the end */
  int sensor;      /* TWP_SENS_* (sensor faults), else -1 */
  int index;       /* axis 0..2, leg or wheel 0..3, or -1: all */
  double value;    /* bias (rad, rad/s, m/s^2), noise std dev (same units), weaken and
                      tyre factor (1), payload mass (kg), drop probability (1), delay (s) */
  double pos[3];   /* m, payload position in the front frame O (payload shift) */
} twp_fault;

/* The ground: the model library's height function (plane or slope plus
 * blocks and bumps) and what only the plant adds. */
typedef struct twp_ground_spec {
  twm_ground shape;      /* plane and obstacles, frame G */
  double friction;       /* 1, ground factor on the tyre's friction coefficient */
  double rough_rms;      /* m, rough ground: RMS height (0: none) */
  double rough_length;   /* m, its dominant wavelength */
  uint64_t rough_seed;   /* its random seed */
  double extent[4];      /* m, x0, x1, y0, y1 of the height field area */
  double cell;           /* m, height field cell size */
  double tilt_rate;      /* rad/s, tilt table: gravity tilts about G's x axis (0: none) */
  double tilt_start;     /* s, when the tilting starts */
  double tilt_max;       /* rad, where it stops */
} twp_ground_spec;

/* How the tyres make their lateral force (docs/plant.md, "Tyre modes").
 * STICK (the default): lateral row rigid up to friction. FIALA: the lateral
 * force of a Fiala tyre from a cornering stiffness (0: none at all, as in
 * the source paper's ADAMS runs). In both the rim bottoms at the chassis's
 * section height. */
enum { TWP_TYRE_STICK = 0, TWP_TYRE_FIALA };

typedef struct twp_tyre_spec {
  int mode;          /* TWP_TYRE_* */
  double cornering;  /* N/rad, cornering stiffness C_alpha (FIALA), >= 0 */
  double damping;    /* N s/m, vertical damping replacing the chassis's cz; NaN: the chassis's */
} twp_tyre_spec;

typedef struct twp_scenario {
  char path[TWP_PATH_MAX];         /* the file it came from */
  char name[64];                   /* label */
  char chassis[TWP_PATH_MAX];      /* chassis parameter file (resolved path) */
  double duration;                 /* s, per vehicle */
  double step;                     /* s, fixed ODE step */
  double rate;                     /* Hz, publish (and log) rate */
  uint64_t seed;                   /* random seed (noise, drops) */
  int quickstep;                   /* 1: dWorldQuickStep, 0: dWorldStep */
  int iterations;                  /* quickstep iterations */
  int speculative;                 /* 1 (default): dWorldStep tries the unbounded solve first (physics_step) */
  uint32_t base_id;                /* first vehicle id */
  int fleet;                       /* vehicles */
  double stagger;                  /* s, start offset between consecutive vehicles */
  double pos[2];                   /* m, initial x, y of O in G */
  double yaw;                      /* rad, initial heading */
  double speed;                    /* m/s, initial forward speed */
  double gamma;                    /* rad, initial articulation angle */
  double theta[4];                 /* rad, initial leg angles; NaN: the chassis's leg_angle0 */
  int tilting_side;                /* +1 left, -1 right: the side the chassis is expected to tilt to */
  double tipover_angle;            /* rad, |tilt| beyond which the vehicle has tipped over and stops */
  twp_ground_spec ground;
  twp_tyre_spec tyre;
  int n_actions;
  twp_action action[TWP_MAX_ACTIONS];
  int n_faults;
  twp_fault fault[TWP_MAX_FAULTS];
} twp_scenario;

/* Reads the scenario at path (following "extends" chains, at most 8 deep;
 * objects merge key by key, other values replace; a relative "chassis" or
 * "extends" is relative to the file naming it). When chassis_override is not
 * NULL it replaces the file's "chassis". Returns 0, or TWB_EIO / TWB_EPARSE /
 * TWB_EPHYS / TWB_EINVAL with err = "FILE: field 'a.b[2].c': problem". */
int twp_scenario_load(const char *path, const char *chassis_override, twp_scenario *out, char *err,
                      size_t errlen);

/* As twp_scenario_load, from the len bytes at text (a file's contents, not
 * necessarily NUL-terminated) taken as the file at path: messages name path,
 * and a relative "chassis" or "extends" is relative to its folder (an
 * "extends" still reads its base from the file system). */
int twp_scenario_parse(const char *text, size_t len, const char *path, const char *chassis_override,
                       twp_scenario *out, char *err, size_t errlen);

/* 1 when tyres of spec t make no lateral force from slip (FIALA with no
 * cornering stiffness): the machine slides sideways freely and its
 * articulation turns no path; 0 when they grip. */
int twp_tyre_slides(const twp_tyre_spec *t);

/* Name of a fault kind ("sensor_bias", ...) or of a sensor ("gyro", ...). */
const char *twp_fault_name(int kind);
const char *twp_sensor_name(int sensor);

#endif
