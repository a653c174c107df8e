/* twm_sunops: the serial N_Vector operations CVODE calls on every step of a
 * tilt prediction, compiled with the project's flags, and the integrator
 * core the model's two solvers build on. Debian 12 builds its
 * SUNDIALS 6.4.1 without optimisation (every variable through the stack),
 * and on the tilt's two-state system the vector operations alone were about
 * a fifth of the twin engine's instructions (issue 17). Each one computes
 * what SUNDIALS 6.4.1 computes (nvector_serial.c), its special cases
 * included (c (x + y) when a == b, not a x + b y): the same operations in
 * the same order give the same bits, so every prediction stays as it was. */
#include "twm_sunops.h"

#include <math.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "twb_error.h"

/* the twins of 6.4.1's operations; another release keeps its own */
#if SUNDIALS_VERSION_MAJOR == 6 && defined(SUNDIALS_DOUBLE_PRECISION)
#define TWM_SUNOPS_TWINS 1
#else
#define TWM_SUNOPS_TWINS 0
#endif

/* y <- a x + y, as Vaxpy_Serial (a == 1 and a == -1 apart). */
static void lin_axpy(double a, N_Vector x, N_Vector y)
{
  double *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
  sunindextype n = NV_LENGTH_S(x);
  if (a == 1.0) {
    for (sunindextype i = 0; i < n; i++)
      yd[i] += xd[i];
  } else if (a == -1.0) {
    for (sunindextype i = 0; i < n; i++)
      yd[i] -= xd[i];
  } else {
    for (sunindextype i = 0; i < n; i++)
      yd[i] += a * xd[i];
  }
}

/* The forms N_VLinearSum_Serial tells apart: x + y, x - y, a x + y, a x - y,
 * a (x + y), a (x - y), a x + b y. */
enum lin_form { LIN_SUM, LIN_DIFF, LIN_AXPY1, LIN_AXMY, LIN_SCALE_SUM, LIN_SCALE_DIFF, LIN_GENERAL };

/* z[i] = form f of (x[i], y[i]), element by element (z may be x or y). */
static void lin_apply(enum lin_form f, double a, double b, N_Vector x, N_Vector y, N_Vector z)
{
  const double *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
  double *zd = NV_DATA_S(z);
  sunindextype n = NV_LENGTH_S(x);
  for (sunindextype i = 0; i < n; i++) {
    switch (f) {
    case LIN_SUM: zd[i] = xd[i] + yd[i]; break;
    case LIN_DIFF: zd[i] = xd[i] - yd[i]; break;
    case LIN_AXPY1: zd[i] = (a * xd[i]) + yd[i]; break;
    case LIN_AXMY: zd[i] = (a * xd[i]) - yd[i]; break;
    case LIN_SCALE_SUM: zd[i] = a * (xd[i] + yd[i]); break;
    case LIN_SCALE_DIFF: zd[i] = a * (xd[i] - yd[i]); break;
    default: zd[i] = (a * xd[i]) + (b * yd[i]); break;
    }
  }
}

/* z = a x + b y, case by case as N_VLinearSum_Serial. */
static void nv_linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
  if (b == 1.0 && z == y)
    lin_axpy(a, x, y);
  else if (a == 1.0 && z == x)
    lin_axpy(b, y, x);
  else if (a == 1.0 && b == 1.0)
    lin_apply(LIN_SUM, 0.0, 0.0, x, y, z);
  else if (a == 1.0 && b == -1.0)
    lin_apply(LIN_DIFF, 0.0, 0.0, x, y, z);
  else if (a == -1.0 && b == 1.0)
    lin_apply(LIN_DIFF, 0.0, 0.0, y, x, z);
  else if (a == 1.0)
    lin_apply(LIN_AXPY1, b, 0.0, y, x, z);
  else if (b == 1.0)
    lin_apply(LIN_AXPY1, a, 0.0, x, y, z);
  else if (a == -1.0)
    lin_apply(LIN_AXMY, b, 0.0, y, x, z);
  else if (b == -1.0)
    lin_apply(LIN_AXMY, a, 0.0, x, y, z);
  else if (a == b)
    lin_apply(LIN_SCALE_SUM, a, 0.0, x, y, z);
  else if (a == -b)
    lin_apply(LIN_SCALE_DIFF, a, 0.0, x, y, z);
  else
    lin_apply(LIN_GENERAL, a, b, x, y, z);
}

/* z = c x, as N_VScale_Serial (in place, copy, negation, product). */
static void nv_scale(sunrealtype c, N_Vector x, N_Vector z)
{
  const double *xd = NV_DATA_S(x);
  double *zd = NV_DATA_S(z);
  sunindextype n = NV_LENGTH_S(x);
  for (sunindextype i = 0; i < n; i++) {
    if (z == x)
      zd[i] *= c;
    else if (c == 1.0)
      zd[i] = xd[i];
    else if (c == -1.0)
      zd[i] = -xd[i];
    else
      zd[i] = c * xd[i];
  }
}

static void nv_const(sunrealtype c, N_Vector z)
{
  double *zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < NV_LENGTH_S(z); i++)
    zd[i] = c;
}

