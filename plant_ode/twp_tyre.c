/* twp_tyre: the Fiala lateral force and the bottoming spring (twp_tyre.h). */
#include "twp_tyre.h"

#include <math.h>

double twp_tyre_fiala_lateral(double c_alpha, double mu, double fz, double tan_alpha)
{
  double fmax = mu * fz, h;
  if (!(fz > 0.0) || !(c_alpha > 0.0) || tan_alpha == 0.0)
    return 0.0;
  h = 1.0 - c_alpha * fabs(tan_alpha) / (3.0 * fmax);
  return -copysign(h > 0.0 ? fmax * (1.0 - h * h * h) : fmax, tan_alpha);
}

double twp_tyre_fiala_secant(double c_alpha, double mu, double fz, double tan_alpha)
{
  if (!(fz > 0.0) || !(c_alpha > 0.0))
    return 0.0;
  if (tan_alpha == 0.0)
    return c_alpha;
  return fabs(twp_tyre_fiala_lateral(c_alpha, mu, fz, tan_alpha) / tan_alpha);
}

int twp_tyre_spring_at(double kz, double k_rim, double section, double depth, twp_tyre_spring *out)
{
  if (!(depth >= section)) {
    *out = (twp_tyre_spring){kz, 0.0};
    return 0;
  }
  out->k = kz + k_rim;
  out->offset = section * k_rim / out->k;
  return 1;
}
