/* twm_tilt: Lagrange tilting dynamics in momentum form, y = (phi, p_phi),
 * integrated by CVODE (Adams-Moulton with fixed-point iteration, roots for
 * tip-over, touchdown and tilt peaks), by the Dormand-Prince pair
 * (twm_tilt_rk.c, the same roots) or by the paper's fixed-step iteration
 * (semi-implicit Euler). Derivation: docs/model.md. */
#include "twm_tilt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>

#include "twb_math.h"
#include "twm_sunops.h"
#include "twm_tilt_internal.h"

twm_tilt_config twm_tilt_default_config(void)
{
  twm_tilt_config c;
  memset(&c, 0, sizeof c);
  c.method = TWM_TILT_CVODE;
  c.dt_fixed = 0.1;
  c.rtol = 1e-8;
  c.atol = 1e-10;
  c.stop_at_tip = 1;
  return c;
}

double twm_tilt_gravity_torque(const double u[3], const double g_eff[3], double mass,
                               const double r_c[3], double phi)
{
  double r[3], uxr[3];
  twb_rotate(u, phi, r_c, r);
  twb_cross(u, r, uxr);
  return mass * twb_dot(g_eff, uxr);
}

double twm_tilt_energy(const double u[3], const double g_eff[3], const twm_tilt_coeffs *k,
                       double phi, double phi_dot)
{
  double r[3];
  twb_rotate(u, phi, k->r_c, r);
  return 0.5 * k->J * phi_dot * phi_dot - k->mass * twb_dot(g_eff, r);
}

void twm_tilt_coeffs_from_bodies(const twm_bodyset *b, const double p[3], const double u[3],
                                 twm_tilt_coeffs *out)
{
  memset(out, 0, sizeof *out);
  for (int k = 0; k < b->n; k++) {
    const twm_body_state *s = &b->body[k];
    double r[3], uxr[3], Iu[3], Iw[3], rxv[3];
    twb_sub(s->com, p, r);
    twb_cross(u, r, uxr);
    twb_mv(s->inertia, u, Iu);
    twb_mv(s->inertia, s->omega, Iw);
    twb_cross(r, s->vel, rxv);
    out->J += twb_dot(u, Iu) + s->mass * twb_dot(uxr, uxr);
    out->B += twb_dot(u, Iw) + s->mass * twb_dot(u, rxv);
    out->mass += s->mass;
    twb_axpy(out->r_c, s->mass, r, out->r_c);
  }
  if (out->mass > 0.0)
    for (int i = 0; i < 3; i++)
      out->r_c[i] /= out->mass;
}

/* Coefficients at t, checked; records the first error in s->err. */
int twm__tilt_coeffs_at(twm_tilt_solver *s, const twm_tilt_config *cfg, double t, twm_tilt_coeffs *k)
{
  memset(k, 0, sizeof *k); /* a coefficient function may leave the ones it has no use for */
  int rc = cfg->coeffs(t, cfg->user, k);
  if (rc == TWB_OK && (!(k->J > 0.0) || !(k->mass > 0.0)))
    rc = TWB_EPHYS;
  if (rc == TWB_OK && (!isfinite(k->B) || !isfinite(k->torque) || !isfinite(k->phi_touch) ||
                       !twb_finite3(k->r_c) || !twb_finite3(k->accel)))
    rc = TWB_EINVAL;
  if (rc != TWB_OK && s && s->err == TWB_OK)
    s->err = rc;
  return rc;
}

/* The effective gravity at the instant of k: the config's, less the
 * moving frame's acceleration there. */
static void g_eff_at(const twm_tilt_config *cfg, const twm_tilt_coeffs *k, double g[3])
{
  twb_sub(cfg->gravity, k->accel, g);
}

/* Tyre reaction on the lifted side once it is pressed into the ground. */
static double tyre_torque(const twm_tilt_config *cfg, const twm_tilt_coeffs *k, double phi,
                          double phi_dot)
{
  double pen = phi - k->phi_touch;
  return pen < 0.0 ? -cfg->tyre_k * pen - cfg->tyre_c * phi_dot : 0.0;
}

