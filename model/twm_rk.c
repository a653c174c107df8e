/* twm_rk: Dormand-Prince 5(4) with its continuous extension and roots
 * (twm_rk.h). */
#include "twm_rk.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "twb_error.h"

#define SAFETY 0.9
#define FAC_MIN 0.2
#define FAC_MAX 10.0
#define ROOT_ITERS 60

enum { NS = TWM_RK_STAGES };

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

/* A point of the run: time, state, derivative, roots. */
typedef struct point {
  double t, y[TWM_RK_MAXN], f[TWM_RK_MAXN], g[TWM_RK_MAXROOTS];
} point;

static int call(const twm_rk *r, double t, const double *y, double *f, double *g)
{
  return r->p->fn(t, y, f, g, r->p->user);
}

static int call_root(const twm_rk *r, double t, const double *y, int j, double *gj)
{
  double g[TWM_RK_MAXROOTS];
  if (r->p->root != NULL)
    return r->p->root(t, y, j, gj, r->p->user);
  int rc = call(r, t, y, NULL, g);
  *gj = g[j];
  return rc;
}

/* One step of h from a: b (f and g included), the stages k, the embedded
 * error e. */
static int try_step(twm_rk *r, const point *a, double h, point *b, double k[NS][TWM_RK_MAXN], double *e)
{
  int n = r->p->n;
  memcpy(k[0], a->f, (size_t)n * sizeof(double));
  for (int i = 1; i < NS; i++) {
    double y[TWM_RK_MAXN];
    for (int c = 0; c < n; c++) {
      double sum = 0.0;
      for (int j = 0; j < i; j++)
        sum += A[i][j] * k[j][c];
      y[c] = a->y[c] + h * sum;
    }
    if (i == NS - 1)
      memcpy(b->y, y, (size_t)n * sizeof(double));
    int rc = call(r, a->t + C[i] * h, y, k[i], i == NS - 1 ? b->g : NULL);
    if (rc != TWB_OK)
      return rc;
  }
  b->t = a->t + h;
  memcpy(b->f, k[NS - 1], (size_t)n * sizeof(double));
  for (int c = 0; c < n; c++) {
    double sum = 0.0;
    for (int j = 0; j < NS; j++)
      sum += E[j] * k[j][c];
    e[c] = h * sum;
  }
  return TWB_OK;
}

/* RMS of the error over the tolerances (<= 1: accepted). */
static double err_norm(const twm_rk_problem *p, const double *e, const point *a, const point *b)
{
  double sum = 0.0;
  for (int c = 0; c < p->n; c++) {
    double sc = p->atol[c] + p->rtol * fmax(fabs(a->y[c]), fabs(b->y[c]));
    sum += (e[c] / sc) * (e[c] / sc);
  }
  return sqrt(sum / p->n);
}

static void dense_set(twm_rk *r, const point *a, const point *b, double h, double k[NS][TWM_RK_MAXN])
{
  r->t0 = a->t;
  r->h_done = h;
  for (int c = 0; c < r->p->n; c++) {
    double dy = b->y[c] - a->y[c], bs = h * k[0][c] - dy, sum = 0.0;
    for (int j = 0; j < NS; j++)
      sum += D[j] * k[j][c];
    r->r[0][c] = a->y[c];
    r->r[1][c] = dy;
    r->r[2][c] = bs;
    r->r[3][c] = dy - h * k[NS - 1][c] - bs;
    r->r[4][c] = h * sum;
  }
}

void twm_rk_dense(const twm_rk *r, double t, double *y)
{
  double th = (t - r->t0) / r->h_done, th1 = 1.0 - th;
  for (int c = 0; c < r->p->n; c++)
    y[c] = r->r[0][c] + th * (r->r[1][c] + th1 * (r->r[2][c] + th * (r->r[3][c] + th1 * r->r[4][c])));
}

/* Root j passes from ga to gb in its direction (dir 0: either way). */
static int crosses(int dir, double ga, double gb)
{
  if (dir == 0 && ga < 0.0)
    return gb >= 0.0;
  return ga > 0.0 && gb <= 0.0;
}

/* The time of root j's crossing between a and b (Illinois on the
 * interpolant): the end of the last bracket, where it has crossed. */
static int locate(twm_rk *r, const point *a, const point *b, int j, double *t_root)
{
  int dir = r->p->dir[j], side = 0;
  double ta = a->t, tb = b->t, ga = a->g[j], gb = b->g[j];
  double tol = 100.0 * DBL_EPSILON * (fabs(a->t) + fabs(r->h_done));
  for (int it = 0; it < ROOT_ITERS && tb - ta > tol; it++) {
    double t = tb - gb * (tb - ta) / (gb - ga), y[TWM_RK_MAXN], gj;
    if (!(t > ta && t < tb))
      t = 0.5 * (ta + tb);
    twm_rk_dense(r, t, y);
    int rc = call_root(r, t, y, j, &gj);
    if (rc != TWB_OK)
      return rc;
    if (crosses(dir, ga, gj)) {
      tb = t;
      gb = gj;
      if (side == -1)
        ga *= 0.5;
      side = -1;
    } else {
      ta = t;
      ga = gj;
      if (side == 1)
        gb *= 0.5;
      side = 1;
    }
  }
  *t_root = tb;
  return TWB_OK;
}

/* Cuts the step at its first root: b becomes that point (f and g
 * included); fired[j] for every root that crossed by then. */
