/* twc_report_dds: the summary of dds mode's network and process faults. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "twc_report_internal.h"

/* One network or process fault over its runs. */
typedef struct dsum {
  size_t runs, ok;           /* with a result, of which scored */
  size_t expecting, detected; /* runs where STALE was expected, of which every expected vehicle raised it */
  size_t raised, cleared;    /* runs with a STALE from the fault on, of which all cleared */
  size_t stray;              /* runs with a STALE on a vehicle not expected to raise it */
  size_t before;             /* STALE alerts before the fault (runs' false_STALE_*) */
  size_t compared;           /* runs whose alert log met a late reader */
  double logged, lost, extra, doubled;
  double dropped;            /* alerts active at the fault, cleared during it or the second after */
  double *lag[2], *back[2];  /* s, per STALE kind: first raise_t - applied; last clear_t - healed */
  size_t n_lag[2], n_back[2];
  uint32_t expect[2];        /* vehicles, as the first run says */
} dsum;

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void add(dsum *d, const twc_outcome *o, const twc_scores *sc)
{
  const double *f = o->f;
  d->ok++;
  d->expecting += sc->dist_detected >= 0;
  d->detected += sc->dist_detected == 1;
  d->raised += sc->dist_cleared >= 0;
  d->cleared += sc->dist_cleared == 1;
  d->stray += sc->dist_stray != 0;
  d->before += sc->false_alerts[tiltwin_ALERT_STALE_PLANT] + sc->false_alerts[tiltwin_ALERT_STALE_TWIN];
  d->dropped += f[TWC_O_DROPPED];
  if (isfinite(f[TWC_O_LOGGED])) {
    d->compared++;
    d->logged += f[TWC_O_LOGGED], d->lost += f[TWC_O_LOST], d->extra += f[TWC_O_EXTRA];
    d->doubled += f[TWC_O_DOUBLED];
  }
  for (int k = 0; k < 2; k++) {
    double lag = f[TWC_O_STALE + 4 * k + TWC_S_FIRST] - f[TWC_O_DIST_START],
           back = f[TWC_O_STALE + 4 * k + TWC_S_CLEAR] - f[TWC_O_DIST_END];
    if (isfinite(lag))
      d->lag[k][d->n_lag[k]++] = lag;
    if (isfinite(back))
      d->back[k][d->n_back[k]++] = back;
  }
}

/* The summary of disturbance `which` (-1: runs without one). Returns 0 or -1 (out of memory). */
static int collect(const twc_campaign *c, int which, dsum *d)
{
  int first = 1;
  memset(d, 0, sizeof *d);
  for (int k = 0; k < 2; k++)
    if ((d->lag[k] = calloc(c->n + 1, sizeof(double))) == NULL || (d->back[k] = calloc(c->n + 1, sizeof(double))) == NULL)
      return -1;
  for (size_t i = 0; i < c->n; i++) {
    twc_scores sc;
    if (!c->have[i] || c->runs[i].dist != which)
      continue;
    d->runs++;
    if (c->out[i].status != TWC_OK)
      continue;
    twc_score_run(c->spec, &c->runs[i], &c->out[i], &sc);
    if (first)
      d->expect[0] = sc.dist_expect[0], d->expect[1] = sc.dist_expect[1];
    first = 0;
    add(d, &c->out[i], &sc);
  }
  for (int k = 0; k < 2; k++) {
    qsort(d->lag[k], d->n_lag[k], sizeof(double), cmp);
    qsort(d->back[k], d->n_back[k], sizeof(double), cmp);
  }
  return 0;
}

static void release(dsum *d)
{
  for (int k = 0; k < 2; k++)
    free(d->lag[k]), free(d->back[k]);
}

static void ids(FILE *f, uint32_t m)
{
  int first = 1;
  for (int k = 0; k < 32; k++)
    if (m & (1u << k)) {
      fprintf(f, "%s%d", first ? "" : ",", k);
      first = 0;
    }
  if (first)
    fputs("-", f);
}

/* " a / b |": the medians of two sorted lists (s), "-" for an empty one. */
static void medians(FILE *f, double *const v[2], const size_t n[2])
{
  for (int k = 0; k < 2; k++)
    if (n[k] > 0)
      fprintf(f, "%s%.3f", k ? " / " : " ", twc__quantile(v[k], n[k], 0.5));
    else
      fprintf(f, "%s-", k ? " / " : " ");
  fputs(" |", f);
}

