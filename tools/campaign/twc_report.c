/* twc_report: runs.csv, and the summary tables in JSON and Markdown. */
#define _POSIX_C_SOURCE 200809L
#include "twc_report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twc_report_internal.h"

/* ------------------------------------------------------------ runs.csv */

static void num(FILE *f, double x)
{
  if (isfinite(x))
    fprintf(f, ",%.9g", x);
  else
    fputs(",", f);
}

static void header(FILE *f)
{
  fputs("run,scenario,instance,rep,seed,rough_rms_m,slope_rad,speed_m_s,bumps,fault,sensor,index,magnitude,"
        "onset_s,duration_s,sweep_param,sweep_value,status,expected,detected,latency_s",
        f);
  for (int k = 0; k < TWMON_NKINDS; k++)
    fprintf(f, ",false_%s", twmon_kind_name(k));
  fputs(",nominal_s,imminent_caught,lead_cross_s,lead_inevitable_s,ttt_error", f);
  fputs(",disturbance,dist_at_s,dist_duration_s,expect_stale_plant,expect_stale_twin,dist_detected,dist_cleared,"
        "dist_stray",
        f);
  for (int i = 0; i < TWC_NOUT; i++)
    fprintf(f, ",%s", twc_out_name(i));
  fputs(",error\n", f);
}

static void expected_cell(FILE *f, uint32_t mask)
{
  int first = 1;
  fputc(',', f);
  for (int k = 0; k < TWMON_NKINDS; k++)
    if (mask & (1u << k)) {
      fprintf(f, "%s%s", first ? "" : "|", twmon_kind_name(k));
      first = 0;
    }
}

/* Vehicle ids of a mask (bit k: vehicle k) as "1|2"; NaN: empty. */
static void vehicles_cell(FILE *f, double mask)
{
  uint32_t m = isfinite(mask) ? (uint32_t)mask : 0;
  int first = 1;
  fputc(',', f);
  for (int k = 0; k < 32; k++)
    if (m & (1u << k)) {
      fprintf(f, "%s%d", first ? "" : "|", k);
      first = 0;
    }
}

static void flag(FILE *f, int v)
{
  fprintf(f, ",%s", v < 0 ? "" : v ? "1" : "0");
}

/* dds mode's columns of the run's network or process fault (empty in inproc). */
static void dist_cells(FILE *f, const twc_campaign *c, const twc_run *r, const twc_outcome *o, const twc_scores *sc)
{
  const twc_dist *d = r->dist >= 0 ? &c->spec->dist[r->dist] : NULL;
  char label[64];
  if (isnan(o->f[TWC_O_VEHICLES])) {
    fputs(",,,,,,,,", f);
    return;
  }
  twc_dist_label(c->spec, r->dist, label, sizeof label);
  fprintf(f, ",%s", label);
  num(f, d != NULL ? d->at : NAN), num(f, d != NULL ? d->duration : NAN);
  vehicles_cell(f, sc->dist_expect[0]), vehicles_cell(f, sc->dist_expect[1]);
  flag(f, sc->dist_detected), flag(f, sc->dist_cleared);
  vehicles_cell(f, sc->dist_stray);
}

static void row(FILE *f, const twc_campaign *c, size_t i)
{
  const twc_spec *s = c->spec;
  const twc_run *r = &c->runs[i];
  const twc_fault *ft = &s->fault[r->fault];
  const twc_outcome *o = &c->out[i];
  static const char *const STATUS[] = {"ok", "failed", "crashed"};
  twc_scores sc;
  twc_score_run(s, r, o, &sc);
  fprintf(f, "%zu,%s,%d,%d,%llu", r->index, s->scen[r->scen].label, r->instance, r->rep,
          (unsigned long long)r->seed);
  num(f, r->rough_rms), num(f, r->slope), num(f, r->speed);
  fprintf(f, ",%d,%s,%s,%d", r->bumps, twc_fault_name(ft->kind), ft->sensor >= 0 ? twp_sensor_name(ft->sensor) : "",
          ft->index);
  num(f, ft->mag[r->mag]), num(f, ft->onset[r->onset]), num(f, ft->duration);
  fprintf(f, ",%s", r->sweep >= 0 ? twc_sweep_name(s->sweep.param) : "");
  num(f, r->sweep >= 0 ? s->sweep.value[r->sweep] : NAN);
  fprintf(f, ",%s", STATUS[o->status]);
  expected_cell(f, sc.expected);
  fprintf(f, ",%s", sc.detected < 0 ? "" : sc.detected ? "1" : "0");
  num(f, sc.latency);
  for (int k = 0; k < TWMON_NKINDS; k++)
    fprintf(f, ",%u", (unsigned)sc.false_alerts[k]);
  num(f, sc.nominal_time);
  fprintf(f, ",%s", sc.imminent_caught < 0 ? "" : sc.imminent_caught ? "1" : "0");
  num(f, sc.lead_cross), num(f, sc.lead_inevitable), num(f, sc.ttt_error);
  dist_cells(f, c, r, o, &sc);
  for (int k = 0; k < TWC_NOUT; k++)
    if (k == TWC_O_STALE + TWC_S_VEHICLES || k == TWC_O_STALE + 4 + TWC_S_VEHICLES)
      vehicles_cell(f, o->f[k]);
    else
      num(f, o->f[k]);
  fprintf(f, ",%s\n", o->error);
}

