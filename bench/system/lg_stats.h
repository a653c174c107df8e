/* lg_stats: order statistics for the system benchmark (medians, p99). */
#ifndef LG_STATS_H
#define LG_STATS_H

#include <stddef.h>

/* The q-quantile (0..1, nearest rank: the smallest value with at least q of
 * the values at or below it) of v[0..n-1]; sorts v in place. NAN when n == 0. */
double lg_quantile(double *v, size_t n, double q);

#endif
