/* twm_tilt_rk: the tilt's two-state system, y = (phi, p_phi), on the
 * Dormand-Prince pair (twm_rk): samples from its interpolant, the tip,
 * touchdown and peak roots cut its steps, and no step crosses a break. */
#include <math.h>

#include "twb_error.h"
#include "twm_rk.h"
#include "twm_tilt_internal.h"

#define RK_MAX_STEPS 100000 /* CVODE's limit for the same runs */

static double root_of(const twm_tilt_solver *s, const twm_tilt_coeffs *k, const double *y, int j)
{
  if (j == ROOT_TIP)
    return twm__tilt_lever(s->cfg, k, y[0]);
  if (j == ROOT_TOUCH)
    return twm__tilt_touch(s, k, y[0]);
  return (y[1] - k->B) / k->J; /* ROOT_PEAK: phi_dot */
}

static void roots_of(const twm_tilt_solver *s, const twm_tilt_coeffs *k, const double *y, double *g)
{
  for (int j = 0; j < NROOTS; j++)
    g[j] = root_of(s, k, y, j);
}

/* One root alone (locating its crossing): the peak's and touchdown's need
 * no rotation of the CoM. */
static int tilt_root(double t, const double *y, int j, double *gj, void *user)
{
  twm_tilt_solver *s = user;
  twm_tilt_coeffs k;
  int rc = twm__tilt_coeffs_at(s, s->cfg, t, &k);
  if (rc == TWB_OK)
    *gj = root_of(s, &k, y, j);
  return rc;
}

static int tilt_fn(double t, const double *y, double *f, double *g, void *user)
{
  twm_tilt_solver *s = user;
  twm_tilt_coeffs k;
  int rc;
  if (f) {
    s->nrhs++;
    rc = twm__tilt_derivs(s, s->cfg, t, y[0], y[1], &f[0], &f[1], &k);
  } else {
    rc = twm__tilt_coeffs_at(s, s->cfg, t, &k);
  }
  if (rc == TWB_OK && g)
    roots_of(s, &k, y, g);
  return rc;
}

/* Samples due up to the step's end from its interpolant (a sample needs
 * the rate, not the roots). */
static int samples_to(twm_tilt_solver *s, twm__tilt_run *rs, const twm_rk *r)
{
  twm_tilt_coeffs k;
  while (twm__tilt_next_sample(rs) <= r->t * (1.0 + 1e-12)) {
    double ts = fmin(twm__tilt_next_sample(rs), r->t), y[2];
    twm_rk_dense(r, ts, y);
    int rc = twm__tilt_coeffs_at(s, s->cfg, ts, &k);
    if (rc != TWB_OK)
      return rc;
    twm__tilt_note_sample(rs, ts, y[0], (y[1] - k.B) / k.J, &k);
  }
  return TWB_OK;
}

int twm__tilt_rk_run(twm_tilt_solver *s, twm__tilt_run *rs, double phi0, double p0, double J0)
{
  const twm_tilt_config *cfg = rs->cfg;
  twm_tilt_result *o = rs->out;
  /* tip: lever falls through 0; touch: phi crosses phi_touch either way;
   * peak: phi_dot falls through 0. p_phi = J phi_dot: the same rate accuracy */
  twm_rk_problem p = {.n = 2, .nroots = NROOTS, .dir = {-1, 0, -1}, .fn = tilt_fn, .root = tilt_root, .user = s,
                      .rtol = cfg->rtol, .atol = {cfg->atol, cfg->atol * J0}, .hmax = rs->horizon / 8.0,
                      .max_steps = RK_MAX_STEPS};
  double y0[2] = {phi0, p0}, t_stop = twm__tilt_next_break(rs, 0.0);
  int stop = 0, fired[NROOTS];
  twm_rk r = {0}; /* steps read even when the start fails */
  int rc = twm_rk_start(&r, &p, 0.0, y0);
  while (rc == TWB_OK && !stop && r.t < rs->horizon) {
    if ((rc = twm_rk_step(&r, t_stop, fired)) != TWB_OK || (rc = samples_to(s, rs, &r)) != TWB_OK)
      break;
    twm__tilt_note_peak(o, r.t, r.y[0]);
    /* the tyre's kink at touchdown needs nothing more: the step ended there,
     * and a one-step method keeps no history */
    twm__tilt_note_events(rs, r.t, fired[ROOT_TIP], fired[ROOT_TOUCH] && r.g[ROOT_TOUCH] <= 0.0, &stop);
    if (r.t == t_stop)
      t_stop = twm__tilt_next_break(rs, r.t); /* no step crosses a kink of the coefficients */
    o->t_end = r.t;
    o->phi_end = r.y[0];
    o->phi_dot_end = r.g[ROOT_PEAK];
  }
  o->steps = r.steps;
  return rc;
}