/* phi_dot and p_phi_dot at (t, phi, p); returns 0 or a TWB_E* code. */
int twm__tilt_derivs(twm_tilt_solver *s, const twm_tilt_config *cfg, double t, double phi, double p,
                  double *phi_dot, double *p_dot, twm_tilt_coeffs *k)
{
  double g[3];
  int rc = twm__tilt_coeffs_at(s, cfg, t, k);
  if (rc != TWB_OK)
    return rc;
  g_eff_at(cfg, k, g);
  *phi_dot = (p - k->B) / k->J;
  *p_dot = twm_tilt_gravity_torque(cfg->axis, g, k->mass, k->r_c, phi) + k->torque +
           tyre_torque(cfg, k, phi, *phi_dot);
  return TWB_OK;
}

/* Distance (rad) above touchdown. On rigid ground a run that starts at or
 * below the lifted side's touchdown angle starts with that side on the
 * ground (uneven ground, or a fourth wheel below the stance plane): it lands
 * again where it started, so touchdown is capped at phi0 (touch_cap). */
double twm__tilt_touch(const twm_tilt_solver *s, const twm_tilt_coeffs *k, double phi)
{
  return phi - fmin(k->phi_touch, s->touch_cap);
}

/* Signed lever (m) of gravity about the axis: > 0 while it pulls back. */
double twm__tilt_lever(const twm_tilt_config *cfg, const twm_tilt_coeffs *k, double phi)
{
  double g[3];
  g_eff_at(cfg, k, g);
  return -twm_tilt_gravity_torque(cfg->axis, g, 1.0, k->r_c, phi) / twb_norm(g);
}

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
  twm_tilt_solver *s = user;
  sunrealtype *yv = NV_DATA_S(y), *dv = NV_DATA_S(ydot); /* serial, cloned from s->cv.y: no dispatch */
  double fd, pd;
  twm_tilt_coeffs k;
  s->nrhs++;
  if (twm__tilt_derivs(s, s->cfg, t, yv[0], yv[1], &fd, &pd, &k) != TWB_OK)
    return -1;
  dv[0] = fd;
  dv[1] = pd;
  return 0;
}

static int cv_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *user)
{
  twm_tilt_solver *s = user;
  sunrealtype *yv = NV_DATA_S(y);
  twm_tilt_coeffs k;
  if (twm__tilt_coeffs_at(s, s->cfg, t, &k) != TWB_OK)
    return -1;
  g[ROOT_TIP] = twm__tilt_lever(s->cfg, &k, yv[0]);
  g[ROOT_TOUCH] = twm__tilt_touch(s, &k, yv[0]);
  g[ROOT_PEAK] = (yv[1] - k.B) / k.J;
  return 0;
}

int twm_tilt_create(twm_tilt_solver **out)
{
  if (!out)
    return TWB_EINVAL;
  twm_tilt_solver *s = calloc(1, sizeof *s);
  if (!s)
    return TWB_ENOMEM;
  /* Non-stiff (two states; the stiffest term, a tyre spring under the
   * lifted side, rings over tenths of a second against steps of ms): the
   * fixed-point iteration of twm__cv (Newton with the dense solver cost 12 %
   * more per prediction, same tolerances). */
  if (twm__cv_create(&s->cv, 2) != TWB_OK)
    goto fail_free;
  if ((s->yout = N_VClone(s->cv.y)) == NULL)
    goto fail_cv;
  *out = s;
  return TWB_OK;
fail_cv:
  twm__cv_destroy(&s->cv);
fail_free:
  free(s);
  return TWB_ESOLVER;
}

void twm_tilt_destroy(twm_tilt_solver *s)
{
  if (!s)
    return;
  N_VDestroy(s->yout);
  twm__cv_destroy(&s->cv);
  free(s);
}

