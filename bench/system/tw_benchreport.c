/* tw_benchreport: turns the system benchmark's results (JSON lines written by
 * bench_system.sh: fleet runs, alert runs, ddsperf reports, ddsperf's
 * subscriber CPU per sample) into the table
 * of medians, checks whether one fleet size kept up, or cuts the twin's
 * counters down to tw_loadgen's measured window.
 *   tw_benchreport table RESULTS.jsonl
 *   tw_benchreport check RESULTS.jsonl N [TWIN_CONFIG]
 *     (exit 0: every run of N, of that twin configuration, kept up; 1: not)
 *   tw_benchreport window TWIN_STATS... LOADGEN.json
 *     TWIN_STATS: counters lines of tiltwin-twin --stats-every (or
 *     tw_nulltwin's), each stamped with its "t_s" and the process's "cpu_s";
 *     one file per twin of a sharded fleet, added up; prints the counters'
 *     growth from the last line at or before the window's start to the
 *     first at or after its end, as JSON
 *     ({"skipped":..,"samples":..,"estimates":..,["cpu_s":..,]"from_s":..,"to_s":..}:
 *     cpu_s when the lines carry it), or null.
 * Exit 2 on a bad file or argument. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "lg_stats.h"
#include "twb_cli.h"

#define PROG "tw_benchreport"

#define MAX_RUNS 256
#define MAX_FLEETS 64
#define KEEP_RATIO 0.99 /* estimates per state sent that count as keeping up */
#define RATE_RATIO 0.99 /* states/s tw_loadgen sent over the nominal vehicles x rate that count as delivered */
/* ddsperf's four round trips: listener / waitset, as fast as it goes / paced
 * at the alert runs' 100 Hz (a process that sleeps between samples wakes
 * slower than one kept busy; the paced ones are the like-for-like reference
 * for a single vehicle's alert). */
#define NPING 4
#define PING_WAITSET_PACED 3

static const char *const KIND_NAMES[] = {"TIP_WARNING", "TIP_IMMINENT", "DIVERGENCE"}; /* the kinds tw_loadgen times */
#define NKINDS (sizeof KIND_NAMES / sizeof KIND_NAMES[0])

#define MAX_GROUPS 4 /* alert measurements with different monitor settings */
#define MAX_SERIES 8 /* the twin's configurations in one results file (bench_system.sh has 7) */

/* The alert runs of one monitor setting (where its log lives). */
typedef struct alert_group {
  char label[64];
  double runs; /* replays per tw_loadgen process */
  /* us, one per run that raised the kind: state -> alert, state -> estimate, twin's compute */
  double lat[NKINDS][MAX_RUNS], est[NKINDS][MAX_RUNS], comp[NKINDS][MAX_RUNS];
  size_t nlat[NKINDS], nest[NKINDS], ncomp[NKINDS];
  double fsync_us; /* us, one fsync'ed append where the alert log lives, alone (median; NAN: not measured) */
} alert_group;

/* Everything the table needs from one fleet run. */
typedef struct fleet_run {
  double vehicles, ratio, lat_med, lat_p99, skipped, samples, twin_cpu, twin_wall, lg_cpu, late, send_rate, busy;
  double nominal_rate;   /* states/s tw_loadgen was to send: vehicles x its rate per vehicle */
  double write_errors;   /* tw_loadgen's failed writes */
  double skipped_window; /* the twin's skipped counter over tw_loadgen's window (NAN: unknown) */
  double us_window;      /* us, the twin's CPU time per sample over the window (NAN: unknown) */
  int series;            /* index of the twin's DDS configuration label */
  double ns[4]; /* validate, estimate, margins, predict: ns per sample */
  double rss_kib; /* the twins' resident memory at the end of the load (NAN: unknown) */
  int ok;       /* the loadgen finished and the twin printed its counters */
} fleet_run;

/* ddsperf's subscriber runs of one packing: per run us of its CPU per
 * sample, of its publisher's, samples/s received, lost, samples per
 * datagram; the runs' samples/s asked and bytes each. */
enum { SUB_SINGLE, SUB_DDSPERF, NSUB };
typedef struct sub_group {
  double us[MAX_RUNS], pub_us[MAX_RUNS], rate[MAX_RUNS], lost[MAX_RUNS], per_dgram[MAX_RUNS];
  size_t n;
  double asked, size;
} sub_group;

typedef struct results {
  fleet_run fleet[MAX_RUNS];
  size_t nfleet;
  char series[MAX_SERIES][64]; /* the twin's DDS configuration of each fleet series */
  bool series_full_said;        /* a configuration beyond MAX_SERIES was reported */
  int nseries;
  /* us, one per ddsperf one-second report; [mode + 2 paced]: mode 0 listener
   * (the default), 1 waitset; paced 0 as fast as it goes, 1 at PACED_RATE */
  double ping_p50[NPING][MAX_RUNS], ping_p99[NPING][MAX_RUNS];
  size_t nping[NPING];
  double ping_size;
  alert_group alert[MAX_GROUPS];
  size_t nalert_groups;
  double window_s;                    /* s, the fleet runs' measured window */
  /* ddsperf's subscriber alone (bench_system.sh ddsperf_sub), one group
   * per packing (SUB_SINGLE, SUB_DDSPERF) */
  sub_group sub[NSUB];
  char load_start[64], load_end[64];  /* /proc/loadavg before and after */
} results;

