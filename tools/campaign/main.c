/* tiltwin-campaign: a fault-injection campaign: the runs of a spec (scenarios,
 * generated grounds, faults, magnitudes, onsets, seeds, a threshold sweep;
 * in dds mode hosts, network and process faults) through the plant, the
 * twin's engine and the monitor's core (inproc), or the real programs over
 * DDS (dds), on --jobs worker processes, each run scored against the
 * plant's truth, then runs.csv, the summaries and the figures in --out. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "twb_cli.h"
#include "twb_data.h"
#include "twb_error.h"
#include "twc_dscore.h"
#include "twc_gen.h"
#include "twc_report.h"
#include "twc_runner.h"
#include "twc_score.h"
#include "twc_spec.h"
#include "twc_world.h"
#include "tws_score.h"

#define PROG "tiltwin-campaign"

typedef struct opts {
  const char *out;
  long long jobs;
  int dds;
  int plots;
  double every; /* s between progress lines off a terminal */
} opts;

typedef struct app {
  twc_spec spec;
  twc_run *runs;
  size_t n;
  twc_outcome *out;
  unsigned char *have;
  const char *dir;                 /* --out */
  long pid;                        /* the campaign's: in its namespaces' names and discovery tags */
  char prog[TWC_NPROG][TWB_DATA_PATH_MAX]; /* dds mode's programs */
} app;

static volatile sig_atomic_t g_stop; /* the one thing a signal handler may touch */

static void on_signal(int sig)
{
  (void)sig;
  if (g_stop < 2)
    g_stop++;
}

static void usage(FILE *f)
{
  fputs("usage: tiltwin-campaign SPEC.json --out DIR [--jobs N] [--mode inproc|dds] [--no-plots]\n"
        "                        [--progress-every S]\n"
        "       tiltwin-campaign --help | --version\n"
        "Runs every run of the campaign in SPEC (format: docs/campaigns.md) through the plant, the\n"
        "twin's engine and the monitor's core in one process per run (inproc: simulated time, no\n"
        "DDS, deterministic) on N worker processes (default 1), scores each against the plant's\n"
        "truth and writes into DIR: scenarios/ (the file of each run), runs.csv, summary.json,\n"
        "summary.md, spec.json, figures (gnuplot). Progress on stderr: one updating line on a\n"
        "terminal, else a line every S s (default 5). Ctrl-C: no new runs; the running ones end,\n"
        "what is done is scored and summarised (exit status 130); twice: the workers are killed.\n"
        "--mode dds: each run through tiltwin-plant, tiltwin-twin and tiltwin-monitor over DDS in real\n"
        "time, on loopback or on the spec's hosts (network namespaces: root), with its network or\n"
        "process fault; its files in DIR/worlds/run-N/.\n",
        f);
}

enum { OPT_OUT = 256, OPT_JOBS, OPT_MODE, OPT_NO_PLOTS, OPT_EVERY };

static const struct option OPTIONS[] = {
  TWB_CLI_LONG_OPTIONS,
  {"out", required_argument, NULL, OPT_OUT},
  {"jobs", required_argument, NULL, OPT_JOBS},
  {"mode", required_argument, NULL, OPT_MODE},
  {"no-plots", no_argument, NULL, OPT_NO_PLOTS},
  {"progress-every", required_argument, NULL, OPT_EVERY},
  {NULL, 0, NULL, 0},
};

static int apply(void *user, int c)
{
  opts *o = user;
  switch (c) {
  case OPT_OUT: o->out = optarg; return 0;
  case OPT_JOBS: return twb_cli_whole(PROG, "--jobs", optarg, 1, TWC_MAX_JOBS, &o->jobs);
  case OPT_MODE:
    if (strcmp(optarg, "inproc") == 0 || strcmp(optarg, "dds") == 0) {
      o->dds = optarg[0] == 'd';
      return 0;
    }
    fprintf(stderr, PROG ": --mode: '%s' is neither inproc nor dds\n", optarg);
    return TWB_CLI_BAD;
  case OPT_NO_PLOTS: o->plots = 0; return 0;
  case OPT_EVERY: return twb_cli_number(PROG, "--progress-every", optarg, 0.1, 3600, &o->every);
  default: return twb_cli_bad_option(PROG, c, NULL);
  }
}

/* A worker: one run through tws_run, its outcome as a line. */
static void work(void *user, size_t i, char *line, size_t len)
{
  app *a = user;
  const twc_run *r = &a->runs[i];
  const char *paths[1] = {r->scenario};
  twmon_config cfg = twc_run_config(&a->spec, r);
  tws_opts o = {.scenarios = paths, .n_scenarios = 1, .monitor = &cfg};
  tws_result res;
  twc_outcome out;
  char err[512] = "";
  int rc = tws_run(&o, &res, err, sizeof err);
  twc_outcome_from(&out, rc, res.n > 0 ? &res.v[0] : NULL, &res, err);
  tws_result_free(&res);
  if (twc_outcome_format(i, &out, line, len) != 0)
    snprintf(line, len, "%zu %d", i, TWC_FAILED); /* cannot happen: TWC_LINE_MAX holds every field */
}