/* ---- run bookkeeping shared by every method ---- */

void twm__tilt_note_sample(twm__tilt_run *rs, double t, double phi, double phi_dot, const twm_tilt_coeffs *k)
{
  twm_tilt_result *o = rs->out;
  twm_tilt_coeffs kt;
  twm_tilt_sample *sm = &o->sample[o->n++];
  sm->t = t;
  sm->phi = phi;
  sm->phi_dot = phi_dot;
  sm->energy = NAN;
  if (k == NULL && twm__tilt_coeffs_at(NULL, rs->cfg, t, &kt) == TWB_OK)
    k = &kt;
  if (k != NULL) {
    double g[3];
    g_eff_at(rs->cfg, k, g);
    sm->energy = twm_tilt_energy(rs->cfg->axis, g, k, phi, phi_dot);
  }
}

void twm__tilt_note_events(twm__tilt_run *rs, double t, int tipped, int touched_down, int *stop)
{
  twm_tilt_result *o = rs->out;
  if (tipped && !o->tipped) {
    o->tipped = 1;
    o->t_tip = t;
    *stop = *stop || rs->cfg->stop_at_tip;
  }
  if (touched_down && !o->touched) {
    o->touched = 1;
    o->t_touch = t;
    *stop = *stop || rs->cfg->tyre_k == 0.0;
  }
}

double twm__tilt_next_sample(const twm__tilt_run *rs)
{
  return rs->out->n < rs->nout ? rs->out->n * rs->spacing : INFINITY;
}

void twm__tilt_note_peak(twm_tilt_result *o, double t, double phi)
{
  if (phi > o->peak_phi) {
    o->peak_phi = phi;
    o->t_peak = t;
  }
}

static int config_ok(const twm_tilt_config *cfg, double phi0, double phi_dot0, double horizon,
                     int nout)
{
  if (!cfg || !cfg->coeffs || nout < 2 || nout > TWM_TILT_MAXOUT || !(horizon > 0.0) ||
      !isfinite(horizon) || !isfinite(phi0) || !isfinite(phi_dot0))
    return 0;
  if (!twb_finite3(cfg->axis) || fabs(twb_norm(cfg->axis) - 1.0) > 1e-9 ||
      !twb_finite3(cfg->gravity) || !(twb_norm(cfg->gravity) > 0.0))
    return 0;
  if (!(cfg->tyre_k >= 0.0) || !(cfg->tyre_c >= 0.0) || !isfinite(cfg->tyre_k) ||
      !isfinite(cfg->tyre_c))
    return 0;
  if (cfg->n_breaks < 0 || cfg->n_breaks > TWM_TILT_MAXBREAKS)
    return 0;
  for (int i = 0; i < cfg->n_breaks; i++)
    if (!isfinite(cfg->breaks[i]) || (i > 0 && cfg->breaks[i] < cfg->breaks[i - 1]))
      return 0;
  if (cfg->method == TWM_TILT_FIXED)
    return cfg->dt_fixed > 0.0 && isfinite(cfg->dt_fixed);
  return (cfg->method == TWM_TILT_CVODE || cfg->method == TWM_TILT_RK) && cfg->rtol > 0.0 && cfg->atol > 0.0;
}

/* ---- CVODE ---- */

static int cv_setup(twm_tilt_solver *s, const twm_tilt_config *cfg, double phi0, double p0,
                    double J0, double t_stop)
{
  sunrealtype *y = N_VGetArrayPointer(s->cv.y), *at = N_VGetArrayPointer(s->cv.abstol);
  /* tip: lever falls through 0; touch: phi crosses phi_touch either way; peak: max */
  int dirs[NROOTS] = {-1, 0, -1};
  int rc;
  y[0] = phi0;
  y[1] = p0;
  at[0] = cfg->atol;
  at[1] = cfg->atol * J0; /* p_phi = J phi_dot: same angular-rate accuracy */
  if (twm__cv_start(&s->cv, cv_rhs, cv_roots, NROOTS, 100000, s, 0.0) != TWB_OK)
    return TWB_ESOLVER;
  rc = CVodeSVtolerances(s->cv.mem, cfg->rtol, s->cv.abstol);
  rc = rc ? rc : CVodeSetRootDirection(s->cv.mem, dirs);
  rc = rc ? rc : CVodeSetStopTime(s->cv.mem, t_stop);
  return rc ? TWB_ESOLVER : TWB_OK;
}

