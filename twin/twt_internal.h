/* twt_internal: what the files of the twin's engine share: the engine, its
 * vehicle table's entries and one state's estimate (twt_engine.c admits and
 * estimates, twt_predict.c predicts). */
#ifndef TWT_INTERNAL_H
#define TWT_INTERNAL_H

#include <stdint.h>

#include "tw_validate.h"
#include "twm_bounce.h"
#include "twm_margins.h"
#include "twm_mass.h"
#include "twm_support.h"
#include "twm_tilt.h"
#include "twt_engine.h"

/* What the engine remembers of one vehicle. */
typedef struct twt__vehicle {
  uint32_t id;
  int used;
  tw_val_clock clock;                /* times of its accepted samples, for the validator */
  int64_t heard_ns;                  /* ns, receiver's clock at its last sample or command; INT64_MIN: unknown */
  uint64_t last_seq;                 /* seq of the last accepted sample, 0 before */
  uint64_t rejected_after;           /* rejected samples since then with a higher seq (seen: no gap) */
  uint64_t est_seq;                  /* estimates published */
  uint32_t logged;                   /* bit r set: rejection reason r already logged */
  double leg_acc[TWM_NWHEELS];       /* rad/s^2, commanded leg accelerations in force */
  double steer_acc;                  /* rad/s^2, commanded steering acceleration in force */
  unsigned moving;                   /* bit k: leg k under a rate or acceleration command; bit 4: steering */
  double leg_rate[TWM_NWHEELS];      /* rad/s, leg rates of the last accepted sample */
  double gyro[3];                    /* rad/s, O axes: its body rate */
  double leg_rate_change[TWM_NWHEELS]; /* rad/s^2, (its leg rates - the sample's before) / change_dt */
  double gyro_change[3];             /* rad/s^2, O axes: the same of the body rate */
  double change_dt;                  /* s, the interval of those; 0: none (first sample, gap, restart) */
  double ground_Gl[3];               /* the ground's up normal in Gl when three or more wheels were last loaded */
  int last_loaded;                   /* wheels loaded in the last accepted sample */
  double ground4_Gl[3];              /* the ground's up normal when all four were last loaded, the machine still */
  double ground_h;                   /* m, O's height over the ground along its normal (tyres that slide) */
  int ground_h_ok;                   /* ground_h known: a wheel was loaded since the history began */
  struct {                           /* the last prediction, re-based while it holds */
    int valid;
    int64_t t_ns;                    /* state time it was made for */
    int from, to;                    /* wheels of its tilt edge */
    uint32_t n;                      /* trajectory samples */
    float angle[TWM_TILT_MAXOUT];    /* rad, absolute tilt about the edge */
    float rate[TWM_TILT_MAXOUT];     /* rad/s */
    double peak, t_peak;             /* rad, s */
    int tips;
    double t_tip;                    /* s, -1 when it does not tip */
    int over_barrier;                /* its estimate's over_barrier */
  } pred;
} twt__vehicle;

struct twt_engine {
  twm_chassis chassis;
  twt_config cfg;
  tw_val_limits limits;
  twm_tilt_solver *solver;
  twm_bounce_solver *bounce;         /* tyres that slide: made on first use */
  double mass;                       /* kg, whole machine */
  twt__vehicle *tab;                      /* open addressing, capacity a power of two */
  size_t cap, count;
  twt_counters c;
  uint64_t skipped;
  int64_t now_ns;                    /* ns, receiver's clock (twt_engine_evict); TW_VAL_NO_CLOCK before */
  int64_t next_scan_ns;              /* ns, when the table is next scanned for silent vehicles */
};

/* Everything estimated from one state, in the gravity-aligned frame Gl. */
typedef struct twt__estimate {
  twm_joints j;
  double dt;             /* s, since the vehicle's last accepted sample (0 for its first) */
  double leg_acc[4];     /* rad/s^2, measured leg swing accelerations at the sample (twt__rate_change) */
  double omega_dot[3];   /* rad/s^2, O axes: the front frame's angular acceleration at the sample (twt__rate_change) */
  double R[3][3];        /* O -> Gl */
  double p[4][3];        /* m, contacts */
  int in_contact[4];
  double load[4];        /* N */
  int loaded;            /* wheels in contact */
  twm_bodyset bodies;    /* in O, poses only (twm_mass_poses: velocities zero) */
  double com[3];         /* m, in Gl */
  double inertia[3][3];  /* kg m^2 about the CoM, Gl axes */
  twm_support sup;       /* support polygon of the loaded wheels (all four when only two are) */
  twm_margins mar;
  int edge;              /* critical edge of sup: the margins published */
  twm_support foot;      /* footprint: polygon of all four contacts */
  twm_margins foot_mar;  /* foot's margins (with four wheels loaded: sup's, mar) */
  int tip;               /* edge of foot the chassis would tip over: the axis published and predicted */
  int over_barrier;      /* 1: tip's dynamic energy margin under gravity alone is negative (energy to tip over) */
} twt__estimate;

/* Accelerations (n of them, units of now per s) at this sample's time from
 * its rates now, the last sample's (dt s before) and change, the difference
 * over the interval before that (change_dt s long; 0: none): second order,
 * first order without an interval before, zero when dt is not in (0, 0.1].
 * change takes this interval's difference. twt_engine.c says why. */
void twt__rate_change(const double *now, const double *last, double *change, int n, double dt, double change_dt,
                      double *acc);

/* The prediction stage for the accepted state s of vehicle v with its
 * estimate x: the tilt and rate about x's tip axis into out, and the
 * trajectory: none at rest, the last one re-based while it holds, else a new
 * prediction run. Returns 0 or a TWB_E* code (TWB_EINVAL: no tilt from the
 * attitude, TWB_EGEOM: no wheel off the edge, or the prediction's code). */
int twt__predict(twt_engine *e, twt__vehicle *v, const tiltwin_ChassisState *s, const twt__estimate *x,
                 tiltwin_TwinEstimate *out);

/* The time constant (s) over which the loaded wheels' deflections correct
 * O's height over the ground that its measured velocity carries: long
 * against a strike (a wheel on a hump, 0.1 s at 5 m/s, reads the hump's
 * top as ground; a wheel leaving the ground still reads a few kN for a few
 * samples), short against the drift of an integrated velocity. */
#define TWT_GROUND_TAU 0.5 /* s */

/* Tyres that slide (twt_bounce.c): O's height over the ground from the
 * loaded wheels' deflections, or carried through a flight by O's velocity,
 * pulled toward the wheels' over TWT_GROUND_TAU. */
void twt__track_ground(const twt_engine *e, twt__vehicle *v, const tiltwin_ChassisState *s, const twt__estimate *x);

/* The machine as a free body on its tyres from s (joints j0: rates held as
 * the rigid prediction holds them) about edge ed, into v's stored
 * prediction. Returns 0 or the solver's TWB_E* code. */
int twt__predict_bounce(twt_engine *e, twt__vehicle *v, const tiltwin_ChassisState *s, const twt__estimate *x,
                        const twm_edge *ed, const twm_joints *j0);

#endif
