/* twm_sunops: the serial N_Vector, dense SUNMatrix and dense
 * SUNLinearSolver operations CVODE calls on every step of a tilt
 * prediction, compiled with the project's flags. Debian 12 builds its
 * SUNDIALS 6.4.1 without optimisation (every variable through the stack),
 * and on the tilt's two-state system the vector operations alone were about
 * a fifth of the twin engine's instructions (issue 17). Each one computes
 * what SUNDIALS 6.4.1 computes (nvector_serial.c, sunmatrix_dense.c,
 * sunlinsol_dense.c, sundials_dense.c), its special cases included (c (x +
 * y) when a == b, not a x + b y): the same operations in the same order give
 * the same bits, so every prediction stays as it was. */
#include "twm_sunops.h"

#include <math.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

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

/* ---- dense matrix and its LU solver ---- */

/* A = c A + I, column by column (SUNMatScaleAddI_Dense). */
static int mat_scale_add_i(sunrealtype c, SUNMatrix A)
{
  for (sunindextype j = 0; j < SM_COLUMNS_D(A); j++)
    for (sunindextype i = 0; i < SM_ROWS_D(A); i++) {
      SM_ELEMENT_D(A, i, j) *= c;
      if (i == j)
        SM_ELEMENT_D(A, i, j) += 1.0;
    }
  return SUNMAT_SUCCESS;
}

/* B = A for two dense matrices of one shape (SUNMatCopy_Dense). */
static int mat_copy(SUNMatrix A, SUNMatrix B)
{
  if (SUNMatGetID(A) != SUNMATRIX_DENSE || SUNMatGetID(B) != SUNMATRIX_DENSE || SM_ROWS_D(A) != SM_ROWS_D(B) || SM_COLUMNS_D(A) != SM_COLUMNS_D(B))
    return SUNMAT_ILL_INPUT;
  for (sunindextype j = 0; j < SM_COLUMNS_D(A); j++)
    for (sunindextype i = 0; i < SM_ROWS_D(A); i++)
      SM_ELEMENT_D(B, i, j) = SM_ELEMENT_D(A, i, j);
  return SUNMAT_SUCCESS;
}

/* LU with partial pivoting in place, columns a[0..n-1] of m rows
 * (SUNDlsMat_denseGETRF): 0, or k + 1 for a zero pivot in column k. */
static sunindextype lu_factor(sunrealtype **a, sunindextype m, sunindextype n, sunindextype *p)
{
  for (sunindextype k = 0; k < n; k++) {
    sunrealtype *col_k = a[k], mult;
    sunindextype l = k;
    for (sunindextype i = k + 1; i < m; i++)
      if (fabs(col_k[i]) > fabs(col_k[l]))
        l = i;
    p[k] = l;
    if (col_k[l] == 0.0)
      return k + 1;
    if (l != k)
      for (sunindextype i = 0; i < n; i++) {
        sunrealtype t = a[i][l];
        a[i][l] = a[i][k];
        a[i][k] = t;
      }
    mult = 1.0 / col_k[k];
    for (sunindextype i = k + 1; i < m; i++)
      col_k[i] *= mult;
    for (sunindextype j = k + 1; j < n; j++) {
      sunrealtype *col_j = a[j], a_kj = col_j[k];
      if (a_kj != 0.0)
        for (sunindextype i = k + 1; i < m; i++)
          col_j[i] -= a_kj * col_k[i];
    }
  }
  return 0;
}

/* b = A^-1 b from lu_factor's factors (SUNDlsMat_denseGETRS). */
static void lu_solve(sunrealtype **a, sunindextype n, const sunindextype *p, sunrealtype *b)
{
  for (sunindextype k = 0; k < n; k++)
    if (p[k] != k) {
      sunrealtype t = b[k];
      b[k] = b[p[k]];
      b[p[k]] = t;
    }
  for (sunindextype k = 0; k < n - 1; k++)
    for (sunindextype i = k + 1; i < n; i++)
      b[i] -= a[k][i] * b[k];
  for (sunindextype k = n - 1; k > 0; k--) {
    b[k] /= a[k][k];
    for (sunindextype i = 0; i < k; i++)
      b[i] -= a[k][i] * b[k];
  }
  b[0] /= a[0][0];
}

#define LS_CONTENT(S) ((SUNLinearSolverContent_Dense)(S)->content)

static int ls_setup(SUNLinearSolver S, SUNMatrix A)
{
  if (A == NULL || S == NULL)
    return SUNLS_MEM_NULL;
  if (SUNMatGetID(A) != SUNMATRIX_DENSE) {
    LS_CONTENT(S)->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  if (SM_COLS_D(A) == NULL || LS_CONTENT(S)->pivots == NULL) {
    LS_CONTENT(S)->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  LS_CONTENT(S)->last_flag = lu_factor(SM_COLS_D(A), SM_ROWS_D(A), SM_COLUMNS_D(A), LS_CONTENT(S)->pivots);
  return LS_CONTENT(S)->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
  (void)tol;
  if (A == NULL || S == NULL || x == NULL || b == NULL)
    return SUNLS_MEM_NULL;
  N_VScale(1.0, b, x);
  if (SM_COLS_D(A) == NULL || N_VGetArrayPointer(x) == NULL || LS_CONTENT(S)->pivots == NULL) {
    LS_CONTENT(S)->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  lu_solve(SM_COLS_D(A), SM_ROWS_D(A), LS_CONTENT(S)->pivots, N_VGetArrayPointer(x));
  LS_CONTENT(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

void twm__sunops_dense(SUNMatrix A, SUNLinearSolver LS)
{
#if TWM_SUNOPS_TWINS
  if (A != NULL && SUNMatGetID(A) == SUNMATRIX_DENSE) {
    A->ops->scaleaddi = mat_scale_add_i;
    A->ops->copy = mat_copy;
  }
  if (LS != NULL && SUNLinSolGetID(LS) == SUNLINEARSOLVER_DENSE) {
    LS->ops->setup = ls_setup;
    LS->ops->solve = ls_solve;
  }
#else
  (void)A;
  (void)LS;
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