static FILE *open_out(const char *dir, const char *name, char *path, size_t n, char *err, size_t errlen)
{
  FILE *f;
  snprintf(path, n, "%s/%s", dir, name);
  if ((f = fopen(path, "w")) == NULL)
    snprintf(err, errlen, "%s: %s", path, strerror(errno));
  return f;
}

static int close_out(FILE *f, const char *path, char *err, size_t errlen)
{
  int bad = ferror(f);
  if ((fclose(f) != 0) | bad) {
    snprintf(err, errlen, "%s: write failed", path);
    return TWB_EIO;
  }
  return 0;
}

int twc_report_runs(const twc_campaign *c, const char *dir, char *err, size_t errlen)
{
  char path[TWP_PATH_MAX + 32];
  FILE *f = open_out(dir, "runs.csv", path, sizeof path, err, errlen);
  if (f == NULL)
    return TWB_EIO;
  header(f);
  for (size_t i = 0; i < c->n; i++)
    if (c->have[i])
      row(f, c, i);
  return close_out(f, path, err, errlen);
}

/* ------------------------------------------------------------ aggregation */

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double twc__quantile(const double *v, size_t n, double q)
{
  size_t k;
  if (n == 0)
    return NAN;
  k = (size_t)ceil(q * (double)n);
  return v[k > 0 ? k - 1 : 0];
}

/* The group of run r: groups are laid out sweep-major, then fault entry, then magnitude. */
static size_t group_of(const twc_run *r, const size_t *fault_base, size_t per_sweep)
{
  return (size_t)(r->sweep < 0 ? 0 : r->sweep) * per_sweep + fault_base[r->fault] + (size_t)r->mag;
}

/* A tip-over's time to tip over its alert (f: its outcome), when scored. */
static void add_alert(twc__total *t, const double *f)
{
  if (!(f[TWC_O_ALERT_N] > 0.0))
    return;
  t->alert_n += (size_t)f[TWC_O_ALERT_N];
  t->alert_within += (size_t)f[TWC_O_ALERT_WITHIN];
  if (isfinite(f[TWC_O_ALERT_ERR]))
    t->alert_err[t->n_alert++] = f[TWC_O_ALERT_ERR];
}

static void add_run(const twc_campaign *c, size_t i, twc__group *g, twc__total *t)
{
  twc_scores sc;
  twc_score_run(c->spec, &c->runs[i], &c->out[i], &sc);
  g->runs++;
  if (c->out[i].status != TWC_OK)
    return;
  g->ok++;
  t->nominal_h += sc.nominal_time / 3600.0;
  for (int k = 0; k < TWMON_NKINDS; k++)
    t->false_n[k] += sc.false_alerts[k];
  if (sc.detected >= 0) {
    g->detectable++, t->detectable++;
    if (sc.detected) {
      g->lat[g->detected++] = sc.latency;
      t->detected++;
    }
  }
  if (sc.imminent_caught >= 0) {
    t->tipped++;
    if (sc.imminent_caught)
      t->lead_cross[t->caught++] = sc.lead_cross;
    if (isfinite(sc.lead_inevitable))
      t->lead_inev[t->n_inev++] = sc.lead_inevitable;
    if (isfinite(sc.ttt_error))
      t->ttt_err[t->n_ttt++] = fabs(sc.ttt_error);
    add_alert(t, c->out[i].f);
  }
}