void twc__dds_md(FILE *f, const twc_campaign *c)
{
  fputs("\n## Network and process faults (dds mode)\n\n"
        "| fault | at (s) | for (s) | runs | STALE_PLANT expected | STALE_TWIN expected | detected | cleared | stray "
        "| STALE before | raise_t - applied, median PLANT / TWIN (s) | last clear_t - healed, median PLANT / TWIN (s) "
        "| alerts dropped (active before, cleared during or 1 s after, not by the baseline) | log vs late reader: events, lost, extra, doubled |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        f);
  for (int which = twc_dist_first(c->spec); which < c->spec->n_dist || which == -1; which++) {
    const twc_dist *x = which >= 0 ? &c->spec->dist[which] : NULL;
    char label[64];
    dsum d;
    if (collect(c, which, &d) != 0) {
      release(&d);
      fputs("| (out of memory) |\n", f);
      return;
    }
    twc_dist_label(c->spec, which, label, sizeof label);
    if (x != NULL)
      fprintf(f, "| %s | %.3g | %.3g | %zu | ", label, x->at, x->duration, d.runs);
    else
      fprintf(f, "| %s | - | - | %zu | ", label, d.runs);
    ids(f, d.expect[0]);
    fputs(" | ", f);
    ids(f, d.expect[1]);
    fprintf(f, " | %zu of %zu | %zu of %zu | %zu | %zu |", d.detected, d.expecting, d.cleared, d.raised, d.stray,
            d.before);
    medians(f, d.lag, d.n_lag);
    medians(f, d.back, d.n_back);
    fprintf(f, " %.0f |", d.dropped);
    fprintf(f, " %.0f, %.0f, %.0f, %.0f (%zu runs) |\n", d.logged, d.lost, d.extra, d.doubled, d.compared);
    release(&d);
  }
}

static void jmedian(cJSON *o, const char *k, const double *v, size_t n)
{
  if (n > 0)
    cJSON_AddNumberToObject(o, k, twc__quantile(v, n, 0.5));
  else
    cJSON_AddNullToObject(o, k);
}

cJSON *twc__dds_json(const twc_campaign *c)
{
  cJSON *a = cJSON_CreateArray();
  for (int which = twc_dist_first(c->spec); a != NULL && (which < c->spec->n_dist || which == -1); which++) {
    cJSON *o = cJSON_CreateObject();
    char label[64];
    dsum d;
    if (collect(c, which, &d) == 0 && o != NULL) {
      twc_dist_label(c->spec, which, label, sizeof label);
      cJSON_AddStringToObject(o, "fault", label);
      cJSON_AddNumberToObject(o, "runs", (double)d.runs);
      cJSON_AddNumberToObject(o, "expecting", (double)d.expecting);
      cJSON_AddNumberToObject(o, "detected", (double)d.detected);
      cJSON_AddNumberToObject(o, "raised", (double)d.raised);
      cJSON_AddNumberToObject(o, "cleared", (double)d.cleared);
      cJSON_AddNumberToObject(o, "stray", (double)d.stray);
      cJSON_AddNumberToObject(o, "stale_before", (double)d.before);
      jmedian(o, "stale_plant_lag_median_s", d.lag[0], d.n_lag[0]);
      jmedian(o, "stale_twin_lag_median_s", d.lag[1], d.n_lag[1]);
      jmedian(o, "stale_plant_back_median_s", d.back[0], d.n_back[0]);
      jmedian(o, "stale_twin_back_median_s", d.back[1], d.n_back[1]);
      cJSON_AddNumberToObject(o, "compared", (double)d.compared);
      cJSON_AddNumberToObject(o, "logged", d.logged);
      cJSON_AddNumberToObject(o, "lost", d.lost);
      cJSON_AddNumberToObject(o, "extra", d.extra);
      cJSON_AddNumberToObject(o, "doubled", d.doubled);
      cJSON_AddNumberToObject(o, "dropped", d.dropped);
    }
    release(&d);
    cJSON_AddItemToArray(a, o);
  }
  return a;
}
