/* twm_vec: small internal 3-vector and 3x3 matrix helpers shared by the
 * model's modules (static inline, not part of the public API). */
#ifndef TWM_VEC_H
#define TWM_VEC_H

#include <math.h>

static inline double twm__dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void twm__cross(const double a[3], const double b[3], double out[3])
{
  double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  out[0] = t[0];
  out[1] = t[1];
  out[2] = t[2];
}

static inline double twm__norm(const double a[3])
{
  return sqrt(twm__dot(a, a));
}

/* out = a + s b (out may alias a or b). */
static inline void twm__axpy(const double a[3], double s, const double b[3], double out[3])
{
  for (int i = 0; i < 3; i++)
    out[i] = a[i] + s * b[i];
}

/* out = M v (out may alias v). */
static inline void twm__mv(const double M[3][3], const double v[3], double out[3])
{
  double t[3];
  for (int i = 0; i < 3; i++)
    t[i] = M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2];
  for (int i = 0; i < 3; i++)
    out[i] = t[i];
}

/* out = M^T v (out may alias v). */
static inline void twm__mtv(const double M[3][3], const double v[3], double out[3])
{
  double t[3];
  for (int i = 0; i < 3; i++)
    t[i] = M[0][i] * v[0] + M[1][i] * v[1] + M[2][i] * v[2];
  for (int i = 0; i < 3; i++)
    out[i] = t[i];
}

/* out = R A R^T: a tensor A turned by the rotation (or reflection) R. */
static inline void twm__rotate_tensor(const double R[3][3], const double A[3][3], double out[3][3])
{
  double RA[3][3];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      RA[i][k] = R[i][0] * A[0][k] + R[i][1] * A[1][k] + R[i][2] * A[2][k];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      out[i][k] = RA[i][0] * R[k][0] + RA[i][1] * R[k][1] + RA[i][2] * R[k][2];
}

/* I += m (|d|^2 E - d d^T): parallel-axis shift of a point mass m at offset d. */
static inline void twm__add_parallel_axis(double I[3][3], double m, const double d[3])
{
  double dd = twm__dot(d, d);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      I[i][k] += m * ((i == k ? dd : 0.0) - d[i] * d[k]);
}

#endif