static void summary_free(twc__summary *s)
{
  for (size_t i = 0; s->g != NULL && i < s->ng; i++)
    free(s->g[i].lat);
  for (int w = 0; s->t != NULL && w < s->nsweep; w++) {
    free(s->t[w].lead_cross);
    free(s->t[w].lead_inev);
    free(s->t[w].ttt_err);
    free(s->t[w].alert_err);
  }
  free(s->g);
  free(s->t);
}

static int summary_alloc(const twc_campaign *c, twc__summary *s, size_t *fault_base, size_t *per_sweep)
{
  const twc_spec *sp = c->spec;
  int bad = 0;
  *per_sweep = 0;
  for (int f = 0; f < sp->n_fault; f++) {
    fault_base[f] = *per_sweep;
    *per_sweep += (size_t)sp->fault[f].n_mag;
  }
  s->nsweep = sp->sweep.param >= 0 ? sp->sweep.n : 1;
  s->ng = *per_sweep * (size_t)s->nsweep;
  s->g = calloc(s->ng, sizeof *s->g);
  s->t = calloc((size_t)s->nsweep, sizeof *s->t);
  if (s->g == NULL || s->t == NULL)
    return TWB_ENOMEM;
  for (size_t i = 0; i < s->ng; i++)
    bad |= (s->g[i].lat = calloc(c->n ? c->n : 1, sizeof(double))) == NULL;
  for (int w = 0; w < s->nsweep; w++) {
    bad |= (s->t[w].lead_cross = calloc(c->n ? c->n : 1, sizeof(double))) == NULL;
    bad |= (s->t[w].lead_inev = calloc(c->n ? c->n : 1, sizeof(double))) == NULL;
    bad |= (s->t[w].ttt_err = calloc(c->n ? c->n : 1, sizeof(double))) == NULL;
    bad |= (s->t[w].alert_err = calloc(c->n ? c->n : 1, sizeof(double))) == NULL;
  }
  return bad ? TWB_ENOMEM : 0;
}

static int summarise(const twc_campaign *c, twc__summary *s)
{
  size_t fault_base[TWC_MAX_FAULTS], per_sweep;
  int rc;
  memset(s, 0, sizeof *s);
  if ((rc = summary_alloc(c, s, fault_base, &per_sweep)) != 0)
    return rc;
  for (size_t i = 0; i < c->n; i++) {
    const twc_run *r = &c->runs[i];
    twc__group *g = &s->g[group_of(r, fault_base, per_sweep)];
    g->fault = r->fault, g->mag = r->mag, g->sweep = r->sweep;
    if (c->have[i])
      add_run(c, i, g, &s->t[r->sweep < 0 ? 0 : r->sweep]);
  }
  for (size_t i = 0; i < s->ng; i++) {
    twc__group *g = &s->g[i];
    qsort(g->lat, g->detected, sizeof(double), cmp_double);
    g->lat_median = twc__quantile(g->lat, g->detected, 0.5);
    g->lat_p95 = twc__quantile(g->lat, g->detected, 0.95);
  }
  for (int w = 0; w < s->nsweep; w++) {
    qsort(s->t[w].lead_cross, s->t[w].caught, sizeof(double), cmp_double);
    qsort(s->t[w].lead_inev, s->t[w].n_inev, sizeof(double), cmp_double);
    qsort(s->t[w].ttt_err, s->t[w].n_ttt, sizeof(double), cmp_double);
    qsort(s->t[w].alert_err, s->t[w].n_alert, sizeof(double), cmp_double);
  }
  return 0;
}

/* ------------------------------------------------------------ summary.json */

static void jnum(cJSON *o, const char *k, double x)
{
  if (isfinite(x))
    cJSON_AddNumberToObject(o, k, x);
  else
    cJSON_AddNullToObject(o, k);
}

static double ratio(size_t a, size_t b)
{
  return b ? (double)a / (double)b : NAN;
}