static double num(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The series with this label, or -1 (never made here: a report only). */
static int find_series(const results *r, const char *label)
{
  for (int i = 0; i < r->nseries; i++)
    if (strcmp(r->series[i], label) == 0)
      return i;
  return -1;
}

/* The series with this label, made when new; -1 (said once on stderr) when
 * MAX_SERIES are made already: that configuration's runs are left out
 * rather than added into another's medians. */
static int series_of(results *r, const char *label)
{
  int s = find_series(r, label);
  if (s >= 0)
    return s;
  if (r->nseries == MAX_SERIES) {
    if (!r->series_full_said)
      fprintf(stderr, PROG ": more than %d twin configurations: '%s' and any after it left out\n", MAX_SERIES, label);
    r->series_full_said = true;
    return -1;
  }
  snprintf(r->series[r->nseries], sizeof r->series[0], "%s", label);
  return r->nseries++;
}

static void take_fleet(results *r, const cJSON *o)
{
  const cJSON *label = cJSON_GetObjectItemCaseSensitive(o, "twin_config");
  const cJSON *lg = cJSON_GetObjectItemCaseSensitive(o, "loadgen"), *tw = cJSON_GetObjectItemCaseSensitive(o, "twin");
  const cJSON *tw2 = cJSON_GetObjectItemCaseSensitive(o, "twin2");
  static const char *const stage[4] = {"ns_validate", "ns_estimate", "ns_margins", "ns_predict"};
  fleet_run *f;
  int series = series_of(r, cJSON_IsString(label) ? label->valuestring : "default");
  if (r->nfleet == MAX_RUNS || series < 0)
    return;
  f = &r->fleet[r->nfleet++];
  f->series = series;
  f->vehicles = num(o, "vehicles");
  f->twin_cpu = num(o, "twin_cpu_s");
  f->twin_wall = num(o, "twin_wall_s");
  f->busy = num(o, "machine_busy");
  f->send_rate = num(lg, "send_rate_hz");
  f->nominal_rate = num(lg, "vehicles") * num(lg, "rate_hz");
  f->write_errors = num(lg, "write_errors");
  f->ok = cJSON_IsObject(lg) && cJSON_IsObject(tw);
  f->ratio = num(lg, "ratio");
  f->lat_med = num(lg, "lat_median_us");
  f->lat_p99 = num(lg, "lat_p99_us");
  f->lg_cpu = num(lg, "loadgen_cpu_share");
  f->late = num(lg, "late_writes");
  if (isfinite(num(lg, "window_s")))
    r->window_s = num(lg, "window_s");
  f->rss_kib = num(o, "twin_rss_kib");
  f->skipped = num(tw, "skipped");
  f->skipped_window = num(cJSON_GetObjectItemCaseSensitive(o, "twin_window"), "skipped");
  f->us_window = 1e6 * num(cJSON_GetObjectItemCaseSensitive(o, "twin_window"), "cpu_s") /
                 num(cJSON_GetObjectItemCaseSensitive(o, "twin_window"), "samples");
  f->samples = num(tw, "samples");
  for (int k = 0; k < 4; k++)
    f->ns[k] = num(tw, stage[k]);
  if (cJSON_IsObject(tw2)) { /* a second shard: the fleet's counters are both twins' */
    f->skipped += num(tw2, "skipped");
    f->samples += num(tw2, "samples");
    for (int k = 0; k < 4; k++)
      f->ns[k] += num(tw2, stage[k]);
  }
  for (int k = 0; k < 4; k++)
    f->ns[k] /= f->samples;
  f->ok = f->ok && isfinite(f->ratio) && isfinite(f->skipped) && f->samples > 0;
}

/* Appends the numbers of array `key` of o to v[*n] (at most MAX_RUNS). */
static void append_array(const cJSON *o, const char *key, double *v, size_t *n)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key), *x;
  cJSON_ArrayForEach(x, a)
    if (cJSON_IsNumber(x) && *n < MAX_RUNS)
      v[(*n)++] = x->valuedouble;
}

/* The group with this label, made when new; NULL when there are too many. */
static alert_group *group_of(results *r, const char *label)
{
  for (size_t i = 0; i < r->nalert_groups; i++)
    if (strcmp(r->alert[i].label, label) == 0)
      return &r->alert[i];
  if (r->nalert_groups == MAX_GROUPS)
    return NULL;
  alert_group *g = &r->alert[r->nalert_groups++];
  snprintf(g->label, sizeof g->label, "%s", label);
  g->fsync_us = NAN;
  return g;
}

/* The fsync probe of an alert group's log directory (bench_system.sh fsync_probe). */
static void take_fsync(results *r, const cJSON *o)
{
  const cJSON *label = cJSON_GetObjectItemCaseSensitive(o, "log");
  alert_group *g = group_of(r, cJSON_IsString(label) ? label->valuestring : "?");
  if (g != NULL)
    g->fsync_us = num(o, "p50_us");
}

