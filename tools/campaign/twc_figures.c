/* twc_figures: recall against magnitude per fault, the distribution of
 * detection latencies, and a ROC curve when a threshold is swept; data as
 * CSV under figures/, drawn by gnuplot through reproduce/'s trp_plot. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "trp_plot.h"
#include "twb_error.h"
#include "twc_report_internal.h"

#define MAX_FIG (TWC_MAX_FAULTS + 2)

typedef struct fctx {
  const twc_campaign *c;
  const twc__summary *s;
  const char *dir;
  trp_figure fig[MAX_FIG];
  int nfig;
  char names[MAX_FIG][TRP_PLOT_MAXCURVES][3][96]; /* csv, title, png of each curve */
  char *err;
  size_t errlen;
} fctx;

static const char *fault_label(const twc_spec *sp, int f, char *buf, size_t n)
{
  const twc_fault *ft = &sp->fault[f];
  snprintf(buf, n, "%s%s%s (entry %d)", twc_fault_name(ft->kind), ft->sensor >= 0 ? " " : "",
           ft->sensor >= 0 ? twp_sensor_name(ft->sensor) : "", f);
  return buf;
}

static int csv(fctx *x, const char *rel, const char *head, const double *a, const double *b, int n)
{
  char path[TWP_PATH_MAX + 64];
  const double *col[2] = {a, b};
  snprintf(path, sizeof path, "%s/%s", x->dir, rel);
  return trp_csv_write(path, head, 2, col, n, x->err, x->errlen) == 0 ? 0 : TWB_EIO;
}

/* recall_F.png: recall of fault entry f at each magnitude (first sweep value). */
static int recall_figure(fctx *x, int f)
{
  const twc_fault *ft = &x->c->spec->fault[f];
  double mag[TWC_MAX_VALUES], rec[TWC_MAX_VALUES];
  trp_figure *g = &x->fig[x->nfig];
  char(*nm)[96] = x->names[x->nfig][0];
  int n = 0;
  for (size_t i = 0; i < x->s->ng; i++) {
    const twc__group *gr = &x->s->g[i];
    if (gr->fault == f && gr->sweep <= 0 && gr->detectable > 0) {
      mag[n] = ft->mag[gr->mag];
      rec[n++] = (double)gr->detected / (double)gr->detectable;
    }
  }
  if (n < 2)
    return 0;
  snprintf(nm[0], 96, "figures/recall_%d.csv", f);
  fault_label(x->c->spec, f, nm[1], 96);
  snprintf(nm[2], 96, "recall_%d.png", f);
  *g = (trp_figure){.png = nm[2], .title = nm[1], .xlabel = "magnitude (SI unit of the fault)",
                    .ylabel = "recall (1)", .xmin = NAN, .xmax = NAN, .n = 1};
  g->curve[0] = (trp_curve){.csv = nm[0], .xcol = 1, .ycol = 2, .title = "recall", .colour = 1};
  x->nfig++;
  return csv(x, nm[0], "magnitude,recall", mag, rec, n);
}

/* latency.png: the empirical distribution of detection latencies per fault entry. */
static int latency_figure(fctx *x)
{
  trp_figure *g = &x->fig[x->nfig];
  *g = (trp_figure){.png = "latency.png", .title = "detection latency (all magnitudes)",
                    .xlabel = "latency from the start of the fault (s)", .ylabel = "share of detections (1)",
                    .xmin = NAN, .xmax = NAN};
  for (int f = 0; f < x->c->spec->n_fault && g->n < TRP_PLOT_MAXCURVES; f++) {
    char(*nm)[96] = x->names[x->nfig][g->n];
    double *lat = NULL, *share = NULL;
    size_t n = 0;
    int rc;
    for (size_t i = 0; i < x->s->ng; i++)
      n += x->s->g[i].fault == f && x->s->g[i].sweep <= 0 ? x->s->g[i].detected : 0;
    if (n == 0)
      continue;
    if ((lat = malloc(n * sizeof *lat)) == NULL || (share = malloc(n * sizeof *share)) == NULL) {
      free(lat);
      snprintf(x->err, x->errlen, "out of memory drawing latencies");
      return TWB_ENOMEM;
    }
    n = 0;
    for (size_t i = 0; i < x->s->ng; i++)
      for (size_t k = 0; x->s->g[i].fault == f && x->s->g[i].sweep <= 0 && k < x->s->g[i].detected; k++)
        lat[n++] = x->s->g[i].lat[k];
    for (size_t k = 1; k < n; k++) /* insertion sort: groups are sorted each, merged here */
      for (size_t j = k; j > 0 && lat[j - 1] > lat[j]; j--) {
        double t = lat[j];
        lat[j] = lat[j - 1], lat[j - 1] = t;
      }
    for (size_t k = 0; k < n; k++)
      share[k] = (double)(k + 1) / (double)n;
    snprintf(nm[0], 96, "figures/latency_%d.csv", f);
    fault_label(x->c->spec, f, nm[1], 96);
    g->curve[g->n] = (trp_curve){.csv = nm[0], .xcol = 1, .ycol = 2, .title = nm[1], .colour = g->n};
    g->n++;
    rc = csv(x, nm[0], "latency_s,share", lat, share, (int)n);
    free(lat);
    free(share);
    if (rc != 0)
      return rc;
  }
  x->nfig += g->n > 0;
  return 0;
}