static void nv_abs(N_Vector x, N_Vector z)
{
  const double *xd = NV_DATA_S(x);
  double *zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
    zd[i] = fabs(xd[i]);
}

static void nv_inv(N_Vector x, N_Vector z)
{
  const double *xd = NV_DATA_S(x);
  double *zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
    zd[i] = 1.0 / xd[i];
}

/* sum of (x w)^2, in index order. */
static sunrealtype nv_wsqrsum(N_Vector x, N_Vector w)
{
  const double *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
  double sum = 0.0;
  for (sunindextype i = 0; i < NV_LENGTH_S(x); i++) {
    double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

/* sqrt(sum / n), 0 for a sum <= 0 (SUNRsqrt). */
static sunrealtype nv_wrmsnorm(N_Vector x, N_Vector w)
{
  double q = nv_wsqrsum(x, w) / (double)NV_LENGTH_S(x);
  return q <= 0.0 ? 0.0 : sqrt(q);
}

/* The three vector-array operations CVODE calls each step, as
 * sundials_nvector.c composes them when a vector has none of its own: the
 * same scale and linear-sum steps in the same order, without the -O0 loop
 * around them. z = sum c[i] X[i]: */
static int nv_linear_combination(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
  nv_scale(c[0], X[0], z);
  for (int i = 1; i < nvec; i++)
    nv_linear_sum(c[i], X[i], 1.0, z, z);
  return 0;
}

/* Z[i] = a[i] x + Y[i]. */
static int nv_scale_add_multi(int nvec, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
  for (int i = 0; i < nvec; i++)
    nv_linear_sum(a[i], x, 1.0, Y[i], Z[i]);
  return 0;
}

/* Z[i] = c[i] X[i]. */
static int nv_scale_vector_array(int nvec, sunrealtype *c, N_Vector *X, N_Vector *Z)
{
  for (int i = 0; i < nvec; i++)
    nv_scale(c[i], X[i], Z[i]);
  return 0;
}

void twm__sunops_vector(N_Vector v)
{
#if TWM_SUNOPS_TWINS
  if (v == NULL || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL)
    return;
  v->ops->nvlinearsum = nv_linear_sum;
  v->ops->nvscale = nv_scale;
  v->ops->nvconst = nv_const;
  v->ops->nvabs = nv_abs;
  v->ops->nvinv = nv_inv;
  v->ops->nvwrmsnorm = nv_wrmsnorm;
  v->ops->nvwsqrsumlocal = nv_wsqrsum;
  v->ops->nvlinearcombination = nv_linear_combination;
  v->ops->nvscaleaddmulti = nv_scale_add_multi;
  v->ops->nvscalevectorarray = nv_scale_vector_array;
#else
  (void)v;
#endif
}

void twm__cv_silent(int code, const char *module, const char *function, char *msg, void *data)
{
  (void)code;
  (void)module;
  (void)function;
  (void)msg;
  (void)data;
}

int twm__cv_create(twm__cv *c, int n)
{
  memset(c, 0, sizeof *c);
  if (SUNContext_Create(NULL, &c->ctx) != 0)
    return TWB_ESOLVER;
  if ((c->y = N_VNew_Serial(n, c->ctx)) == NULL)
    goto fail;
  twm__sunops_vector(c->y); /* before the clones and CVodeInit, which clone theirs from y */
  if ((c->abstol = N_VClone(c->y)) == NULL || (c->nls = SUNNonlinSol_FixedPoint(c->y, 0, c->ctx)) == NULL ||
      (c->mem = CVodeCreate(CV_ADAMS, c->ctx)) == NULL)
    goto fail;
  return TWB_OK;
fail:
  twm__cv_destroy(c);
  return TWB_ESOLVER;
}

void twm__cv_destroy(twm__cv *c)
{
  if (c->mem != NULL)
    CVodeFree(&c->mem);
  if (c->nls != NULL)
    SUNNonlinSolFree(c->nls);
  if (c->abstol != NULL)
    N_VDestroy(c->abstol);
  if (c->y != NULL)
    N_VDestroy(c->y);
  if (c->ctx != NULL)
    SUNContext_Free(&c->ctx);
  memset(c, 0, sizeof *c);
}

int twm__cv_start(twm__cv *c, CVRhsFn rhs, CVRootFn roots, int nroots, long max_steps, void *user, double t)
{
  int rc;
  if (!c->initialised) {
    rc = CVodeInit(c->mem, rhs, t, c->y);
    rc = rc ? rc : CVodeSetNonlinearSolver(c->mem, c->nls);
    rc = rc ? rc : CVodeSetErrHandlerFn(c->mem, twm__cv_silent, NULL);
    rc = rc ? rc : CVodeRootInit(c->mem, nroots, roots);
    rc = rc ? rc : CVodeSetNoInactiveRootWarn(c->mem);
    rc = rc ? rc : CVodeSetMaxNumSteps(c->mem, max_steps);
    if (rc != CV_SUCCESS)
      return TWB_ESOLVER;
    c->initialised = 1;
  } else if (CVodeReInit(c->mem, t, c->y) != CV_SUCCESS) {
    return TWB_ESOLVER;
  }
  return CVodeSetUserData(c->mem, user) == CV_SUCCESS ? TWB_OK : TWB_ESOLVER;
}
