/* twh_prom: the Prometheus text exposition format (version 0.0.4), written
 * directly (Debian 12 has no C client): one HELP and TYPE line per family,
 * samples with escaped label values, histograms as _bucket{le}, _sum and
 * _count. The caller writes each family's samples right after its header. */
#ifndef TWH_PROM_H
#define TWH_PROM_H

#include <stddef.h>
#include <stdint.h>

#include "twh_buf.h"

#define TWH_PROM_CONTENT_TYPE "text/plain; version=0.0.4; charset=utf-8"

typedef struct twh_label {
  const char *name;  /* [a-zA-Z_][a-zA-Z0-9_]* (not checked) */
  const char *value; /* any UTF-8: escaped here */
} twh_label;

/* "# HELP name help" (help escaped) and "# TYPE name type" (counter, gauge,
 * histogram). Once per family, before its samples. */
void twh_prom_family(twh_buf *b, const char *name, const char *type, const char *help);

/* One sample line: name{labels} value. Values: NaN, +Inf, -Inf as the
 * format spells them, else 9 significant digits (gauges of physical
 * quantities); twh_prom_count writes a whole number exactly (counters). */
void twh_prom_sample(twh_buf *b, const char *name, const twh_label *labels, size_t nlabels, double value);
void twh_prom_count(twh_buf *b, const char *name, const twh_label *labels, size_t nlabels, uint64_t value);

/* A whole family of one unlabelled sample: a counter (exact), a gauge. */
void twh_prom_counter(twh_buf *b, const char *name, const char *help, uint64_t value);
void twh_prom_gauge(twh_buf *b, const char *name, const char *help, double value);

#define TWH_HIST_MAX 16 /* finite bucket bounds at most */

/* A histogram with fixed upper bounds (unit of the observed quantity). */
typedef struct twh_hist {
  size_t n;                     /* finite bounds */
  double le[TWH_HIST_MAX];      /* increasing upper bounds */
  uint64_t in[TWH_HIST_MAX + 1]; /* observations in (le[i-1], le[i]]; in[n]: above le[n-1] */
  uint64_t count;               /* observations */
  double sum;                   /* their sum */
} twh_hist;

/* An empty histogram with the n bounds le (increasing, finite). Returns 0,
 * or TWB_EINVAL (n of 0 or above TWH_HIST_MAX, bounds not increasing). */
int twh_hist_init(twh_hist *h, const double *le, size_t n);

/* Counts x (a NaN is ignored). */
void twh_hist_observe(twh_hist *h, double x);

/* sum += h, bucket by bucket (same bounds assumed: the workers' copies of one histogram). */
void twh_hist_add(twh_hist *sum, const twh_hist *h);

/* The whole family: header, cumulative name_bucket{le="..."} lines ending with
 * le="+Inf", name_sum and name_count. */
void twh_prom_histogram(twh_buf *b, const char *name, const char *help, const twh_hist *h);

#endif