static cJSON *group_json(const twc_spec *sp, const twc__group *g)
{
  const twc_fault *ft = &sp->fault[g->fault];
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "fault", twc_fault_name(ft->kind));
  if (ft->sensor >= 0)
    cJSON_AddStringToObject(o, "sensor", twp_sensor_name(ft->sensor));
  cJSON_AddNumberToObject(o, "entry", g->fault);
  jnum(o, "magnitude", ft->mag[g->mag]);
  if (g->sweep >= 0)
    jnum(o, "sweep_value", sp->sweep.value[g->sweep]);
  cJSON_AddNumberToObject(o, "runs", (double)g->runs);
  cJSON_AddNumberToObject(o, "scored", (double)g->ok);
  cJSON_AddNumberToObject(o, "detectable", (double)g->detectable);
  cJSON_AddNumberToObject(o, "detected", (double)g->detected);
  jnum(o, "recall", ratio(g->detected, g->detectable));
  jnum(o, "latency_median_s", g->lat_median);
  jnum(o, "latency_p95_s", g->lat_p95);
  return o;
}

/* How many of the n sorted values are at most bound. */
static size_t within(const double *v, size_t n, double bound)
{
  size_t k = 0;
  while (k < n && v[k] <= bound)
    k++;
  return k;
}

static cJSON *total_json(const twc_spec *sp, const twc__total *t, int w)
{
  cJSON *o = cJSON_CreateObject(), *fa = cJSON_AddObjectToObject(o, "false_alarms_per_vehicle_hour"),
        *fn = cJSON_AddObjectToObject(o, "false_alarms");
  if (sp->sweep.param >= 0) {
    cJSON_AddStringToObject(o, "sweep_param", twc_sweep_name(sp->sweep.param));
    jnum(o, "sweep_value", sp->sweep.value[w]);
  }
  jnum(o, "nominal_vehicle_hours", t->nominal_h);
  for (int k = 0; k < TWMON_NKINDS; k++) {
    cJSON_AddNumberToObject(fn, twmon_kind_name(k), (double)t->false_n[k]);
    jnum(fa, twmon_kind_name(k), t->nominal_h > 0 ? (double)t->false_n[k] / t->nominal_h : NAN);
  }
  jnum(o, "recall_pooled", ratio(t->detected, t->detectable));
  cJSON_AddNumberToObject(o, "tipovers", (double)t->tipped);
  cJSON_AddNumberToObject(o, "tipovers_with_imminent", (double)t->caught);
  jnum(o, "lead_cross_min_s", twc__quantile(t->lead_cross, t->caught, 0.0));
  jnum(o, "lead_cross_p5_s", twc__quantile(t->lead_cross, t->caught, 0.05));
  jnum(o, "lead_cross_median_s", twc__quantile(t->lead_cross, t->caught, 0.5));
  jnum(o, "lead_inevitable_min_s", twc__quantile(t->lead_inev, t->n_inev, 0.0));
  jnum(o, "lead_inevitable_median_s", twc__quantile(t->lead_inev, t->n_inev, 0.5));
  cJSON_AddNumberToObject(o, "ttt_scored", (double)t->n_ttt);
  cJSON_AddNumberToObject(o, "ttt_within_25pct", (double)within(t->ttt_err, t->n_ttt, 0.25));
  jnum(o, "ttt_error_median", twc__quantile(t->ttt_err, t->n_ttt, 0.5));
  jnum(o, "ttt_error_max", twc__quantile(t->ttt_err, t->n_ttt, 1.0));
  cJSON_AddNumberToObject(o, "alert_estimates", (double)t->alert_n);
  cJSON_AddNumberToObject(o, "alert_ttt_within_25pct", (double)t->alert_within);
  jnum(o, "alert_ttt_error_median", twc__quantile(t->alert_err, t->n_alert, 0.5));
  return o;
}