static void take_alert(results *r, const cJSON *o)
{
  const cJSON *kinds = cJSON_GetObjectItemCaseSensitive(o, "kinds"), *k;
  const cJSON *label = cJSON_GetObjectItemCaseSensitive(o, "log");
  alert_group *g = group_of(r, cJSON_IsString(label) ? label->valuestring : "?");
  if (g == NULL)
    return;
  g->runs = num(o, "runs");
  cJSON_ArrayForEach(k, kinds) {
    double kind = num(k, "kind");
    if (!(kind >= 0 && kind < NKINDS))
      continue;
    size_t i = (size_t)kind;
    append_array(k, "lat_us", g->lat[i], &g->nlat[i]);
    append_array(k, "est_lat_us", g->est[i], &g->nest[i]);
    append_array(k, "compute_us", g->comp[i], &g->ncomp[i]);
  }
}

static void take_ping(results *r, const cJSON *o)
{
  const cJSON *mode = cJSON_GetObjectItemCaseSensitive(o, "mode"), *rate = cJSON_GetObjectItemCaseSensitive(o, "rate");
  int m = (cJSON_IsString(mode) && strcmp(mode->valuestring, "waitset") == 0) +
          2 * (cJSON_IsString(rate) && strcmp(rate->valuestring, "max") != 0);
  size_t i = r->nping[m];
  if (i == MAX_RUNS)
    return;
  r->ping_p50[m][i] = num(o, "p50_us");
  r->ping_p99[m][i] = num(o, "p99_us");
  r->ping_size = num(o, "size");
  if (isfinite(r->ping_p50[m][i]) && isfinite(r->ping_p99[m][i]))
    r->nping[m]++;
}

/* A run without "packing" (results of a bench_system.sh that did not yet
 * measure one datagram per sample) is ddsperf's own packing. */
static void take_sub(results *r, const cJSON *o)
{
  const cJSON *p = cJSON_GetObjectItemCaseSensitive(o, "packing");
  sub_group *g = &r->sub[cJSON_IsString(p) && strcmp(p->valuestring, "single") == 0 ? SUB_SINGLE : SUB_DDSPERF];
  size_t i = g->n;
  if (i == MAX_RUNS || !isfinite(num(o, "us_per_sample")))
    return;
  g->us[i] = num(o, "us_per_sample");
  g->pub_us[i] = num(o, "pub_us_per_sample");
  g->rate[i] = num(o, "rate_hz");
  g->lost[i] = num(o, "lost");
  g->per_dgram[i] = num(o, "samples_per_datagram");
  g->asked = num(o, "rate_asked_hz");
  g->size = num(o, "size");
  g->n++;
}

static void copy_string(const cJSON *o, const char *key, char *dst, size_t n)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (cJSON_IsString(v))
    snprintf(dst, n, "%s", v->valuestring);
}

static void take_machine(results *r, const cJSON *o)
{
  copy_string(o, "load_start", r->load_start, sizeof r->load_start);
  copy_string(o, "load_end", r->load_end, sizeof r->load_end);
}

/* Reads the results file; 0, or -1 with a message on stderr. */
static int load(const char *path, results *r)
{
  FILE *f = fopen(path, "r");
  char *line = NULL;
  size_t cap = 0;
  long no = 0;
  int rc = 0;
  if (f == NULL) {
    fprintf(stderr, "tw_benchreport: %s: cannot open: %s\n", path, strerror(errno));
    return -1;
  }
  while (rc == 0 && getline(&line, &cap, f) >= 0) {
    cJSON *o = cJSON_Parse(line);
    const cJSON *kind = cJSON_GetObjectItemCaseSensitive(o, "kind");
    no++;
    if (!cJSON_IsString(kind)) {
      fprintf(stderr, "tw_benchreport: %s:%ld: field 'kind': missing, or the line is not a JSON object\n", path, no);
      rc = -1;
    } else if (strcmp(kind->valuestring, "fleet") == 0)
      take_fleet(r, o);
    else if (strcmp(kind->valuestring, "alert") == 0)
      take_alert(r, o);
    else if (strcmp(kind->valuestring, "fsync") == 0)
      take_fsync(r, o);
    else if (strcmp(kind->valuestring, "ddsperf") == 0)
      take_ping(r, o);
    else if (strcmp(kind->valuestring, "machine") == 0)
      take_machine(r, o);
    else if (strcmp(kind->valuestring, "ddsperf_sub") == 0)
      take_sub(r, o);
    cJSON_Delete(o);
  }
  free(line);
  fclose(f);
  return rc;
}

/* bench/system/README.md's test: tw_loadgen delivered the nominal rate
 * (>= RATE_RATIO of vehicles x rate over the window, no failed write), >=
 * KEEP_RATIO of the window's states estimated, and the twin's skipped
 * counter 0 over the whole run (warm-up included: stricter than the
 * window's). A run whose load fell short says nothing about the twin. */
