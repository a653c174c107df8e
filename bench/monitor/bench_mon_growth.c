/* bench_mon_growth: memory and log size of the monitor over many alerts. It
 * drives the core (twmon_core) and the alert log (twmon_recorder), no DDS: a
 * fleet of V vehicles goes STALE_PLANT together (a sweep) and clears
 * together (their next states), cycle after cycle, until N alerts were raised
 * and cleared, one fsync'ed commit per pass as in the monitor. At intervals it
 * prints the resident memory (/proc/self/statm), the log's size and the kept
 * set. With --check it fails (exit 1) when memory grew after the first
 * interval by more than RSS_GROWTH_MAX, when the log held more lines than
 * docs/monitor.md's bound or more than LINE_BYTES_MAX bytes per line of it,
 * or when reopening the log does not give back the last id and the window. */
#include <getopt.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench_mon_data.h"
#include "twb_cli.h"
#include "twmon_core.h"
#include "twmon_recorder.h"

#define PROG "bench_mon_growth"
#define RSS_GROWTH_MAX (2u << 20) /* bytes, after the first interval */
#define LINE_BYTES_MAX 400        /* bytes, more than the longest record this driver makes */
#define NS_PER_S 1000000000LL

typedef struct growth_opts {
  long long alerts, vehicles, rows;
  long long keep; /* cleared alerts kept (the monitor's --alert-keep) */
  const char *dir; /* NULL: a new temporary directory, removed after */
  bool check;
} growth_opts;

typedef struct drive {
  twmon *mon;
  twmon_recorder *rec;
  const twmon_config *cfg;
  size_t vehicles;
  size_t max_lines, line_bound; /* the most the log held, the bound at that moment */
  uint64_t max_bytes;
  bool over;                    /* the log went beyond its bound */
} drive;

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Resident memory of this process, bytes (0 when unreadable). */
static size_t rss_bytes(void)
{
  unsigned long size = 0, resident = 0;
  FILE *f = fopen("/proc/self/statm", "r");
  if (f == NULL)
    return 0;
  if (fscanf(f, "%lu %lu", &size, &resident) != 2)
    resident = 0;
  fclose(f);
  return (size_t)resident * (size_t)sysconf(_SC_PAGESIZE);
}

static int emit(void *ud, const tiltwin_Alert *a)
{
  const drive *d = ud;
  return twmon_recorder_write(d->rec, a, NULL, 0);
}

static int restore(void *ud, const tiltwin_Alert *a)
{
  return twmon_restore(ud, a);
}

/* The log's bound after a pass (docs/monitor.md): the kept records and at
 * most max(slack, kept) more. */
static size_t line_bound(const drive *d, const twmon_recorder_stats *st)
{
  size_t slack = d->cfg->log_slack;
  return st->kept + (st->kept > slack ? st->kept : slack);
}

/* End of a processing pass at now_ns: commit, compact when due, and note
 * the log's size. 0, or -1 (reported). */
static int pass(drive *d, int64_t now_ns)
{
  char err[512];
  twmon_recorder_stats st;
  if (twmon_recorder_commit(d->rec, now_ns, NULL, err, sizeof err) != 0 ||
      twmon_recorder_compact(d->rec, err, sizeof err) < 0) {
    fprintf(stderr, PROG ": %s\n", err);
    return -1;
  }
  twmon_recorder_get_stats(d->rec, &st);
  if (st.log_records > d->max_lines) {
    d->max_lines = st.log_records;
    d->line_bound = line_bound(d, &st);
  }
  if (st.log_bytes > d->max_bytes)
    d->max_bytes = st.log_bytes;
  if (st.log_records > line_bound(d, &st) || st.log_bytes > (uint64_t)st.log_records * LINE_BYTES_MAX)
    d->over = true;
  return 0;
}

/* Every vehicle's state number seq at t_ns: each clears its STALE_PLANT. */
static void states(drive *d, uint64_t seq, int64_t t_ns)
{
  tiltwin_ChassisState s;
  for (uint32_t v = 1; v <= d->vehicles; v++) {
    bench_mon_fill_state(&s, v, seq, t_ns);
    (void)twmon_on_state(d->mon, &s, t_ns, NULL, NULL, 0);
  }
}