static int write_json(const twc_campaign *c, const twc__summary *s, const char *dir, char *err, size_t errlen)
{
  cJSON *o = cJSON_CreateObject(), *g = cJSON_AddArrayToObject(o, "groups"), *t;
  char path[TWP_PATH_MAX + 32], *text;
  FILE *f;
  cJSON_AddStringToObject(o, "campaign", c->spec->name);
  cJSON_AddStringToObject(o, "spec", c->spec->path);
  cJSON_AddStringToObject(o, "version", twb_cli_version_string());
  cJSON_AddStringToObject(o, "mode", c->dds ? "dds" : "inproc");
  cJSON_AddNumberToObject(o, "seed", (double)c->spec->seed);
  cJSON_AddNumberToObject(o, "runs", (double)c->n);
  cJSON_AddNumberToObject(o, "done", (double)c->st.done);
  cJSON_AddNumberToObject(o, "failed", (double)c->st.failed);
  cJSON_AddBoolToObject(o, "stopped", c->st.stopped);
  cJSON_AddNumberToObject(o, "jobs", c->jobs);
  jnum(o, "wall_s", c->st.wall);
  for (size_t i = 0; i < s->ng; i++)
    cJSON_AddItemToArray(g, group_json(c->spec, &s->g[i]));
  t = cJSON_AddArrayToObject(o, "totals");
  for (int w = 0; w < s->nsweep; w++)
    cJSON_AddItemToArray(t, total_json(c->spec, &s->t[w], w));
  if (c->dds)
    cJSON_AddItemToObject(o, "disturbances", twc__dds_json(c));
  text = cJSON_Print(o);
  cJSON_Delete(o);
  if (text == NULL) {
    snprintf(err, errlen, "out of memory writing summary.json");
    return TWB_ENOMEM;
  }
  if ((f = open_out(dir, "summary.json", path, sizeof path, err, errlen)) != NULL)
    fprintf(f, "%s\n", text);
  free(text);
  return f == NULL ? TWB_EIO : close_out(f, path, err, errlen);
}

/* ------------------------------------------------------------ summary.md */

/* A cell " | x" with prec decimals (prec < 0: 4 significant digits) and a suffix; "-" for NaN. */
static void md_cell(FILE *f, double x, int prec, const char *suffix)
{
  fputs(" | ", f);
  if (!isfinite(x))
    fputs("-", f);
  else if (prec < 0)
    fprintf(f, "%.4g%s", x, suffix);
  else
    fprintf(f, "%.*f%s", prec, x, suffix);
}

static void md_groups(FILE *f, const twc_campaign *c, const twc__summary *s)
{
  const twc_spec *sp = c->spec;
  fprintf(f, "## Detection by fault and magnitude\n\n| fault | magnitude (SI) |%s runs | detectable | detected "
             "| recall | latency median (s) | latency p95 (s) |\n|---|---|%s---|---|---|---|---|---|\n",
          sp->sweep.param >= 0 ? " sweep |" : "", sp->sweep.param >= 0 ? "---|" : "");
  for (size_t i = 0; i < s->ng; i++) {
    const twc__group *g = &s->g[i];
    const twc_fault *ft = &sp->fault[g->fault];
    fprintf(f, "| %s%s%s", twc_fault_name(ft->kind), ft->sensor >= 0 ? " " : "",
            ft->sensor >= 0 ? twp_sensor_name(ft->sensor) : "");
    md_cell(f, ft->mag[g->mag], -1, "");
    if (sp->sweep.param >= 0)
      md_cell(f, sp->sweep.value[g->sweep], -1, "");
    fprintf(f, " | %zu | %zu | %zu", g->runs, g->detectable, g->detected);
    if (g->detectable == 0 && twc_expected(ft) == 0 && ft->kind != TWC_NOFAULT)
      fputs(" | undetectable", f);
    else
      md_cell(f, 100.0 * ratio(g->detected, g->detectable), 1, " %");
    md_cell(f, g->lat_median, 3, "");
    md_cell(f, g->lat_p95, 3, "");
    fputs(" |\n", f);
  }
}

/* A cell " a / b |" (s, 3 decimals); " - |" when there is nothing. */
static void md_pair(FILE *f, double a, double b)
{
  if (isfinite(a) && isfinite(b))
    fprintf(f, " %.3f / %.3f |", a, b);
  else
    fputs(" - |", f);
}

/* A cell " x |" (3 decimals); " - |" when there is nothing. */
static void md_num(FILE *f, double x)
{
  if (isfinite(x))
    fprintf(f, " %+.3f |", x);
  else
    fputs(" - |", f);
}