static int kept_up(const fleet_run *f)
{
  return f->ok && f->send_rate >= RATE_RATIO * f->nominal_rate && f->write_errors == 0 && f->ratio >= KEEP_RATIO &&
         f->skipped == 0;
}

/* Median of field `get` over the runs of fleet size n in series s. */
static double median_of(const results *r, int s, double n, double (*get)(const fleet_run *))
{
  double v[MAX_RUNS];
  size_t m = 0;
  for (size_t i = 0; i < r->nfleet; i++)
    if (r->fleet[i].series == s && r->fleet[i].vehicles == n && r->fleet[i].ok)
      v[m++] = get(&r->fleet[i]);
  return lg_quantile(v, m, 0.5);
}

static double g_ratio(const fleet_run *f) { return f->ratio; }
static double g_med(const fleet_run *f) { return f->lat_med; }
static double g_p99(const fleet_run *f) { return f->lat_p99; }
static double g_skip(const fleet_run *f) { return f->skipped; }
static double g_skipw(const fleet_run *f) { return f->skipped_window; }
static double g_tcpu(const fleet_run *f) { return f->twin_cpu / f->twin_wall; }
static double g_lcpu(const fleet_run *f) { return f->lg_cpu; }
static double g_rate(const fleet_run *f) { return f->send_rate; }
static double g_other(const fleet_run *f) { return f->busy - f->twin_cpu / f->twin_wall - f->lg_cpu; }
static double g_val(const fleet_run *f) { return f->ns[0] / 1e3; }
static double g_est(const fleet_run *f) { return (f->ns[1] + f->ns[2]) / 1e3; }
static double g_pred(const fleet_run *f) { return f->ns[3] / 1e3; }
static double g_usw(const fleet_run *f) { return f->us_window; }
static double g_rss(const fleet_run *f) { return f->rss_kib; }
/* The twin's CPU per sample (the window's when known, else the whole run's)
 * minus its stages. */
static double g_rest(const fleet_run *f)
{
  double us = isfinite(f->us_window) ? f->us_window : f->twin_cpu * 1e6 / f->samples;
  return us - (f->ns[0] + f->ns[1] + f->ns[2] + f->ns[3]) / 1e3;
}

/* Distinct fleet sizes of series s in the order they were run. */
static size_t fleet_sizes(const results *r, int s, double *n)
{
  size_t m = 0;
  for (size_t i = 0; i < r->nfleet; i++) {
    size_t j = 0;
    if (r->fleet[i].series != s)
      continue;
    while (j < m && n[j] != r->fleet[i].vehicles)
      j++;
    if (j == m && m < MAX_FLEETS)
      n[m++] = r->fleet[i].vehicles;
  }
  return m;
}

/* Runs of size n in series s that kept up, and how many runs there were. */
static void count_kept(const results *r, int s, double n, int *kept, int *runs)
{
  *kept = *runs = 0;
  for (size_t i = 0; i < r->nfleet; i++)
    if (r->fleet[i].series == s && r->fleet[i].vehicles == n) {
      (*runs)++;
      *kept += kept_up(&r->fleet[i]);
    }
}

/* Median over the one-second reports of mode m of their medians (p = 0) or p99s (p = 1). */
static double ping_stat(const results *r, int m, int p)
{
  double v[MAX_RUNS];
  memcpy(v, p ? r->ping_p99[m] : r->ping_p50[m], r->nping[m] * sizeof *v);
  return lg_quantile(v, r->nping[m], 0.5);
}

static void print_ping(const results *r)
{
  static const char *const how[NPING] = {"listener (ddsperf's default)", "waitset (as twin and monitor)",
                                         "listener, pinging at 100 Hz", "waitset, pinging at 100 Hz"};
  printf("ddsperf ping/pong round trip (%g-byte samples, config/dds/loopback.xml, own domain;\n"
         "medians of the one-second reports, before and after the rest):\n",
         r->ping_size);
  for (int m = 0; m < NPING; m++)
    if (r->nping[m] > 0)
      printf("  taking in a %-30s median %6.1f us, p99 %6.1f us (%zu reports)\n", how[m], ping_stat(r, m, 0),
             ping_stat(r, m, 1), r->nping[m]);
  printf("\n");
}

static void print_fleet_row(const results *r, int s, double n, double *best, double *best_any)
{
  int kept, runs;
  count_kept(r, s, n, &kept, &runs);
  if (kept > 0 && n > *best_any)
    *best_any = n;
  printf("%8.0f %7.0f %6.4f %7.0f %7.0f %9.1f %9.1f %5.2f %5.2f %5.2f %3d/%-3d %6.2f %6.2f %7.2f %8.2f %7.2f\n", n,
         median_of(r, s, n, g_rate), median_of(r, s, n, g_ratio), median_of(r, s, n, g_skipw),
         median_of(r, s, n, g_skip), median_of(r, s, n, g_med), median_of(r, s, n, g_p99), median_of(r, s, n, g_tcpu),
         median_of(r, s, n, g_lcpu), median_of(r, s, n, g_other), kept, runs, median_of(r, s, n, g_usw),
         median_of(r, s, n, g_val),
         median_of(r, s, n, g_est), median_of(r, s, n, g_pred), median_of(r, s, n, g_rest));
  if (kept == runs && runs > 0 && n > *best)
    *best = n;
}