/* Samples due up to t from CVODE's interpolant. */
static int cv_samples(twm_tilt_solver *s, twm__tilt_run *rs, double t)
{
  twm_tilt_coeffs k;
  while (twm__tilt_next_sample(rs) <= t * (1.0 + 1e-12)) {
    double ts = fmin(twm__tilt_next_sample(rs), t);
    if (CVodeGetDky(s->cv.mem, ts, 0, s->cv.y) != CV_SUCCESS)
      return TWB_ESOLVER;
    sunrealtype *y = NV_DATA_S(s->cv.y);
    if (twm__tilt_coeffs_at(s, rs->cfg, ts, &k) != TWB_OK)
      return s->err;
    twm__tilt_note_sample(rs, ts, y[0], (y[1] - k.B) / k.J, &k);
  }
  return TWB_OK;
}

/* The first break time after t (the horizon when none is left). */
double twm__tilt_next_break(const twm__tilt_run *rs, double t)
{
  for (int i = 0; i < rs->cfg->n_breaks; i++)
    if (rs->cfg->breaks[i] > t * (1.0 + 1e-12) + 1e-12 && rs->cfg->breaks[i] < rs->horizon)
      return rs->cfg->breaks[i];
  return rs->horizon;
}

/* Restarts the integrator at (t, y) after a kink in the right-hand side;
 * returns 0 or TWB_ESOLVER. */
static int cv_restart(twm_tilt_solver *s, double t, const double *y, double t_stop)
{
  sunrealtype *v = N_VGetArrayPointer(s->cv.y);
  long ns = 0;
  CVodeGetNumSteps(s->cv.mem, &ns);
  s->steps_done += ns;
  v[0] = y[0];
  v[1] = y[1];
  if (CVodeReInit(s->cv.mem, t, s->cv.y) != CV_SUCCESS || CVodeSetStopTime(s->cv.mem, t_stop) != CV_SUCCESS)
    return TWB_ESOLVER;
  return TWB_OK;
}

/* Handles a root return at t; sets *stop when the run ends there.
 * Returns 0 or TWB_ESOLVER. */
static int cv_root_event(twm_tilt_solver *s, twm__tilt_run *rs, double t, const double *y, int *stop)
{
  int found[NROOTS];
  twm_tilt_result *o = rs->out;
  if (CVodeGetRootInfo(s->cv.mem, found) != CV_SUCCESS)
    return TWB_ESOLVER;
  if (found[ROOT_PEAK])
    twm__tilt_note_peak(o, t, y[0]);
  twm__tilt_note_events(rs, t, found[ROOT_TIP], found[ROOT_TOUCH] < 0, stop);
  if (found[ROOT_TOUCH] && !*stop)
    return cv_restart(s, t, y, twm__tilt_next_break(rs, t)); /* the tyre's force law has a kink there */
  return TWB_OK;
}

/* phi_dot from the momentum p at t (NaN when the coefficients fail). */
static double phi_dot_of(twm_tilt_solver *s, const twm_tilt_config *cfg, double t, double p)
{
  twm_tilt_coeffs k;
  return twm__tilt_coeffs_at(s, cfg, t, &k) == TWB_OK ? (p - k.B) / k.J : NAN;
}

