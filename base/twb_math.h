/* twb_math: the project's one math and units header: 3-vectors as double[3],
 * 3x3 matrices as double[3][3] (row major), their products, rotations, and
 * the degree/radian factors. Header only (static inline); SI units throughout:
 * angles in rad, except where a name says deg. */
#ifndef TWB_MATH_H
#define TWB_MATH_H

#include <math.h>

#define TWB_PI 3.14159265358979323846
#define TWB_RAD_PER_DEG (TWB_PI / 180.0) /* multiply deg by it to get rad */
#define TWB_DEG_PER_RAD (180.0 / TWB_PI) /* multiply rad by it to get deg */

/* A double[3][3] passed where a const double[3][3] is asked for (C11 does
 * not convert a pointer to arrays to one to const arrays by itself). */
#define TWB_CM33(M) ((const double(*)[3])(M))

/* atan2(y, x) >= 0, without the atan2 where the signs decide it (a hot
 * path that needs the sign only): NaN no; y > 0 yes; y = +0 yes; y = -0 when
 * x is +0 or above (atan2 gives -0, else -pi); y < 0 no, unless y / x is so
 * small that atan2 may round to -0 (then it is asked). */
static inline int twb_atan2_nonneg(double y, double x)
{
  if (isnan(y) || isnan(x))
    return 0;
  if (y > 0.0)
    return 1;
  if (y == 0.0)
    return !signbit(y) || !signbit(x);
  if (x > 0.0 && fabs(y) < x * 0x1p-1000)
    return atan2(y, x) >= 0.0;
  return 0;
}

static inline double twb_dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out = a x b (out may alias a or b). */
static inline void twb_cross(const double a[3], const double b[3], double out[3])
{
  double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  out[0] = t[0];
  out[1] = t[1];
  out[2] = t[2];
}

static inline double twb_norm(const double a[3])
{
  return sqrt(twb_dot(a, a));
}

/* out = a - b (out may alias a or b). */
static inline void twb_sub(const double a[3], const double b[3], double out[3])
{
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}

/* out = a + s b (out may alias a or b). */
static inline void twb_axpy(const double a[3], double s, const double b[3], double out[3])
{
  for (int i = 0; i < 3; i++)
    out[i] = a[i] + s * b[i];
}

/* Normalises a in place; returns its former length (a unchanged when 0). */
static inline double twb_unit(double a[3])
{
  double n = twb_norm(a);
  if (n > 0.0) {
    a[0] /= n;
    a[1] /= n;
    a[2] /= n;
  }
  return n;
}

/* 1 when all three components are finite. */
static inline int twb_finite3(const double a[3])
{
  return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* out = M v (out may alias v). */
static inline void twb_mv(const double M[3][3], const double v[3], double out[3])
{
  double t[3];
  for (int i = 0; i < 3; i++)
    t[i] = M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2];
  for (int i = 0; i < 3; i++)
    out[i] = t[i];
}

/* out = M^T v (out may alias v). */
static inline void twb_mtv(const double M[3][3], const double v[3], double out[3])
{
  double t[3];
  for (int i = 0; i < 3; i++)
    t[i] = M[0][i] * v[0] + M[1][i] * v[1] + M[2][i] * v[2];
  for (int i = 0; i < 3; i++)
    out[i] = t[i];
}

/* out = R A R^T: a tensor A turned by the rotation (or reflection) R
 * (out may alias A). */
static inline void twb_rotate_tensor(const double R[3][3], const double A[3][3], double out[3][3])
{
  double RA[3][3];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      RA[i][k] = R[i][0] * A[0][k] + R[i][1] * A[1][k] + R[i][2] * A[2][k];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      out[i][k] = RA[i][0] * R[k][0] + RA[i][1] * R[k][1] + RA[i][2] * R[k][2];
}

/* I += m (|d|^2 E - d d^T): parallel-axis shift of a point mass m (kg) at
 * offset d (m), I in kg m^2. */
static inline void twb_add_parallel_axis(double I[3][3], double m, const double d[3])
{
  double dd = twb_dot(d, d);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      I[i][k] += m * ((i == k ? dd : 0.0) - d[i] * d[k]);
}

/* Rodrigues: out = R_u(phi) r for unit u and phi in rad (out may alias r). */
static inline void twb_rotate(const double u[3], double phi, const double r[3], double out[3])
{
  double c = cos(phi), s = sin(phi), ur = twb_dot(u, r), uxr[3];
  twb_cross(u, r, uxr);
  for (int i = 0; i < 3; i++)
    out[i] = r[i] * c + uxr[i] * s + u[i] * ur * (1.0 - c);
}

#endif