/* The twins' resident memory (medians) at the smallest and the largest
 * fleet of series s, and what one more vehicle costs between them. */
static void print_memory(const results *r, int s, const double *sizes, size_t m)
{
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < m; i++) {
    lo = fmin(lo, sizes[i]);
    hi = fmax(hi, sizes[i]);
  }
  double rlo = m > 0 ? median_of(r, s, lo, g_rss) : NAN, rhi = m > 0 ? median_of(r, s, hi, g_rss) : NAN;
  if (m < 2 || !isfinite(rlo) || !isfinite(rhi))
    return;
  printf("Twin memory (VmRSS at the end of the load): %.0f KiB at %.0f vehicles, %.0f KiB at %.0f: "
         "%.1f KiB per vehicle (goal: at most 64).\n",
         rlo, lo, rhi, hi, (rhi - rlo) / (hi - lo));
}

/* One table per series (the twin's DDS configuration). */
static void print_series(const results *r, int s)
{
  double sizes[MAX_FLEETS], best = 0, best_any = 0;
  size_t m = fleet_sizes(r, s, sizes);
  if (strncmp(r->series[s], "null", 4) == 0) /* bench_system.sh's null, nullgateway */
    printf("tw_nulltwin (the twin's DDS path, no engine) with DDS configuration: %s\n", r->series[s]);
  else
    printf("tiltwin-twin with DDS configuration: %s\n", r->series[s]);
  printf("vehicles  sent/s est/st skipped skipped  lat med   lat p99  twin  lgen other kept    us/sample: twin  valid. est+mar  predict dds+rest\n"
         "                        window  run      us        us    cpu   cpu   cpu  up                 cpu\n");
  for (size_t i = 0; i < m; i++)
    print_fleet_row(r, s, sizes[i], &best, &best_any);
  printf("Largest fleet kept up in every run: %.0f vehicles; in at least one run: %.0f vehicles.\n", best, best_any);
  print_memory(r, s, sizes, m);
  printf("\n");
}

/* The twin's DDS path alone (tw_nulltwin, series null_label) against the
 * twin in the same DDS configuration (twin_label), per fleet size both ran:
 * CPU per sample of each, and what the twin adds (engine and the rest). */
static void print_null_pair(const results *r, const char *null_label, const char *twin_label)
{
  double sizes[MAX_FLEETS];
  int sn = find_series(r, null_label), st = find_series(r, twin_label);
  size_t m = sn < 0 || st < 0 ? 0 : fleet_sizes(r, sn, sizes);
  for (size_t i = 0; i < m; i++) {
    double un = median_of(r, sn, sizes[i], g_usw), ut = median_of(r, st, sizes[i], g_usw);
    if (isfinite(un) && isfinite(ut))
      printf("  %-11s against %-8s at %5.0f vehicles: %6.2f against %6.2f us per sample: the twin adds %6.2f us\n",
             null_label, twin_label, sizes[i], un, ut, ut - un);
  }
}

/* Median (min .. max) of the finite values of v[n] into "M (A .. B)"
 * ("?" when there are none). */
static void spread(const double *v, size_t n, char *out, size_t len)
{
  double c[MAX_RUNS];
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (isfinite(v[i]))
      c[m++] = v[i];
  if (m == 0)
    snprintf(out, len, "?");
  else
    snprintf(out, len, "%.2f (%.2f .. %.2f)", lg_quantile(c, m, 0.5), lg_quantile(c, m, 0.0), lg_quantile(c, m, 1.0));
}

/* Median of the n values v (NaN when none), v left as it is. */
static double median(const double *v, size_t n)
{
  double c[MAX_RUNS];
  memcpy(c, v, n * sizeof *c);
  return n > 0 ? lg_quantile(c, n, 0.5) : NAN;
}

/* ddsperf's subscriber runs of one packing: medians over them, with their range. */
static void print_sub(const sub_group *g, int packing)
{
  static const char *const how[NSUB] = {"one datagram each (MaxMessageSize 600 B)",
                                        "as ddsperf packs them (its writes batched)"};
  char sub[64], pub[64];
  if (g->n == 0)
    return;
  spread(g->us, g->n, sub, sizeof sub);
  spread(g->pub_us, g->n, pub, sizeof pub);
  printf("  ddsperf subscriber (waitset, best effort, %.0f-byte samples, %s), %zu runs:\n"
         "  %.0f samples/s received of %.0f sent, %.1f per datagram, %.0f lost (medians): %s us CPU per\n"
         "  sample (receiving and taking only, no writes); its publisher: %s us per sample\n",
         g->size, how[packing], g->n, median(g->rate, g->n), g->asked, median(g->per_dgram, g->n),
         median(g->lost, g->n), sub, pub);
}

