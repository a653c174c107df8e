/* twm_tilt: one-degree-of-freedom Lagrange tilting dynamics about a fixed
 * tilt axis (the generalised coordinate phi, positive tipping outward),
 * integrated with SUNDIALS CVODE or the Dormand-Prince pair (twm_rk; root
 * functions for tip-over, touchdown and peaks) or with the paper's
 * fixed-step iteration. Derivation: docs/model.md. */
#ifndef TWM_TILT_H
#define TWM_TILT_H

#include "twm_types.h"

#define TWM_TILT_MAXOUT 64    /* most trajectory samples a run keeps */
#define TWM_TILT_MAXBREAKS 16 /* most restart times in a config */

/* The time-dependent coefficients of the tilt Lagrangian at phi = 0, in the
 * tilt frame (the frame in which the axis is fixed):
 * T = 1/2 J phi_dot^2 + B phi_dot + T0(t), V = -m g_eff . (p + R_u(phi) r_c). */
typedef struct twm_tilt_coeffs {
  double J;        /* kg m^2, moment of inertia of all bodies about the axis */
  double B;        /* kg m^2/s, angular momentum about the axis of the prescribed joint motion */
  double mass;     /* kg, total */
  double r_c[3];   /* m, total CoM minus the axis point, untilted */
  double torque;   /* N m, extra generalised force about the axis (positive tipping outward) */
  double phi_touch;/* rad, tilt at which the lifted side meets the ground (0 for a rigid body;
                      moves with the lifted side's legs) */
  double accel[3]; /* m/s^2, acceleration of the moving tilt frame at the CoM (a turn's), tilt
                      frame: the effective gravity at t is the config's gravity minus it */
} twm_tilt_coeffs;

/* Fills *out for time t (s, from the start of the run). Returns 0 or a
 * negative TWB_E* code (the run stops with it). */
typedef int (*twm_tilt_coeffs_fn)(double t, void *user, twm_tilt_coeffs *out);

/* CVODE's Adams method; the paper's fixed step; Dormand-Prince 5(4) with
 * the same tolerances (twm_tilt_rk.c; the twin's prediction). */
enum { TWM_TILT_CVODE = 0, TWM_TILT_FIXED = 1, TWM_TILT_RK = 2 };

typedef struct twm_tilt_config {
  double axis[3];          /* 1, unit tilt axis u; phi is a right-hand rotation about it */
  double gravity[3];       /* m/s^2, effective gravity g - a (tilt frame), less each instant's
                              coefficient accel */
  twm_tilt_coeffs_fn coeffs; /* required */
  void *user;              /* passed to coeffs */
  double tyre_k;           /* N m/rad, tilt stiffness of the lifted side's tyres once
                              phi < phi_touch (0: no tyre model, the run stops at touchdown) */
  double tyre_c;           /* N m s/rad, tilt damping of those tyres (phi < phi_touch only) */
  int method;              /* TWM_TILT_CVODE (Adams, fixed-point), TWM_TILT_FIXED or TWM_TILT_RK */
  double dt_fixed;         /* s, step of the fixed-step iteration (default 0.1, the paper's) */
  double rtol;             /* 1, relative tolerance of CVODE or RK (default 1e-8) */
  double atol;             /* their absolute tolerance on phi (rad) and p_phi (kg m^2/s) (default 1e-10) */
  int stop_at_tip;         /* 1 (default): stop when the tip-over root fires */
  int n_breaks;            /* times (s, ascending) where the coefficients have kinks ... */
  double breaks[TWM_TILT_MAXBREAKS]; /* ... (joint limits): CVODE restarts there */
} twm_tilt_config;

typedef struct twm_tilt_sample {
  double t;        /* s */
  double phi;      /* rad */
  double phi_dot;  /* rad/s */
  double energy;   /* J, T + V of the tilt (exact invariant without joints, tyres, torque) */
} twm_tilt_sample;

typedef struct twm_tilt_result {
  int n;                                  /* samples kept */
  twm_tilt_sample sample[TWM_TILT_MAXOUT];/* at t = k * spacing, k = 0..n-1, up to t_end */
  double t_end;                           /* s, where the run stopped */
  double phi_end, phi_dot_end;            /* rad, rad/s at t_end */
  double peak_phi;                        /* rad, largest phi seen (internal steps and roots) */
  double t_peak;                          /* s */
  int tipped;                             /* 1 when the CoM crossed the axis's gravity plane */
  double t_tip;                           /* s, NaN when not tipped */
  int touched;                            /* 1 when phi came back down to phi_touch */
  double t_touch;                         /* s, NaN when not */
  long steps;                             /* solver steps taken */
  long rhs_evals;                         /* right-hand side evaluations */
} twm_tilt_result;

/* Opaque solver: CVODE memory, vectors and fixed-point iteration, reused
 * (CVodeReInit) across runs. One per caller context; not thread-safe. */
typedef struct twm_tilt_solver twm_tilt_solver;

/* Config with the defaults above (axis, gravity and coeffs to be set). */
twm_tilt_config twm_tilt_default_config(void);

/* Creates a solver; *out owned by the caller (twm_tilt_destroy). Returns 0,
 * TWB_EINVAL or TWB_ESOLVER / TWB_ENOMEM. */
int twm_tilt_create(twm_tilt_solver **out);
void twm_tilt_destroy(twm_tilt_solver *s);

/* Integrates from (phi0 rad, phi_dot0 rad/s) at t = 0 to horizon (s),
 * keeping samples every spacing = horizon / (nout - 1) (nout 2..64).
 * Stops early at tip-over (stop_at_tip) or at touchdown (tyre_k == 0, phi
 * decreasing through phi_touch; starting at or below it with phi_dot0 <= 0
 * touches at once).
 * Returns 0, TWB_EINVAL (bad config/arguments), TWB_EPHYS (J <= 0,
 * mass <= 0) or TWB_ESOLVER. */
int twm_tilt_run(twm_tilt_solver *s, const twm_tilt_config *cfg, double phi0, double phi_dot0,
                 double horizon, int nout, twm_tilt_result *out);

/* The gravity torque about the axis, -dV/dphi = m g_eff . (u x R_u(phi) r_c)
 * (N m, positive tipping outward). */
double twm_tilt_gravity_torque(const double u[3], const double g_eff[3], double mass,
                               const double r_c[3], double phi);

/* T + V (J) for coefficients k at (phi, phi_dot), with V measured from the
 * axis point: V = -m g_eff . R_u(phi) r_c. */
double twm_tilt_energy(const double u[3], const double g_eff[3], const twm_tilt_coeffs *k,
                       double phi, double phi_dot);

/* J = sum over bodies of u^T I_k u + m_k |u x (x_k - p)|^2 and
 * B = u . sum (m_k (x_k - p) x v_k + I_k w_k) for the bodies in b (all in
 * the tilt frame), with axis point p, unit axis u. Also fills mass and r_c;
 * torque and phi_touch are set to 0. */
void twm_tilt_coeffs_from_bodies(const twm_bodyset *b, const double p[3], const double u[3],
                                 twm_tilt_coeffs *out);

#endif