/* roc.png: pooled recall against false alarms per vehicle-hour, one point per swept value. */
static int roc_figure(fctx *x)
{
  const twc_spec *sp = x->c->spec;
  double fa[TWC_MAX_VALUES], rec[TWC_MAX_VALUES];
  trp_figure *g = &x->fig[x->nfig];
  char(*nm)[96] = x->names[x->nfig][0];
  if (sp->sweep.param < 0)
    return 0;
  for (int w = 0; w < x->s->nsweep; w++) {
    const twc__total *t = &x->s->t[w];
    size_t all = 0;
    for (int k = 0; k < TWMON_NKINDS; k++)
      all += t->false_n[k];
    fa[w] = t->nominal_h > 0 ? (double)all / t->nominal_h : NAN;
    rec[w] = t->detectable ? (double)t->detected / (double)t->detectable : NAN;
  }
  snprintf(nm[0], 96, "figures/roc.csv");
  snprintf(nm[1], 96, "ROC: %s swept", twc_sweep_name(sp->sweep.param));
  *g = (trp_figure){.png = "roc.png", .title = nm[1], .xlabel = "false alarms per vehicle-hour (all kinds)",
                    .ylabel = "recall, detectable faults pooled (1)", .xmin = NAN, .xmax = NAN, .n = 1};
  g->curve[0] = (trp_curve){.csv = nm[0], .xcol = 1, .ycol = 2, .title = twc_sweep_name(sp->sweep.param)};
  x->nfig++;
  return csv(x, nm[0], "false_per_hour,recall", fa, rec, x->s->nsweep);
}

static int script(fctx *x)
{
  char path[TWP_PATH_MAX + 32];
  FILE *f;
  int rc;
  snprintf(path, sizeof path, "%s/figures.gp", x->dir);
  if ((f = fopen(path, "w")) == NULL) {
    snprintf(x->err, x->errlen, "%s: %s", path, strerror(errno));
    return TWB_EIO;
  }
  rc = trp_plot_script(f, x->fig, x->nfig);
  if ((fclose(f) != 0) | (rc != 0)) {
    snprintf(x->err, x->errlen, "%s: write failed", path);
    return TWB_EIO;
  }
  return trp_plot_run(x->dir, "figures.gp", x->err, x->errlen) == 0 ? 0 : TWB_EIO;
}

int twc__figures(const twc_campaign *c, const twc__summary *s, const char *dir, char *err, size_t errlen)
{
  fctx *x = calloc(1, sizeof *x);
  char sub[TWP_PATH_MAX + 16];
  int rc = 0;
  if (x == NULL) {
    snprintf(err, errlen, "out of memory drawing figures");
    return TWB_ENOMEM;
  }
  x->c = c, x->s = s, x->dir = dir, x->err = err, x->errlen = errlen;
  snprintf(sub, sizeof sub, "%s/figures", dir);
  if (mkdir(sub, 0777) != 0 && errno != EEXIST) {
    snprintf(err, errlen, "%s: %s", sub, strerror(errno));
    rc = TWB_EIO;
  }
  for (int f = 0; f < c->spec->n_fault && rc == 0; f++)
    rc = recall_figure(x, f);
  if (rc == 0)
    rc = latency_figure(x);
  if (rc == 0)
    rc = roc_figure(x);
  if (rc == 0 && x->nfig > 0)
    rc = script(x);
  free(x);
  return rc;
}
