/* twm_tilt_internal: what twm_tilt.c's integrators share with the explicit
 * Runge-Kutta one in twm_tilt_rk.c (not part of the model's interface). */
#ifndef TWM_TILT_INTERNAL_H
#define TWM_TILT_INTERNAL_H

#include <nvector/nvector_serial.h>

#include "twm_sunops.h"
#include "twm_tilt.h"

enum { ROOT_TIP = 0, ROOT_TOUCH = 1, ROOT_PEAK = 2, NROOTS = 3 };

struct twm_tilt_solver {
  twm__cv cv;                 /* y = (phi, p_phi) */
  N_Vector yout;              /* the state CVode returns at each step (one for every run) */
  const twm_tilt_config *cfg; /* of the current run */
  int err;                    /* first TWB_E* error from the coefficients */
  long nrhs;
  long steps_done;            /* steps of the run before its last restart */
  double touch_cap;           /* rad: touchdown no higher than this (see twm__tilt_touch) */
};

/* One run's output bookkeeping. */
typedef struct twm__tilt_run {
  const twm_tilt_config *cfg;
  twm_tilt_result *out;
  double spacing, horizon; /* s */
  int nout;
} twm__tilt_run;

/* Coefficients at t (s), checked; records the first error in s->err (s may
 * be NULL). Returns 0 or a TWB_E* code. */
int twm__tilt_coeffs_at(twm_tilt_solver *s, const twm_tilt_config *cfg, double t, twm_tilt_coeffs *k);

/* phi_dot (rad/s) and p_phi_dot (N m) at (t s, phi rad, p kg m^2/s), with
 * the coefficients there in *k; returns 0 or a TWB_E* code. */
int twm__tilt_derivs(twm_tilt_solver *s, const twm_tilt_config *cfg, double t, double phi, double p,
                     double *phi_dot, double *p_dot, twm_tilt_coeffs *k);

/* The root functions: rad above touchdown; m of gravity's lever about the
 * axis (> 0 while it pulls back). */
double twm__tilt_touch(const twm_tilt_solver *s, const twm_tilt_coeffs *k, double phi);
double twm__tilt_lever(const twm_tilt_config *cfg, const twm_tilt_coeffs *k, double phi);

/* Keeps the trajectory sample at t, its energy from k, the coefficients at
 * t (NULL: evaluated here; unknown, the energy is NaN); the next one's time
 * (INFINITY when all are kept); the peak seen so far; the first coefficient
 * break after t (the horizon when none is left). */
void twm__tilt_note_sample(twm__tilt_run *rs, double t, double phi, double phi_dot, const twm_tilt_coeffs *k);
double twm__tilt_next_sample(const twm__tilt_run *rs);
void twm__tilt_note_peak(twm_tilt_result *o, double t, double phi);
/* The run's first tip-over and first touchdown (phi falling through
 * phi_touch) at t (s); *stop set when the config ends the run there. */
void twm__tilt_note_events(twm__tilt_run *rs, double t, int tipped, int touched_down, int *stop);
double twm__tilt_next_break(const twm__tilt_run *rs, double t);

/* Integrates rs from (phi0, p0) at t = 0 by Dormand-Prince 5(4)
 * (twm_tilt_rk.c); atol on p_phi is the config's times J0 (kg m^2).
 * Returns 0 or a TWB_E* code. */
int twm__tilt_rk_run(twm_tilt_solver *s, twm__tilt_run *rs, double phi0, double p0, double J0);

#endif