static void print_null(const results *r)
{
  if (find_series(r, "null") < 0 && find_series(r, "nullgateway") < 0 && r->sub[SUB_SINGLE].n == 0 &&
      r->sub[SUB_DDSPERF].n == 0)
    return;
  printf("The twin's DDS path alone (tw_nulltwin: the twin's readers, take loop and estimate writer,\n"
         "no engine; medians of the window's CPU per sample):\n");
  print_null_pair(r, "null", "default");
  print_null_pair(r, "nullgateway", "gateway");
  for (int k = 0; k < NSUB; k++)
    print_sub(&r->sub[k], k);
  printf("\n");
}

static void print_fleet(const results *r)
{
  if (r->nfleet == 0)
    return;
  printf("Fleet: tw_loadgen replays paper_obstacle states, 100 Hz per vehicle, phases staggered;\n"
         "medians over the runs of each size. est/st: estimates received per state sent in the\n"
         "%g s window; skipped: the twin's count over the window (from its --stats-every 0.5 lines,\n"
         "so up to 0.5 s more on each side) and over the whole run; lat: dds_write of a state to arrival of\n"
         "its estimate; sent/s: states tw_loadgen achieved (goal: vehicles x 100); cpu: cores used\n"
         "by the twin, by tw_loadgen, and by everything else on the machine meanwhile; us/sample:\n"
         "the twin's CPU time per sample over the window ('twin cpu', from /proc) and its stages per\n"
         "sample; 'dds+rest' = twin CPU minus the stages.\n"
         "NOTE: %ld cores. tw_loadgen (and Cyclone's threads in both processes) compete with the twin\n"
         "for them, and so does whatever else runs on the machine ('other').\n\n", r->window_s, sysconf(_SC_NPROCESSORS_ONLN));
  printf("Kept up = tw_loadgen sent >= %.0f %% of its nominal vehicles x rate with no failed write,\n"
         ">= %.0f %% of the window's states estimated, and the twin skipped none in the whole run.\n\n",
         100 * RATE_RATIO, 100 * KEEP_RATIO);
  for (int s = 0; s < r->nseries; s++)
    print_series(r, s);
  print_null(r);
}

/* Issue 17's alert goal for group g: TIP_IMMINENT's median latency at most
 * its estimate's median plus one fsync of the alert log (measured alone)
 * plus two ddsperf round trips: ping[0], listener mode as fast as it goes
 * (processes that never sleep), and ping[1], waitset mode at 100 Hz, the
 * alert runs' pace and the way monitor and reader wake (us; NAN: not
 * measured, that line left out). */
static void print_alert_goal(alert_group *g, const double ping[2])
{
  size_t k = 1; /* TIP_IMMINENT */
  if (g->nlat[k] == 0 || g->nest[k] == 0 || !isfinite(g->fsync_us) || !isfinite(ping[0]))
    return;
  double lat = lg_quantile(g->lat[k], g->nlat[k], 0.5), est = lg_quantile(g->est[k], g->nest[k], 0.5);
  double bound = est + g->fsync_us + 2.0 * ping[0];
  printf("  one fsync'ed append there, alone (tw_fsync_probe): %.1f us; TIP_IMMINENT %.1f us against its estimate %.1f\n"
         "  + that %.1f + two round trips %.1f = %.1f us: %s\n",
         g->fsync_us, lat, est, g->fsync_us, 2.0 * ping[0], bound, lat <= bound ? "goal met" : "goal NOT met");
  if (!isfinite(ping[1]))
    return;
  bound = est + g->fsync_us + 2.0 * ping[1];
  printf("  with the round trips at the alert runs' pace (waitset, 100 Hz) %.1f: %.1f us: %s\n", 2.0 * ping[1], bound,
         lat <= bound ? "met" : "NOT met");
}

static void print_group(alert_group *g, const double ping[2])
{
  printf("  monitor's alert log on %s:\n", g->label);
  printf("  kind          runs  alert median     p99  x RTT x RTT@100Hz | its estimate median   p99 | twin compute median\n");
  for (size_t k = 0; k < NKINDS; k++) {
    if (g->nlat[k] == 0)
      continue;
    double med = lg_quantile(g->lat[k], g->nlat[k], 0.5), p99 = lg_quantile(g->lat[k], g->nlat[k], 0.99);
    printf("  %-13s %4zu %10.1f us %8.1f %6.1f %11.1f | %12.1f us %7.1f | %10.1f us\n", KIND_NAMES[k], g->nlat[k], med,
           p99, med / ping[0], med / ping[1], lg_quantile(g->est[k], g->nest[k], 0.5), lg_quantile(g->est[k], g->nest[k], 0.99),
           lg_quantile(g->comp[k], g->ncomp[k], 0.5));
  }
  print_alert_goal(g, ping);
  printf("\n");
}