static void dds_result(app *a, size_t i, twc_outcome *out)
{
  const twc_run *r = &a->runs[i];
  twc_world_result wr;
  twp_scenario *sc = malloc(sizeof *sc);
  char dir[TWP_PATH_MAX + 32], prefix[48], tag[48], opt[48] = "--", val[32], err[640] = "";
  twc_world_opts wo = {.spec = &a->spec, .run = r, .dir = dir, .ns_prefix = prefix, .tag = tag};
  int rc = sc == NULL ? TWB_ENOMEM : twp_scenario_load(r->scenario, NULL, sc, err, sizeof err);
  for (int k = 0; k < TWC_NPROG; k++)
    wo.prog[k] = a->prog[k];
  snprintf(dir, sizeof dir, "%s/worlds/run-%06zu", a->dir, i);
  snprintf(prefix, sizeof prefix, "twc%ldr%zu", a->pid, i);
  snprintf(tag, sizeof tag, "twc-%ld-%zu", a->pid, i);
  wo.duration = a->spec.duration > 0 ? a->spec.duration : sc != NULL ? sc->duration : 0;
  free(sc);
  if (r->sweep >= 0) { /* the monitor's option of the same name: div_angle is --div-angle */
    snprintf(opt + 2, sizeof opt - 2, "%s", twc_sweep_name(a->spec.sweep.param));
    for (char *p = opt; *p; p++)
      *p = *p == '_' ? '-' : *p;
    snprintf(val, sizeof val, "%.9g", a->spec.sweep.value[r->sweep]);
    wo.mon_opt = opt, wo.mon_val = val;
  }
  if (rc == 0 && (rc = twc_world_run(&wo, &wr, err, sizeof err)) == 0)
    rc = twc_dscore_outcome(&a->spec, r, dir, &wr, out, err, sizeof err);
  else
    twc_outcome_from(out, rc != 0 ? rc : TWB_EIO, NULL, NULL, err);
  if (rc == 0 && wr.plants_failed > 0) {
    out->status = TWC_FAILED;
    snprintf(out->error, sizeof out->error, "%d plant(s) exited with an error (see worlds/run-%06zu)", wr.plants_failed, i);
  }
}

/* A dds worker: one world, scored from its files. */
static void work_dds(void *user, size_t i, char *line, size_t len)
{
  twc_outcome out;
  dds_result(user, i, &out);
  if (twc_outcome_format(i, &out, line, len) != 0)
    snprintf(line, len, "%zu %d", i, TWC_FAILED);
}

/* The parent: a run's line (NULL: its worker died). Returns 1 for a failed run. */
static int done(void *user, size_t i, const char *line)
{
  app *a = user;
  size_t run;
  twc_outcome *o = &a->out[i];
  if (line == NULL || twc_outcome_parse(line, &run, o) != 0 || run != i) {
    memset(o, 0, sizeof *o);
    o->status = TWC_CRASHED;
    snprintf(o->error, sizeof o->error, "%s", line == NULL ? "the worker died" : "malformed result line");
  }
  a->have[i] = 1;
  return o->status != TWC_OK;
}

static int run_all(app *a, const opts *o, twc_runner_stats *st)
{
  struct sigaction sa;
  char err[256];
  twc_runner_opts ro = {.n = a->n, .jobs = (int)o->jobs, .work = o->dds ? work_dds : work, .done = done, .user = a,
                        .stop = &g_stop, .tty = isatty(STDERR_FILENO), .every = o->every};
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0) {
    perror(PROG ": sigaction");
    return 1;
  }
  if (twc_runner_go(&ro, st, err, sizeof err) != 0) {
    fprintf(stderr, PROG ": %s\n", err);
    return 1;
  }
  return 0;
}

/* dds mode with a baseline: every run's alerts_dropped against the run of
 * its grid cell without a network or process fault (twc_gen: the first of
 * the cell), once every world has run. */
