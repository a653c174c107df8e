/* lg_stats: nearest-rank quantiles. */
#include "lg_stats.h"

#include <math.h>
#include <stdlib.h>

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double lg_quantile(double *v, size_t n, double q)
{
  size_t rank;
  if (n == 0)
    return NAN;
  qsort(v, n, sizeof *v, cmp_double);
  rank = (size_t)ceil(q * (double)n);
  return v[rank > 0 ? rank - 1 : 0];
}
