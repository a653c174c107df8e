/* Between twc_report.c (aggregation, tables) and twc_figures.c (figures). */
#ifndef TWC_REPORT_INTERNAL_H
#define TWC_REPORT_INTERNAL_H

#include <stdio.h>

#include <cjson/cJSON.h>

#include "twc_report.h"

/* One cell of the summary: a fault entry at one magnitude under one sweep value. */
typedef struct twc__group {
  int fault, mag, sweep;
  size_t runs, ok;          /* runs with a result, of which scored */
  size_t detectable;        /* runs whose fault started and has expected kinds */
  size_t detected;
  double *lat;              /* s, detection latencies (detected of them), sorted */
  double lat_median, lat_p95; /* s, NaN without detections */
} twc__group;

/* Per sweep value: false alarms over fault-free driving, tip-overs and the pooled recall. */
typedef struct twc__total {
  double nominal_h;              /* vehicle-hours of fault-free driving */
  size_t false_n[TWMON_NKINDS];  /* false alerts by kind */
  size_t detectable, detected;   /* pooled over detectable faults */
  size_t tipped, caught;         /* tip-overs, and of them with TIP_IMMINENT before the crossing */
  double *lead_cross, *lead_inev; /* s, sorted, `caught` and the finite ones */
  size_t n_inev;
  double *ttt_err;               /* |ttt_error|, sorted, n_ttt of them */
  size_t n_ttt;
  size_t alert_n, alert_within;  /* tip-overs' estimates from the first TIP_IMMINENT to the crossing,
                                    and of them within 25 % of their remaining time */
  double *alert_err;             /* each such tip-over's median error, sorted, n_alert of them */
  size_t n_alert;
} twc__total;

typedef struct twc__summary {
  size_t ng;
  twc__group *g;
  int nsweep;                     /* 1 without a sweep */
  twc__total *t;                  /* nsweep */
} twc__summary;

/* Nearest-rank quantile q of n sorted values; NaN when n == 0. */
double twc__quantile(const double *v, size_t n, double q);

/* The CSV data under figures/ and figures.gp in dir, then gnuplot. Returns 0 or TWB_EIO. */
int twc__figures(const twc_campaign *c, const twc__summary *s, const char *dir, char *err, size_t errlen);

/* dds mode: per network or process fault, what the runs raised and cleared
 * and whether the alert log and the late reader agreed (twc_report_dds.c):
 * a Markdown section, and the same as a JSON array. */
void twc__dds_md(FILE *f, const twc_campaign *c);
cJSON *twc__dds_json(const twc_campaign *c);

#endif