static void print_alerts(results *r, const double ping[2])
{
  if (r->nalert_groups == 0)
    return;
  printf("Alert latency: tiltwin-twin + tiltwin-monitor running; tw_loadgen replays slope_tipover\n"
         "(%g runs, a fresh vehicle id each); dds_write of the state the alert's raise_t_ns names ->\n"
         "arrival of the Alert. Median and p99 over the runs (p99 of few runs ~ their maximum).\n"
         "Not timed: STALE alerts (their raise_t_ns names the last sample before a silence).\n"
         "'its estimate': dds_write of the same state -> arrival of its TwinEstimate at tw_loadgen; the\n"
         "rest of the alert latency is the monitor (the alert log written and fsync'ed, then the Alert).\n"
         "'x RTT': alert median over ddsperf's listener-mode median round trip as fast as it goes;\n"
         "'x RTT@100Hz': over its waitset-mode round trip pinging at 100 Hz, the alert runs' pace\n"
         "and the way twin and monitor take their data.\n\n",
         r->alert[0].runs);
  for (size_t i = 0; i < r->nalert_groups; i++)
    print_group(&r->alert[i], ping);
}

/* ------------------------------------------------------------ window */

/* The twin's counters of one stats line, stamped by the twin. */
typedef struct stats_line {
  double t_s, skipped, samples, estimates, cpu_s; /* cpu_s: NAN when the line has none */
} stats_line;

/* Parses a counters line with its "t_s"; 0, or -1 when the line is
 * something else. */
static int parse_stats(const char *line, stats_line *out)
{
  cJSON *o;
  if (line[0] != '{' || (o = cJSON_Parse(line)) == NULL)
    return -1;
  out->t_s = num(o, "t_s");
  out->skipped = num(o, "skipped");
  out->samples = num(o, "samples");
  out->estimates = num(o, "estimates");
  out->cpu_s = num(o, "cpu_s");
  cJSON_Delete(o);
  return isfinite(out->t_s) && isfinite(out->skipped) && isfinite(out->samples) && isfinite(out->estimates) ? 0 : -1;
}

/* Reads the window bounds from tw_loadgen's result file. */
static int window_bounds(const char *path, double *start, double *end)
{
  FILE *f = fopen(path, "r");
  char *line = NULL;
  size_t cap = 0;
  cJSON *o = NULL;
  if (f != NULL && getline(&line, &cap, f) >= 0)
    o = cJSON_Parse(line);
  if (f != NULL)
    fclose(f);
  free(line);
  *start = num(o, "window_start_s");
  *end = num(o, "window_end_s");
  cJSON_Delete(o);
  if (!(isfinite(*start) && isfinite(*end) && *end >= *start)) {
    fprintf(stderr, "tw_benchreport: %s: fields 'window_start_s'/'window_end_s': missing or not a window\n", path);
    return -1;
  }
  return 0;
}

/* The lines of one twin's stats file that bound the window [start, end]:
 * the last at or before start, the first at or after end. 0, 1 when the file
 * does not span the window, or 2 (reported) when it cannot be read. */
static int window_lines(const char *stats_path, double start, double end, stats_line *from, stats_line *to)
{
  stats_line cur;
  char *line = NULL;
  size_t cap = 0;
  FILE *f;
  if ((f = fopen(stats_path, "r")) == NULL) {
    fprintf(stderr, "tw_benchreport: %s: cannot open: %s\n", stats_path, strerror(errno));
    return 2;
  }
  from->t_s = to->t_s = NAN;
  while (getline(&line, &cap, f) >= 0)
    if (parse_stats(line, &cur) == 0) {
      if (cur.t_s <= start)
        *from = cur;
      else if (cur.t_s >= end && isnan(to->t_s))
        *to = cur;
    }
  free(line);
  fclose(f);
  return isnan(from->t_s) || isnan(to->t_s) ? 1 : 0;
}

/* The twins' counters over tw_loadgen's window (one stats file per twin:
 * the shards of one fleet), added up, as one JSON line; null when a file
 * does not span the window. from_s, to_s: the widest bounding lines.
 * Returns 0 or 2. */
static int print_window(const char *const *stats_paths, int nstats, const char *loadgen_path)
{
  double start, end;
  stats_line sum = {.t_s = 0}, lo = {.t_s = NAN}, hi = {.t_s = NAN};
  if (window_bounds(loadgen_path, &start, &end) != 0)
    return 2;
  for (int i = 0; i < nstats; i++) {
    stats_line from = {.t_s = NAN}, to = {.t_s = NAN};
    int rc = window_lines(stats_paths[i], start, end, &from, &to);
    if (rc == 2)
      return 2;
    if (rc == 1) {
      printf("null\n");
      return 0;
    }
    sum.skipped += to.skipped - from.skipped;
    sum.samples += to.samples - from.samples;
    sum.estimates += to.estimates - from.estimates;
    sum.cpu_s += to.cpu_s - from.cpu_s;
    lo.t_s = isnan(lo.t_s) ? from.t_s : fmin(lo.t_s, from.t_s);
    hi.t_s = isnan(hi.t_s) ? to.t_s : fmax(hi.t_s, to.t_s);
  }
  if (isnan(sum.cpu_s))
    printf("{\"skipped\":%.0f,\"samples\":%.0f,\"estimates\":%.0f,\"from_s\":%.3f,\"to_s\":%.3f}\n", sum.skipped,
           sum.samples, sum.estimates, lo.t_s, hi.t_s);
  else
    printf("{\"skipped\":%.0f,\"samples\":%.0f,\"estimates\":%.0f,\"cpu_s\":%.2f,\"from_s\":%.3f,\"to_s\":%.3f}\n",
           sum.skipped, sum.samples, sum.estimates, sum.cpu_s, lo.t_s, hi.t_s);
  return 0;
}