static void md_totals(FILE *f, const twc_campaign *c, const twc__summary *s)
{
  const twc_spec *sp = c->spec;
  fputs("\n## False alarms (per vehicle-hour of fault-free driving) and tip-overs\n\n|", f);
  if (sp->sweep.param >= 0)
    fprintf(f, " %s |", twc_sweep_name(sp->sweep.param));
  fputs(" vehicle-hours |", f);
  for (int k = 0; k < TWMON_NKINDS; k++)
    fprintf(f, " %s |", twmon_kind_name(k));
  fputs(" pooled recall | tip-overs | with TIP_IMMINENT | lead before crossing min / median (s) | "
        "lead before inevitable min / median (s) | time to tip within 25 % | its error median / max | "
        "from then to the crossing: estimates within 25 % | their error, median of the tip-overs |\n|",
        f);
  for (int k = 0; k < TWMON_NKINDS + 10 + (sp->sweep.param >= 0); k++)
    fputs("---|", f);
  for (int w = 0; w < s->nsweep; w++) {
    const twc__total *t = &s->t[w];
    fputs("\n|", f);
    if (sp->sweep.param >= 0)
      fprintf(f, " %.4g |", sp->sweep.value[w]);
    fprintf(f, " %.3f |", t->nominal_h);
    for (int k = 0; k < TWMON_NKINDS; k++)
      fprintf(f, " %zu (%.2f/h) |", t->false_n[k], t->nominal_h > 0 ? (double)t->false_n[k] / t->nominal_h : 0.0);
    if (t->detectable)
      fprintf(f, " %.1f %% |", 100.0 * ratio(t->detected, t->detectable));
    else
      fputs(" - |", f);
    fprintf(f, " %zu | %zu |", t->tipped, t->caught);
    md_pair(f, twc__quantile(t->lead_cross, t->caught, 0.0), twc__quantile(t->lead_cross, t->caught, 0.5));
    md_pair(f, twc__quantile(t->lead_inev, t->n_inev, 0.0), twc__quantile(t->lead_inev, t->n_inev, 0.5));
    fprintf(f, " %zu of %zu |", within(t->ttt_err, t->n_ttt, 0.25), t->n_ttt);
    md_pair(f, twc__quantile(t->ttt_err, t->n_ttt, 0.5), twc__quantile(t->ttt_err, t->n_ttt, 1.0));
    if (t->alert_n > 0)
      fprintf(f, " %zu of %zu |", t->alert_within, t->alert_n);
    else
      fputs(" - |", f);
    md_num(f, twc__quantile(t->alert_err, t->n_alert, 0.5));
  }
  fputs("\n", f);
}

static int write_md(const twc_campaign *c, const twc__summary *s, const char *dir, char *err, size_t errlen)
{
  char path[TWP_PATH_MAX + 32];
  FILE *f = open_out(dir, "summary.md", path, sizeof path, err, errlen);
  if (f == NULL)
    return TWB_EIO;
  fprintf(f, "# Campaign %s\n\nSpec `%s`, seed %llu, tiltwin %s, %s mode: %zu of %zu runs done (%zu failed)%s "
             "in %.1f s on %d workers.\n\n",
          c->spec->name, c->spec->path, (unsigned long long)c->spec->seed, twb_cli_version_string(),
          c->dds ? "dds" : "inproc", c->st.done, c->n, c->st.failed, c->st.stopped ? ", stopped early" : "", c->st.wall,
          c->jobs);
  md_groups(f, c, s);
  md_totals(f, c, s);
  if (c->dds)
    twc__dds_md(f, c);
  return close_out(f, path, err, errlen);
}

/* A copy of the spec as it was read, beside the results. */
static int copy_spec(const twc_campaign *c, const char *dir, char *err, size_t errlen)
{
  char path[TWP_PATH_MAX + 32], buf[8192];
  FILE *in = fopen(c->spec->path, "rb"), *out;
  size_t n;
  if (in == NULL) {
    snprintf(err, errlen, "%s: %s", c->spec->path, strerror(errno));
    return TWB_EIO;
  }
  if ((out = open_out(dir, "spec.json", path, sizeof path, err, errlen)) == NULL) {
    fclose(in);
    return TWB_EIO;
  }
  while ((n = fread(buf, 1, sizeof buf, in)) > 0)
    fwrite(buf, 1, n, out);
  fclose(in);
  return close_out(out, path, err, errlen);
}

int twc_report_summary(const twc_campaign *c, const char *dir, int plots, char *err, size_t errlen)
{
  twc__summary s;
  int rc = summarise(c, &s);
  if (rc != 0)
    snprintf(err, errlen, "out of memory summarising");
  if (rc == 0)
    rc = write_json(c, &s, dir, err, errlen);
  if (rc == 0)
    rc = write_md(c, &s, dir, err, errlen);
  if (rc == 0)
    rc = copy_spec(c, dir, err, errlen);
  if (rc == 0 && plots)
    rc = twc__figures(c, &s, dir, err, errlen);
  summary_free(&s);
  return rc;
}