static int cv_run(twm_tilt_solver *s, twm__tilt_run *rs, double phi0, double p0, double J0)
{
  twm_tilt_result *o = rs->out;
  int rc = cv_setup(s, rs->cfg, phi0, p0, J0, twm__tilt_next_break(rs, 0.0)), stop = 0;
  if (rc == TWB_OK && CVodeSetMaxStep(s->cv.mem, rs->horizon / 8.0) != CV_SUCCESS)
    rc = TWB_ESOLVER; /* no step may hide a pair of roots or many samples */
  N_Vector yv = s->yout;
  if (rc != TWB_OK)
    return rc;
  double t = 0.0;
  while (!stop && t < rs->horizon) {
    int flag = CVode(s->cv.mem, rs->horizon, yv, &t, CV_ONE_STEP);
    if (flag < 0) {
      rc = s->err != TWB_OK ? s->err : TWB_ESOLVER;
      break;
    }
    sunrealtype *y = NV_DATA_S(yv);
    twm__tilt_note_peak(o, t, y[0]);
    if ((rc = cv_samples(s, rs, t)) != TWB_OK)
      break;
    if (flag == CV_ROOT_RETURN)
      rc = cv_root_event(s, rs, t, y, &stop);
    if (rc == TWB_OK && flag == CV_TSTOP_RETURN && !stop && t < rs->horizon)
      rc = cv_restart(s, t, y, twm__tilt_next_break(rs, t)); /* a kink in the coefficients */
    if (rc != TWB_OK)
      break;
    o->t_end = t;
    o->phi_end = y[0];
    o->phi_dot_end = phi_dot_of(s, rs->cfg, t, y[1]);
  }
  long ns = 0;
  CVodeGetNumSteps(s->cv.mem, &ns);
  o->steps = s->steps_done + ns;
  return rc;
}

/* ---- fixed step (the paper's iteration) ---- */

typedef struct fx_point {
  double t, phi, phi_dot, lever, touch; /* touch: phi - phi_touch */
} fx_point;

static int fx_point_at(twm_tilt_solver *s, const twm_tilt_config *cfg, double t, double phi,
                       double p, fx_point *pt)
{
  twm_tilt_coeffs k;
  if (twm__tilt_coeffs_at(s, cfg, t, &k) != TWB_OK)
    return s->err;
  pt->t = t;
  pt->phi = phi;
  pt->phi_dot = (p - k.B) / k.J;
  pt->lever = twm__tilt_lever(cfg, &k, phi);
  pt->touch = twm__tilt_touch(s, &k, phi);
  return TWB_OK;
}

/* Linear interpolation of samples and events between two step ends. */
static void fx_between(twm__tilt_run *rs, const fx_point *a, const fx_point *b, int *stop)
{
  twm_tilt_result *o = rs->out;
  double t_stop = b->t;
  if (a->lever > 0.0 && b->lever <= 0.0 && !o->tipped) {
    o->tipped = 1;
    o->t_tip = a->t + (b->t - a->t) * a->lever / (a->lever - b->lever);
    if (rs->cfg->stop_at_tip)
      t_stop = fmin(t_stop, o->t_tip);
  }
  if (a->touch > 0.0 && b->touch <= 0.0 && !o->touched) {
    o->touched = 1;
    o->t_touch = a->t + (b->t - a->t) * a->touch / (a->touch - b->touch);
    if (rs->cfg->tyre_k == 0.0)
      t_stop = fmin(t_stop, o->t_touch);
  }
  *stop = t_stop < b->t || (o->tipped && rs->cfg->stop_at_tip) ||
          (o->touched && rs->cfg->tyre_k == 0.0);
  for (double ts = twm__tilt_next_sample(rs); ts <= t_stop * (1.0 + 1e-12); ts = twm__tilt_next_sample(rs)) {
    double w = (ts - a->t) / (b->t - a->t);
    twm__tilt_note_sample(rs, ts, a->phi + w * (b->phi - a->phi), a->phi_dot + w * (b->phi_dot - a->phi_dot), NULL);
  }
  double w = (t_stop - a->t) / (b->t - a->t);
  o->t_end = t_stop;
  o->phi_end = a->phi + w * (b->phi - a->phi);
  o->phi_dot_end = a->phi_dot + w * (b->phi_dot - a->phi_dot);
  twm__tilt_note_peak(o, o->t_end, o->phi_end);
}