static void print_row(const drive *d, uint64_t alerts, size_t rss)
{
  twmon_recorder_stats st;
  twmon_recorder_get_stats(d->rec, &st);
  printf("  %10llu %9.1f %9zu %10.2f %7zu %7zu %6llu\n", (unsigned long long)alerts, rss / 1048576.0,
         st.log_records, st.log_bytes / 1048576.0, st.active, st.cleared, (unsigned long long)st.compactions);
}

/* Cycles of raise-all, clear-all until o->alerts were raised and cleared;
 * *rss_growth gets the most memory grew after the first printed row.
 * 0, or -1 (reported). */
static int churn(drive *d, const growth_opts *o, size_t *rss_growth)
{
  uint64_t cycles = ((uint64_t)o->alerts + d->vehicles - 1) / d->vehicles;
  uint64_t every = cycles / (uint64_t)o->rows ? cycles / (uint64_t)o->rows : 1;
  size_t base = 0;
  *rss_growth = 0;
  printf("  %10s %9s %9s %10s %7s %7s %6s\n", "alerts", "RSS MB", "log lines", "log MB", "active", "cleared",
         "compact");
  for (uint64_t c = 1; c <= cycles + 1; c++) {
    int64_t t = (int64_t)c * NS_PER_S;
    states(d, c, t); /* clears the previous cycle's alerts */
    if (pass(d, t) != 0)
      return -1;
    if (c > cycles)
      break;
    twmon_sweep_stale(d->mon, t + NS_PER_S / 2); /* every vehicle silent for 0.5 s: raised */
    if (pass(d, t + NS_PER_S / 2) != 0)
      return -1;
    if (c % every == 0) {
      size_t rss = rss_bytes();
      if (base == 0)
        base = rss;
      else if (rss > base && rss - base > *rss_growth)
        *rss_growth = rss - base;
      print_row(d, c * d->vehicles, rss);
    }
  }
  return 0;
}

/* Reopens the log: the ids continue after the last one, nothing is active,
 * the window is full. 0 or -1 (reported). */
static int check_reopen(const char *path, const twmon_config *cfg, uint64_t raised)
{
  char err[512];
  twmon_log_info info;
  twmon_recorder *rec = NULL;
  twmon_recorder_stats st;
  twmon *m = twmon_create(cfg, NULL, NULL);
  if (m == NULL || twmon_recorder_open(path, cfg, restore, m, 0, &info, NULL, &rec, err, sizeof err) != 0) {
    fprintf(stderr, PROG ": reopen: %s\n", m ? err : "out of memory");
    twmon_destroy(m);
    return -1;
  }
  twmon_recorder_get_stats(rec, &st);
  size_t window = raised < cfg->alert_keep ? (size_t)raised : cfg->alert_keep;
  int ok = info.last_id == raised && st.active == 0 && st.cleared == window;
  printf("  reopened: %zu records, ids continue after %llu, %zu active, %zu cleared kept: %s\n", info.records,
         (unsigned long long)info.last_id, st.active, st.cleared, ok ? "as expected" : "WRONG");
  twmon_recorder_close(rec);
  twmon_destroy(m);
  return ok ? 0 : -1;
}

static void usage(FILE *f)
{
  fprintf(f, "usage: " PROG " [--alerts N] [--vehicles V] [--keep W] [--rows K] [--dir DIR] [--check]\n"
             "Raises and clears N alerts (default 1000000) over V vehicles (default 1000) through the\n"
             "monitor's core and alert log in DIR (default: a temporary directory), keeping a window of\n"
             "W cleared alerts (default: the monitor's), printing memory and log size K times (default\n"
             "10); --check: exit 1 when either grew beyond its bound.\n");
}

