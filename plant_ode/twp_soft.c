/* twp_soft: spring-damper to ERP/CFM, the one place that does it. */
#include "twp_soft.h"

#include <math.h>
#include <stddef.h>

#include "twb_error.h"

int twp_soft_from_spring(double h, double kp, double kd, twp_soft *out)
{
  double den;
  if (out == NULL || !isfinite(h) || !isfinite(kp) || !isfinite(kd))
    return TWB_EINVAL;
  if (h <= 0.0 || kp < 0.0 || kd < 0.0)
    return TWB_EINVAL;
  den = h * kp + kd;
  if (!(den > 0.0) || !isfinite(den))
    return TWB_EINVAL;
  out->erp = h * kp / den;
  out->cfm = 1.0 / den;
  return 0;
}