static int fx_run(twm_tilt_solver *s, twm__tilt_run *rs, double phi0, double p0)
{
  const twm_tilt_config *cfg = rs->cfg;
  double phi = phi0, p = p0, fd, pd;
  fx_point a = {0}, b = {0};
  twm_tilt_coeffs k;
  int rc = fx_point_at(s, cfg, 0.0, phi, p, &a), stop = 0;
  for (long n = 0; rc == TWB_OK && !stop && a.t < rs->horizon * (1.0 - 1e-12); n++) {
    double t1 = fmin((double)(n + 1) * cfg->dt_fixed, rs->horizon), h = t1 - a.t;
    if ((rc = twm__tilt_derivs(s, cfg, a.t, phi, p, &fd, &pd, &k)) != TWB_OK)
      break;
    s->nrhs++;
    p += h * pd; /* semi-implicit Euler: momentum first, then the angle */
    if ((rc = twm__tilt_coeffs_at(s, cfg, t1, &k)) != TWB_OK)
      break;
    phi += h * (p - k.B) / k.J;
    if ((rc = fx_point_at(s, cfg, t1, phi, p, &b)) != TWB_OK)
      break;
    fx_between(rs, &a, &b, &stop);
    rs->out->steps++;
    a = b;
  }
  return rc;
}

/* Starting on the ground moving down: the lifted side is already down. */
static int touches_at_start(const twm_tilt_config *cfg, const twm_tilt_coeffs *k, double phi0,
                            double phi_dot0)
{
  return cfg->tyre_k == 0.0 && phi0 <= k->phi_touch && phi_dot0 <= 0.0;
}

int twm_tilt_run(twm_tilt_solver *s, const twm_tilt_config *cfg, double phi0, double phi_dot0,
                 double horizon, int nout, twm_tilt_result *out)
{
  if (!s || !out || !config_ok(cfg, phi0, phi_dot0, horizon, nout))
    return TWB_EINVAL;
  twm_tilt_coeffs k0;
  memset(out, 0, sizeof *out);
  out->t_tip = out->t_touch = NAN;
  s->cfg = cfg;
  s->err = TWB_OK;
  s->nrhs = 0;
  s->steps_done = 0;
  int rc = twm__tilt_coeffs_at(s, cfg, 0.0, &k0);
  if (rc != TWB_OK)
    return rc;
  twm__tilt_run rs = {cfg, out, horizon / (nout - 1), horizon, nout};
  out->peak_phi = phi0;
  out->phi_end = phi0;
  out->phi_dot_end = phi_dot0;
  twm__tilt_note_sample(&rs, 0.0, phi0, phi_dot0, &k0);
  if (twm__tilt_lever(cfg, &k0, phi0) <= 0.0) {
    out->tipped = 1;
    out->t_tip = 0.0;
    if (cfg->stop_at_tip)
      return TWB_OK;
  }
  s->touch_cap = (cfg->tyre_k == 0.0 && phi0 < k0.phi_touch) ? phi0 : INFINITY;
  if (touches_at_start(cfg, &k0, phi0, phi_dot0)) {
    out->touched = 1;
    out->t_touch = 0.0;
    return TWB_OK;
  }
  double p0 = k0.J * phi_dot0 + k0.B;
  if (cfg->method == TWM_TILT_FIXED)
    rc = fx_run(s, &rs, phi0, p0);
  else if (cfg->method == TWM_TILT_RK)
    rc = twm__tilt_rk_run(s, &rs, phi0, p0, k0.J);
  else
    rc = cv_run(s, &rs, phi0, p0, k0.J);
  out->rhs_evals = s->nrhs;
  s->cfg = NULL;
  return rc;
}