static void against_baselines(app *a)
{
  char dir[TWP_PATH_MAX + 32], base[TWP_PATH_MAX + 32], err[640];
  if (!a->spec.baseline)
    return;
  for (size_t i = 0; i < a->n; i++) {
    const twc_run *r = &a->runs[i];
    size_t b = i - (size_t)(r->dist - twc_dist_first(&a->spec));
    if (r->dist < 0 || !a->have[i] || !a->have[b] || a->out[i].status != TWC_OK || a->out[b].status != TWC_OK)
      continue;
    snprintf(dir, sizeof dir, "%s/worlds/run-%06zu", a->dir, i);
    snprintf(base, sizeof base, "%s/worlds/run-%06zu", a->dir, b);
    if (twc_dscore_dropped_vs(&a->spec, r, dir, base, &a->out[i], err, sizeof err) != 0)
      fprintf(stderr, PROG ": run %zu: its dropped alerts not compared with the baseline's: %s\n", i, err);
  }
}

static int report(app *a, const opts *o, const twc_runner_stats *st)
{
  twc_campaign c = {.spec = &a->spec, .runs = a->runs, .n = a->n, .out = a->out, .have = a->have, .st = *st,
                    .jobs = (int)o->jobs, .dds = o->dds};
  char err[512];
  if (twc_report_runs(&c, o->out, err, sizeof err) != 0 || twc_report_summary(&c, o->out, o->plots, err, sizeof err) != 0) {
    fprintf(stderr, PROG ": %s\n", err);
    return 1;
  }
  return 0;
}

/* dds mode: the programs, the worlds' folder, root for namespaces. Returns 0, or 1 with a line on stderr. */
static int dds_prepare(app *a, const char *out)
{
  static const char *const NAME[TWC_NPROG] = {"tiltwin-plant", "tiltwin-twin", "tiltwin-monitor", "tiltwin-topic"};
  static const char *const BUILT[TWC_NPROG] = {TWC_BUILT_PLANT, TWC_BUILT_TWIN, TWC_BUILT_MONITOR, TWC_BUILT_TOPIC};
  char err[TWB_DATA_PATH_MAX + 128], sub[TWP_PATH_MAX + 16];
  for (int k = 0; k < TWC_NPROG; k++)
    if (twb_data_program(NAME[k], BUILT[k], a->prog[k], sizeof a->prog[k], err, sizeof err) != 0) {
      fprintf(stderr, PROG ": %s\n", err);
      return 1;
    }
  if (a->spec.n_host > 0 && geteuid() != 0) {
    fprintf(stderr, PROG ": %s: the hosts are network namespaces: needs root (running as uid %ld)\n",
            a->spec.path, (long)geteuid());
    return 1;
  }
  snprintf(sub, sizeof sub, "%s/worlds", out);
  if (mkdir(sub, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, PROG ": %s: %s\n", sub, strerror(errno));
    return 1;
  }
  return 0;
}

int main(int argc, char *argv[])
{
  opts o = {.jobs = 1, .plots = 1, .every = 5.0};
  app *a = calloc(1, sizeof *a);
  twc_runner_stats st;
  char err[768];
  int first, rc = a == NULL ? 1 : twb_cli_parse(PROG, argc, argv, OPTIONS, usage, apply, &o, &first);
  if (rc != 0) {
    free(a);
    return rc == 1 && a != NULL ? 0 : a == NULL ? 1 : TWB_CLI_BAD;
  }
  a->dir = o.out;
  a->pid = (long)getpid();
  if (first != argc - 1 || o.out == NULL) {
    fprintf(stderr, PROG ": needs one SPEC and --out DIR (see --help)\n");
    rc = TWB_CLI_BAD;
  } else if ((rc = twc_spec_load(argv[first], &a->spec, err, sizeof err)) != 0 ||
             (rc = twc_spec_check_mode(&a->spec, o.dds, err, sizeof err)) != 0 ||
             (rc = twc_gen_runs(&a->spec, o.out, &a->runs, &a->n, err, sizeof err)) != 0) {
    fprintf(stderr, PROG ": %s\n", err);
    rc = rc == TWB_EIO || rc == TWB_ENOMEM ? 1 : TWB_CLI_BAD;
  } else if ((a->out = calloc(a->n ? a->n : 1, sizeof *a->out)) == NULL ||
             (a->have = calloc(a->n ? a->n : 1, 1)) == NULL) {
    fprintf(stderr, PROG ": out of memory for %zu runs\n", a->n);
    rc = 1;
  } else if (o.dds && (rc = dds_prepare(a, o.out)) != 0) {
    ;
  } else if ((rc = run_all(a, &o, &st)) == 0) {
    if (o.dds)
      against_baselines(a);
    if ((rc = report(a, &o, &st)) == 0)
      rc = st.stopped ? 130 : 0;
  }
  if (o.dds && a->n > 0) { /* what a killed worker left */
    char prefix[32];
    snprintf(prefix, sizeof prefix, "twc%ldr", a->pid);
    twc_world_sweep(prefix);
  }
  free(a->runs);
  free(a->out);
  free(a->have);
  free(a);
  return rc;
}