static int first_root(twm_rk *r, const point *a, point *b, int *fired)
{
  const twm_rk_problem *p = r->p;
  double t_first = INFINITY;
  for (int j = 0; j < p->nroots; j++) {
    double t;
    if (!crosses(p->dir[j], a->g[j], b->g[j]))
      continue;
    int rc = locate(r, a, b, j, &t);
    if (rc != TWB_OK)
      return rc;
    t_first = fmin(t_first, t);
  }
  if (t_first < b->t) {
    b->t = t_first;
    twm_rk_dense(r, t_first, b->y);
    int rc = call(r, b->t, b->y, b->f, b->g);
    if (rc != TWB_OK)
      return rc;
  }
  for (int j = 0; fired && j < p->nroots; j++)
    fired[j] = crosses(p->dir[j], a->g[j], b->g[j]);
  return TWB_OK;
}

/* Hairer's starting step: from the scales of y and f and a second
 * derivative by one Euler step. */
static int first_step(twm_rk *r, const point *a, double *h_out)
{
  const twm_rk_problem *p = r->p;
  double dny = 0.0, dnf = 0.0, h, y1[TWM_RK_MAXN], f1[TWM_RK_MAXN], d2 = 0.0;
  for (int c = 0; c < p->n; c++) {
    double sc = p->atol[c] + p->rtol * fabs(a->y[c]);
    dny += (a->y[c] / sc) * (a->y[c] / sc);
    dnf += (a->f[c] / sc) * (a->f[c] / sc);
  }
  h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * sqrt(dny / dnf);
  h = fmin(h, p->hmax);
  for (int c = 0; c < p->n; c++)
    y1[c] = a->y[c] + h * a->f[c];
  int rc = call(r, a->t + h, y1, f1, NULL);
  if (rc != TWB_OK)
    return rc;
  for (int c = 0; c < p->n; c++) {
    double sc = p->atol[c] + p->rtol * fabs(a->y[c]), q = (f1[c] - a->f[c]) / sc;
    d2 += q * q;
  }
  d2 = sqrt(d2) / h;
  double d12 = fmax(d2, sqrt(dnf));
  double h1 = d12 <= 1e-15 ? fmax(1e-6, h * 1e-3) : pow(0.01 / d12, 0.2);
  *h_out = fmin(fmin(100.0 * h, h1), p->hmax);
  return TWB_OK;
}

/* The next step's size from this one's error (no growth right after a
 * rejection). */
static double next_h(double h, double en, int rejected)
{
  double fac = en > 0.0 ? SAFETY * pow(en, -0.2) : FAC_MAX;
  return h * fmax(FAC_MIN, fmin(rejected ? 1.0 : FAC_MAX, fac));
}

static int problem_ok(const twm_rk_problem *p)
{
  if (!p || !p->fn || p->n < 1 || p->n > TWM_RK_MAXN || p->nroots < 0 || p->nroots > TWM_RK_MAXROOTS ||
      !(p->rtol > 0.0) || !(p->hmax > 0.0) || p->max_steps < 1)
    return 0;
  for (int c = 0; c < p->n; c++)
    if (!(p->atol[c] > 0.0))
      return 0;
  return 1;
}

int twm_rk_start(twm_rk *r, const twm_rk_problem *p, double t, const double *y0)
{
  if (!r || !problem_ok(p) || !y0 || !isfinite(t))
    return TWB_EINVAL;
  memset(r, 0, sizeof *r);
  r->p = p;
  r->t = t;
  memcpy(r->y, y0, (size_t)p->n * sizeof(double));
  int rc = call(r, t, r->y, r->f, r->g);
  if (rc != TWB_OK)
    return rc;
  point a = {.t = t};
  memcpy(a.y, r->y, (size_t)p->n * sizeof(double));
  memcpy(a.f, r->f, (size_t)p->n * sizeof(double));
  return first_step(r, &a, &r->h);
}

int twm_rk_step(twm_rk *r, double t_stop, int *fired)
{
  const twm_rk_problem *p = r->p;
  double k[NS][TWM_RK_MAXN], e[TWM_RK_MAXN];
  size_t ny = (size_t)p->n * sizeof(double), ng = (size_t)p->nroots * sizeof(double);
  point a, b;
  if (t_stop - r->t <= 16.0 * DBL_EPSILON * fabs(t_stop)) { /* a root cut the last step there */
    r->t = t_stop;
    for (int j = 0; fired && j < p->nroots; j++)
      fired[j] = 0;
    return TWB_OK;
  }
  a.t = r->t;
  memcpy(a.y, r->y, ny);
  memcpy(a.f, r->f, ny);
  memcpy(a.g, r->g, ng);
  for (;;) {
    double h = r->h;
    int last = a.t + h >= t_stop - 1e-12 * fabs(t_stop);
    if (last)
      h = t_stop - a.t;
    if (r->steps >= p->max_steps || h <= 16.0 * DBL_EPSILON * fabs(a.t))
      return TWB_ESOLVER;
    int rc = try_step(r, &a, h, &b, k, e);
    if (rc != TWB_OK)
      return rc;
    double en = err_norm(p, e, &a, &b);
    if (!(en <= 1.0)) { /* NaN: the step shrinks to the limit above */
      r->h = next_h(h, isnan(en) ? 1e10 : en, 1);
      r->rejected = 1;
      continue;
    }
    r->steps++;
    if (last)
      b.t = t_stop; /* exactly: the caller's stop is reached */
    dense_set(r, &a, &b, h, k);
    if ((rc = first_root(r, &a, &b, fired)) != TWB_OK)
      return rc;
    r->t = b.t;
    memcpy(r->y, b.y, ny);
    memcpy(r->f, b.f, ny);
    memcpy(r->g, b.g, ng);
    r->h = fmin(next_h(h, en, r->rejected), p->hmax);
    r->rejected = 0;
    return TWB_OK;
  }
}
