/* twm_vec3: the few inline 3-vector helpers the support, margin, tilt and
 * prediction modules need beyond twm_vec.h (internal to the model library). */
#ifndef TWM_VEC3_H
#define TWM_VEC3_H

#include <math.h>

#include "twm_vec.h"

static inline void twm__sub(const double a[3], const double b[3], double out[3])
{
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}

/* Normalises a in place; returns its former length (a unchanged when 0). */
static inline double twm__unit(double a[3])
{
  double n = twm__norm(a);
  if (n > 0.0) {
    a[0] /= n;
    a[1] /= n;
    a[2] /= n;
  }
  return n;
}

static inline int twm__finite3(const double a[3])
{
  return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* Rodrigues: out = R_u(phi) r for unit u (out may alias r). */
static inline void twm__rotate(const double u[3], double phi, const double r[3], double out[3])
{
  double c = cos(phi), s = sin(phi), ur = twm__dot(u, r), uxr[3];
  twm__cross(u, r, uxr);
  for (int i = 0; i < 3; i++)
    out[i] = r[i] * c + uxr[i] * s + u[i] * ur * (1.0 - c);
}

#endif
