/* twm_tilt_rk: the tilt's two-state system, y = (phi, p_phi), by Dormand
 * and Prince's explicit Runge-Kutta 5(4) pair (first same as last, Hairer's
 * continuous extension of order 4, step-size control on the embedded error)
 * with the tip, touchdown and peak roots located on that interpolant. Why
 * by hand: on two states CVODE is mostly its own bookkeeping (Debian's
 * build is unoptimised, docs/twin.md), and a one-step method needs no
 * history: at a kink (a coefficient break, touchdown) it steps to the
 * kink and on, where CVODE restarts.
 * Coefficients: Hairer, Norsett and Wanner, Solving ODEs I, II.5 (dopri5). */
#include <float.h>
#include <math.h>
#include <string.h>

#include "twb_error.h"
#include "twm_tilt_internal.h"

#define RK_SAFETY 0.9
#define RK_FAC_MIN 0.2
#define RK_FAC_MAX 10.0
#define RK_MAX_STEPS 100000 /* CVODE's limit for the same runs */
#define ROOT_ITERS 60

enum { NS = 7 }; /* stages */

static const double C[NS] = {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
static const double A[NS][NS - 1] = {
    {0},
    {1.0 / 5.0},
    {3.0 / 40.0, 9.0 / 40.0},
    {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
    {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
    {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0},
    {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0}};
/* the fifth-order solution minus the embedded fourth-order one */
static const double E[NS] = {71.0 / 57600.0,    0.0,          -71.0 / 16695.0, 71.0 / 1920.0,
                             -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};
/* the continuous extension's last coefficient row */
static const double D[NS] = {-12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0,
                             -10690763975.0 / 1880347072.0,  701980252875.0 / 199316789632.0,
                             -1453857185.0 / 822651844.0,    69997945.0 / 29380423.0};

/* A point of the run: time (s), state, its derivative and the three root
 * functions there (g[ROOT_PEAK] is phi_dot). */
typedef struct rk_pt {
  double t, y[2], f[2], g[NROOTS];
} rk_pt;

static void roots_of(const twm_tilt_solver *s, const twm_tilt_config *cfg, const twm_tilt_coeffs *k,
                     const double y[2], double g[NROOTS])
{
  g[ROOT_TIP] = twm__tilt_lever(cfg, k, y[0]);
  g[ROOT_TOUCH] = twm__tilt_touch(s, k, y[0]);
  g[ROOT_PEAK] = (y[1] - k->B) / k->J;
}

/* f = y' at (t, y); with g, the roots there too. */
static int eval(twm_tilt_solver *s, double t, const double y[2], double f[2], double *g)
{
  twm_tilt_coeffs k;
  s->nrhs++;
  int rc = twm__tilt_derivs(s, s->cfg, t, y[0], y[1], &f[0], &f[1], &k);
  if (rc == TWB_OK && g)
    roots_of(s, s->cfg, &k, y, g);
  return rc;
}

/* The roots (g) at (t, y) alone. */
static int roots_at(twm_tilt_solver *s, double t, const double y[2], double g[NROOTS])
{
  twm_tilt_coeffs k;
  int rc = twm__tilt_coeffs_at(s, s->cfg, t, &k);
  if (rc == TWB_OK)
    roots_of(s, s->cfg, &k, y, g);
  return rc;
}

/* One step of h from a: b (its f and g included), the stages k, the
 * embedded error estimate e. */
static int try_step(twm_tilt_solver *s, const rk_pt *a, double h, rk_pt *b, double k[NS][2], double e[2])
{
  memcpy(k[0], a->f, sizeof k[0]);
  for (int i = 1; i < NS; i++) {
    double y[2];
    for (int c = 0; c < 2; c++) {
      double sum = 0.0;
      for (int j = 0; j < i; j++)
        sum += A[i][j] * k[j][c];
      y[c] = a->y[c] + h * sum;
    }
    if (i == NS - 1)
      memcpy(b->y, y, sizeof b->y);
    int rc = eval(s, a->t + C[i] * h, y, k[i], i == NS - 1 ? b->g : NULL);
    if (rc != TWB_OK)
      return rc;
  }
  b->t = a->t + h;
  memcpy(b->f, k[NS - 1], sizeof b->f);
  for (int c = 0; c < 2; c++) {
    double sum = 0.0;
    for (int j = 0; j < NS; j++)
      sum += E[j] * k[j][c];
    e[c] = h * sum;
  }
  return TWB_OK;
}

/* RMS of the error over the tolerances (<= 1: accepted). */
static double err_norm(const double e[2], const rk_pt *a, const rk_pt *b, const double atol[2], double rtol)
{
  double sum = 0.0;
  for (int c = 0; c < 2; c++) {
    double sc = atol[c] + rtol * fmax(fabs(a->y[c]), fabs(b->y[c]));
    sum += (e[c] / sc) * (e[c] / sc);
  }
  return sqrt(sum / 2.0);
}

/* The interpolant over a step of h from a to b with stages k. */
typedef struct dense {
  double t0, h, r[5][2];
} dense;

static void dense_set(dense *d, const rk_pt *a, const rk_pt *b, double h, double k[NS][2])
{
  d->t0 = a->t;
  d->h = h;
  for (int c = 0; c < 2; c++) {
    double dy = b->y[c] - a->y[c], bs = h * k[0][c] - dy, sum = 0.0;
    for (int j = 0; j < NS; j++)
      sum += D[j] * k[j][c];
    d->r[0][c] = a->y[c];
    d->r[1][c] = dy;
    d->r[2][c] = bs;
    d->r[3][c] = dy - h * k[NS - 1][c] - bs;
    d->r[4][c] = h * sum;
  }
}

static void dense_at(const dense *d, double t, double y[2])
{
  double th = (t - d->t0) / d->h, th1 = 1.0 - th;
  for (int c = 0; c < 2; c++)
    y[c] = d->r[0][c] + th * (d->r[1][c] + th1 * (d->r[2][c] + th * (d->r[3][c] + th1 * d->r[4][c])));
}

/* Root j passes from ga to gb: the tip and peak roots only falling through
 * zero, touchdown either way (as the CVODE run's root directions). */
static int crosses(int j, double ga, double gb)
{
  if (j == ROOT_TOUCH && ga < 0.0)
    return gb >= 0.0;
  return ga > 0.0 && gb <= 0.0;
}

/* The time of root j's crossing between a and b (Illinois on the
 * interpolant): the end of the last bracket, where it has crossed. */
static int locate(twm_tilt_solver *s, const dense *d, const rk_pt *a, const rk_pt *b, int j, double *t_root)
{
  double ta = a->t, tb = b->t, ga = a->g[j], gb = b->g[j];
  double tol = 100.0 * DBL_EPSILON * (fabs(a->t) + fabs(d->h));
  int side = 0;
  for (int it = 0; it < ROOT_ITERS && tb - ta > tol; it++) {
    double t = tb - gb * (tb - ta) / (gb - ga), y[2], g[NROOTS];
    if (!(t > ta && t < tb))
      t = 0.5 * (ta + tb);
    dense_at(d, t, y);
    int rc = roots_at(s, t, y, g);
    if (rc != TWB_OK)
      return rc;
    if (crosses(j, ga, g[j])) {
      tb = t;
      gb = g[j];
      if (side == -1)
        ga *= 0.5;
      side = -1;
    } else {
      ta = t;
      ga = g[j];
      if (side == 1)
        gb *= 0.5;
      side = 1;
    }
  }
  *t_root = tb;
  return TWB_OK;
}

/* Cuts the step at its first root: b becomes that point (f and g
 * included). Sets fired[] for every root that crossed by then; returns
 * 0 or a TWB_E* code. */
static int first_root(twm_tilt_solver *s, const dense *d, const rk_pt *a, rk_pt *b, int fired[NROOTS])
{
  double t_first = INFINITY;
  int any = 0;
  for (int j = 0; j < NROOTS; j++) {
    double t;
    fired[j] = 0;
    if (!crosses(j, a->g[j], b->g[j]))
      continue;
    int rc = locate(s, d, a, b, j, &t);
    if (rc != TWB_OK)
      return rc;
    t_first = fmin(t_first, t);
    any = 1;
  }
  if (!any)
    return TWB_OK;
  if (t_first < b->t) {
    b->t = t_first;
    dense_at(d, t_first, b->y);
    int rc = eval(s, b->t, b->y, b->f, b->g);
    if (rc != TWB_OK)
      return rc;
  }
  for (int j = 0; j < NROOTS; j++)
    fired[j] = crosses(j, a->g[j], b->g[j]);
  return TWB_OK;
}

/* Samples due up to b from the interpolant. */
static int samples_to(twm_tilt_solver *s, twm__tilt_run *rs, const dense *d, const rk_pt *b)
{
  while (twm__tilt_next_sample(rs) <= b->t * (1.0 + 1e-12)) {
    double ts = fmin(twm__tilt_next_sample(rs), b->t), y[2], g[NROOTS];
    dense_at(d, ts, y);
    int rc = roots_at(s, ts, y, g);
    if (rc != TWB_OK)
      return rc;
    twm__tilt_note_sample(rs, ts, y[0], g[ROOT_PEAK]);
  }
  return TWB_OK;
}

/* The events at b (the tyre's kink at touchdown needs nothing more: b is
 * past it, and a one-step method keeps no history from before). */
static void on_roots(twm__tilt_run *rs, const rk_pt *b, const int fired[NROOTS], int *stop)
{
  twm_tilt_result *o = rs->out;
  if (fired[ROOT_TIP] && !o->tipped) {
    o->tipped = 1;
    o->t_tip = b->t;
    *stop = *stop || rs->cfg->stop_at_tip;
  }
  if (fired[ROOT_TOUCH] && b->g[ROOT_TOUCH] <= 0.0 && !o->touched) {
    o->touched = 1;
    o->t_touch = b->t;
    *stop = *stop || rs->cfg->tyre_k == 0.0;
  }
}

/* Hairer's starting step: from the scales of y and f and a second
 * derivative by one Euler step. */
static int first_step(twm_tilt_solver *s, const rk_pt *a, const double atol[2], double rtol, double hmax,
                      double *h_out)
{
  double dny = 0.0, dnf = 0.0, h, y1[2], f1[2], d2 = 0.0;
  for (int c = 0; c < 2; c++) {
    double sc = atol[c] + rtol * fabs(a->y[c]);
    dny += (a->y[c] / sc) * (a->y[c] / sc);
    dnf += (a->f[c] / sc) * (a->f[c] / sc);
  }
  h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * sqrt(dny / dnf);
  h = fmin(h, hmax);
  for (int c = 0; c < 2; c++)
    y1[c] = a->y[c] + h * a->f[c];
  int rc = eval(s, a->t + h, y1, f1, NULL);
  if (rc != TWB_OK)
    return rc;
  for (int c = 0; c < 2; c++) {
    double sc = atol[c] + rtol * fabs(a->y[c]), q = (f1[c] - a->f[c]) / sc;
    d2 += q * q;
  }
  d2 = sqrt(d2) / h;
  double d12 = fmax(d2, sqrt(dnf));
  double h1 = d12 <= 1e-15 ? fmax(1e-6, h * 1e-3) : pow(0.01 / d12, 0.2);
  *h_out = fmin(fmin(100.0 * h, h1), hmax);
  return TWB_OK;
}

/* The next step's size from this one's error (no growth right after a
 * rejection). */
static double next_h(double h, double en, int rejected)
{
  double fac = en > 0.0 ? RK_SAFETY * pow(en, -0.2) : RK_FAC_MAX;
  return h * fmax(RK_FAC_MIN, fmin(rejected ? 1.0 : RK_FAC_MAX, fac));
}

/* After an accepted step from a to b (the stages k): roots, samples and
 * events over it; b may be cut back to a root. *t_stop moves on past a
 * break reached. */
static int accepted(twm_tilt_solver *s, twm__tilt_run *rs, const rk_pt *a, rk_pt *b, double h,
                    double k[NS][2], double *t_stop, int *stop)
{
  twm_tilt_result *o = rs->out;
  int fired[NROOTS], rc;
  dense d;
  dense_set(&d, a, b, h, k);
  if ((rc = first_root(s, &d, a, b, fired)) != TWB_OK || (rc = samples_to(s, rs, &d, b)) != TWB_OK)
    return rc;
  twm__tilt_note_peak(o, b->t, b->y[0]);
  on_roots(rs, b, fired, stop);
  if (b->t == *t_stop)
    *t_stop = twm__tilt_next_break(rs, b->t); /* no step crosses a kink of the coefficients */
  o->t_end = b->t;
  o->phi_end = b->y[0];
  o->phi_dot_end = b->g[ROOT_PEAK];
  return TWB_OK;
}

int twm__tilt_rk_run(twm_tilt_solver *s, twm__tilt_run *rs, double phi0, double p0, double J0)
{
  const twm_tilt_config *cfg = rs->cfg;
  const double atol[2] = {cfg->atol, cfg->atol * J0}; /* p_phi = J phi_dot: same rate accuracy */
  double hmax = rs->horizon / 8.0, t_stop = twm__tilt_next_break(rs, 0.0), h, k[NS][2], e[2];
  rk_pt a = {.t = 0.0, .y = {phi0, p0}}, b;
  int stop = 0, rejected = 0, rc = eval(s, 0.0, a.y, a.f, a.g);
  long steps = 0;
  if (rc == TWB_OK)
    rc = first_step(s, &a, atol, cfg->rtol, hmax, &h);
  while (rc == TWB_OK && !stop && a.t < rs->horizon) {
    int last = a.t + h >= t_stop - 1e-12 * fabs(t_stop);
    if (last)
      h = t_stop - a.t;
    if (steps >= RK_MAX_STEPS || h <= 16.0 * DBL_EPSILON * fabs(a.t)) {
      rc = TWB_ESOLVER;
      break;
    }
    if ((rc = try_step(s, &a, h, &b, k, e)) != TWB_OK)
      break;
    double en = err_norm(e, &a, &b, atol, cfg->rtol);
    if (!(en <= 1.0)) { /* NaN: the step size shrinks to the limit above */
      h = next_h(h, isnan(en) ? 1e10 : en, 1);
      rejected = 1;
      continue;
    }
    steps++;
    if (last)
      b.t = t_stop; /* exactly: the next break is looked up from it */
    if ((rc = accepted(s, rs, &a, &b, h, k, &t_stop, &stop)) != TWB_OK)
      break;
    h = fmin(next_h(h, en, rejected), hmax);
    rejected = 0;
    a = b;
  }
  rs->out->steps = steps;
  return rc;
}