static int apply_option(void *user, int c)
{
  growth_opts *o = user;
  switch (c) {
  case 'n': return twb_cli_whole(PROG, "--alerts", optarg, 1, 100000000, &o->alerts);
  case 'v': return twb_cli_whole(PROG, "--vehicles", optarg, 1, 100000, &o->vehicles);
  case 'r': return twb_cli_whole(PROG, "--rows", optarg, 2, 1000, &o->rows);
  case 'k': return twb_cli_whole(PROG, "--keep", optarg, 0, TWMON_KEEP_MAX, &o->keep);
  case 'd': o->dir = optarg; return 0;
  case 'c': o->check = true; return 0;
  }
  return -1;
}

/* The run in dir; 0, or 1 on failure or a bound exceeded with --check. */
static int run(const growth_opts *o, const char *dir)
{
  char path[4096];
  twmon_config cfg = twmon_config_default();
  cfg.alert_keep = (uint32_t)o->keep;
  drive d = {.cfg = &cfg, .vehicles = (size_t)o->vehicles};
  size_t growth = 0;
  snprintf(path, sizeof path, "%s/alerts.jsonl", dir);
  (void)unlink(path);
  if ((d.mon = twmon_create(&cfg, emit, &d)) == NULL ||
      twmon_recorder_open(path, &cfg, restore, d.mon, 0, NULL, NULL, &d.rec, path, sizeof path) != 0) {
    fprintf(stderr, PROG ": %s\n", d.mon ? path : "out of memory");
    twmon_destroy(d.mon);
    return 1;
  }
  printf(PROG ": %lld alerts raised and cleared over %lld vehicles, window %u, slack %u\n", o->alerts,
         o->vehicles, cfg.alert_keep, cfg.log_slack);
  double t0 = now_s();
  int rc = churn(&d, o, &growth);
  double secs = now_s() - t0;
  uint64_t raised = twmon_get_stats(d.mon)->raised[tiltwin_ALERT_STALE_PLANT];
  uint64_t cleared = twmon_get_stats(d.mon)->cleared[tiltwin_ALERT_STALE_PLANT];
  twmon_recorder_close(d.rec);
  twmon_destroy(d.mon);
  if (rc != 0)
    return 1;
  printf("  %llu raised, %llu cleared in %.1f s (%.0f alerts/s); memory grew %.2f MB after the first row\n"
         "  log: at most %zu lines (bound %zu), %.2f MB\n",
         (unsigned long long)raised, (unsigned long long)cleared, secs, raised / secs, growth / 1048576.0,
         d.max_lines, d.line_bound, d.max_bytes / 1048576.0);
  rc = check_reopen(path, &cfg, raised);
  if (o->check && (rc != 0 || d.over || growth > RSS_GROWTH_MAX || cleared != raised)) {
    fprintf(stderr, PROG ": FAIL: memory grew %zu bytes (bound %u), log %s its bound\n", growth, RSS_GROWTH_MAX,
            d.over ? "beyond" : "within");
    return 1;
  }
  return rc != 0 ? 1 : 0;
}

int main(int argc, char **argv)
{
  static const struct option long_options[] = {
    {"alerts", required_argument, NULL, 'n'}, {"vehicles", required_argument, NULL, 'v'},
    {"rows", required_argument, NULL, 'r'},   {"dir", required_argument, NULL, 'd'},
    {"keep", required_argument, NULL, 'k'},   {"check", no_argument, NULL, 'c'},
    TWB_CLI_LONG_OPTIONS,
    {NULL, 0, NULL, 0}};
  growth_opts o = {.alerts = 1000000, .vehicles = 1000, .rows = 10, .keep = twmon_config_default().alert_keep};
  char tmp[] = "/tmp/bench_mon_growth_XXXXXX", path[sizeof tmp + 32];
  int rc = twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, &o, NULL);
  if (rc != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if (o.dir != NULL)
    return run(&o, o.dir);
  if (mkdtemp(tmp) == NULL) {
    perror(PROG ": mkdtemp");
    return 1;
  }
  rc = run(&o, tmp);
  snprintf(path, sizeof path, "%s/alerts.jsonl", tmp);
  (void)unlink(path);
  (void)rmdir(tmp);
  return rc;
}