/* The largest size of series `label` that every run kept up (0: none). */
static double best_kept(results *r, const char *label)
{
  double sizes[MAX_FLEETS], best = 0;
  int s = series_of(r, label), kept, runs;
  size_t m = fleet_sizes(r, s, sizes);
  for (size_t i = 0; i < m; i++) {
    count_kept(r, s, sizes[i], &kept, &runs);
    if (runs > 0 && kept == runs && sizes[i] > best)
      best = sizes[i];
  }
  return best;
}

/* Issue 17's one summary line: the largest fleets kept up one datagram per
 * state (series "default") and batched (series "gateway"), the twin's CPU
 * per sample at 1000 vehicles, the engine's alone (engine_us, from
 * tw_engine_replay), the state-to-estimate latency at 250 vehicles,
 * ddsperf's round trip in the same run (listener, as fast as it goes), the
 * twin's DDS path alone at 1000 vehicles (series "null", tw_nulltwin; nan
 * when not run) and ddsperf's subscriber CPU per sample (median of its
 * runs) one datagram per sample and batched as ddsperf batches. */
static void print_summary(results *r, double engine_us)
{
  int s = series_of(r, "default"), sn = find_series(r, "null");
  printf("fleet: kept_up=%.0f batched_kept_up=%.0f twin_us_per_sample=%.2f engine_us_per_sample=%.2f "
         "est_p50_us=%.1f est_p99_us=%.1f ddsperf_p50_us=%.1f ddsperf_p99_us=%.1f dds_us_per_sample=%.2f "
         "ddsperf_sub_us=%.2f ddsperf_sub_batched_us=%.2f\n",
         best_kept(r, "default"), best_kept(r, "gateway"), median_of(r, s, 1000, g_usw), engine_us,
         median_of(r, s, 250, g_med), median_of(r, s, 250, g_p99), r->nping[0] ? ping_stat(r, 0, 0) : NAN,
         r->nping[0] ? ping_stat(r, 0, 1) : NAN, sn < 0 ? NAN : median_of(r, sn, 1000, g_usw),
         median(r->sub[SUB_SINGLE].us, r->sub[SUB_SINGLE].n), median(r->sub[SUB_DDSPERF].us, r->sub[SUB_DDSPERF].n));
}

static void usage(FILE *f)
{
  fprintf(f, "usage: tw_benchreport table RESULTS.jsonl | check RESULTS.jsonl N [TWIN_CONFIG] |"
             " window TWIN_STATS... LOADGEN.json | summary RESULTS.jsonl ENGINE_US\n"
             "       tw_benchreport --help | --version\n");
}

int main(int argc, char **argv)
{
  static const char *const commands[] = {"table", "check", "window", "summary", NULL};
  static results r;
  long long n;
  int status, cmd = twb_cli_subcommand(PROG, argc, argv, commands, usage, &status);
  if (cmd < 0)
    return status;
  if (cmd == 2 && argc >= 4)
    return print_window((const char *const *)argv + 2, argc - 3, argv[argc - 1]);
  if (!((cmd == 0 && argc == 3) || (cmd == 1 && (argc == 4 || argc == 5)) || (cmd == 3 && argc == 4))) {
    fprintf(stderr, PROG " %s: wrong number of arguments (see --help)\n", argv[1]);
    return TWB_CLI_BAD;
  }
  if (load(argv[2], &r) != 0)
    return TWB_CLI_BAD;
  if (cmd == 3) {
    double engine_us;
    if (twb_cli_number(PROG " summary", "ENGINE_US", argv[3], 0.0, 1e6, &engine_us) != 0)
      return TWB_CLI_BAD;
    print_summary(&r, engine_us);
    return 0;
  }
  if (cmd == 1) {
    int kept, runs;
    if (twb_cli_whole(PROG " check", "N", argv[3], 1, 1000000, &n) != 0)
      return TWB_CLI_BAD;
    count_kept(&r, argc > 4 ? series_of(&r, argv[4]) : 0, (double)n, &kept, &runs);
    return runs > 0 && kept == runs ? 0 : 1;
  }
  if (r.load_start[0] != '\0')
    printf("Machine load average (1, 5, 15 min) at the start: %s; at the end: %s\n\n", r.load_start,
           r.load_end[0] != '\0' ? r.load_end : "?");
  if (r.nping[0] + r.nping[1] > 0)
    print_ping(&r);
  print_fleet(&r);
  double ping[2] = {r.nping[0] > 0 ? ping_stat(&r, 0, 0) : NAN,
                    r.nping[PING_WAITSET_PACED] > 0 ? ping_stat(&r, PING_WAITSET_PACED, 0) : NAN};
  print_alerts(&r, ping);
  return 0;
}
