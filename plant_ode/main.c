/* tiltwin-plant: the ODE plant process; argument parsing and signals only,
 * the work is in twp_run (libtiltwin_plant). */
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "twb_cli.h"
#include "twb_data.h"
#include "twb_service.h"
#include "twp_run.h"

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig)
{
  (void)sig;
  stop_flag = 1;
}

#define PROG "tiltwin-plant"

static void usage(FILE *f)
{
  fprintf(f,
          "usage: tiltwin-plant run SCENARIO [SCENARIO...] [--log FILE] [--no-dds] [--fast|--realtime]\n"
          "                     [--rate HZ] [--fleet N] [--chassis FILE] [--duration S] [--seed N] [--quiet]\n"
          "                     %s\n"
          "       tiltwin-plant --help | --version\n"
          "Runs the scenarios' vehicles side by side on one simulated clock (docs/plant.md).\n"
          "SCENARIO: a file, or the name of a shipped one (slope_tipover, demo/slope) in the\n"
          "installation's share/tiltwin/scenarios (or $TILTWIN_DATA_DIR/scenarios).\n",
          tw_dds_usage());
}

enum { OPT_LOG = 'l', OPT_NO_DDS = 'n', OPT_FAST = 'f', OPT_REALTIME = 'r', OPT_RATE = 'R', OPT_FLEET = 'F',
       OPT_CHASSIS = 'c', OPT_DURATION = 'd', OPT_SEED = 's', OPT_QUIET = 'q' };

static const struct option run_options[] = {
  {"log", required_argument, NULL, OPT_LOG},           {"no-dds", no_argument, NULL, OPT_NO_DDS},
  {"fast", no_argument, NULL, OPT_FAST},               {"realtime", no_argument, NULL, OPT_REALTIME},
  {"rate", required_argument, NULL, OPT_RATE},         {"fleet", required_argument, NULL, OPT_FLEET},
  {"chassis", required_argument, NULL, OPT_CHASSIS},   {"duration", required_argument, NULL, OPT_DURATION},
  {"seed", required_argument, NULL, OPT_SEED},         {"quiet", no_argument, NULL, OPT_QUIET},
  TWB_CLI_LONG_OPTIONS,                                TW_DDS_LONG_OPTIONS,
  {NULL, 0, NULL, 0}};

/* What "run"'s options set. */
typedef struct run_args {
  twp_run_opts *o;
  int *quiet;
} run_args;

/* twb_cli_option_fn: applies the option getopt_long returned as c. Returns
 * 0, or -1 after saying why on stderr. */
static int apply_option(void *user, int c)
{
  twp_run_opts *o = ((run_args *)user)->o;
  long long n;
  switch (c) {
  case OPT_LOG: o->log_path = optarg; break;
  case OPT_CHASSIS: o->chassis = optarg; break;
  case OPT_NO_DDS: o->use_dds = 0; break;
  case OPT_FAST: o->realtime = 0; break;
  case OPT_REALTIME: o->realtime = 1; break;
  case OPT_QUIET: *((run_args *)user)->quiet = 1; break;
  case OPT_RATE: return twb_cli_number(PROG, "--rate", optarg, 0.1, 1000.0, &o->rate);
  case OPT_DURATION: return twb_cli_number(PROG, "--duration", optarg, 1e-3, 1e6, &o->duration);
  case OPT_FLEET:
    if (twb_cli_whole(PROG, "--fleet", optarg, 1, 1024, &n) != 0)
      return -1;
    o->fleet = (int)n;
    break;
  case OPT_SEED:
    if (twb_cli_whole(PROG, "--seed", optarg, 0, 9007199254740991LL, &n) != 0)
      return -1;
    o->seed = (uint64_t)n;
    o->have_seed = 1;
    break;
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
  return 0;
}

/* Parses "run SCENARIO... [options]" (argv[0] is "run"). Returns 0 to run,
 * 1 when --help or --version was answered, TWB_CLI_BAD on a bad argument. */
static int parse_run(twp_run_opts *o, int argc, char **argv, int *quiet)
{
  run_args args = {o, quiet};
  int first, rc = twb_cli_parse(PROG, argc, argv, run_options, usage, apply_option, &args, &first);
  if (rc != 0)
    return rc;
  if (first >= argc) {
    fprintf(stderr, PROG ": run: no SCENARIO file given (see --help)\n");
    return TWB_CLI_BAD;
  }
  /* getopt_long moved the scenario files, in their order, behind the options. */
  o->scenario = argv[first];
  o->more = (const char *const *)&argv[first + 1];
  o->n_more = argc - first - 1;
  return 0;
}

/* Parses the command line: "run ..." or --help / --version. Returns as
 * parse_run. */
static int parse_args(twp_run_opts *o, int argc, char **argv, int *quiet)
{
  static const char *const commands[] = {"run", NULL};
  int status;
  if (twb_cli_subcommand(PROG, argc, argv, commands, usage, &status) < 0)
    return status == 0 ? 1 : status;
  return parse_run(o, argc - 1, argv + 1, quiet);
}

/* arg as a scenario file: itself when readable or absolute, else the shipped scenario
 * of that name (".json" added when missing) into buf (TWB_DATA_PATH_MAX).
 * NULL with the reason, naming where it looked, on stderr. */
static const char *scenario_path(const char *arg, char *buf)
{
  char rel[TWB_DATA_PATH_MAX], err[2 * TWB_DATA_PATH_MAX];
  size_t n = strlen(arg);
  if (access(arg, R_OK) == 0 || arg[0] == '/')
    return arg; /* a file: twp_run reads it (and says why it cannot) */
  snprintf(rel, sizeof rel, "scenarios/%s%s", arg, n > 5 && strcmp(arg + n - 5, ".json") == 0 ? "" : ".json");
  if (twb_data_find(rel, buf, TWB_DATA_PATH_MAX, err, sizeof err) != 0) {
    fprintf(stderr, PROG ": scenario '%s' is no readable file, and %s\n", arg, err);
    return NULL;
  }
  return buf;
}

/* Replaces o's scenario arguments by their files (scenario_path), in paths
 * (1 + n_more entries of TWB_DATA_PATH_MAX, the caller's). 0, or -1 (said). */
static int resolve_scenarios(twp_run_opts *o, char (*paths)[TWB_DATA_PATH_MAX], const char **files)
{
  if ((files[0] = scenario_path(o->scenario, paths[0])) == NULL)
    return -1;
  for (int i = 0; i < o->n_more; i++)
    if ((files[i + 1] = scenario_path(o->more[i], paths[i + 1])) == NULL)
      return -1;
  o->scenario = files[0];
  o->more = files + 1;
  return 0;
}

static int install_signals(void)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  return (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0) ? -1 : 0;
}

int main(int argc, char **argv)
{
  twp_run_opts o;
  twp_run_stats st;
  char err[512], (*paths)[TWB_DATA_PATH_MAX] = NULL;
  const char **files = NULL;
  twb_service svc;
  int quiet = 0, rc;
  twp_run_opts_default(&o);
  if ((rc = parse_args(&o, argc, argv, &quiet)) != 0)
    return rc == 1 ? TWP_RUN_OK : TWP_RUN_BADINPUT;
  if ((paths = malloc((size_t)(o.n_more + 1) * sizeof *paths)) == NULL ||
      (files = malloc((size_t)(o.n_more + 1) * sizeof *files)) == NULL) {
    fprintf(stderr, PROG ": out of memory\n");
    free(paths);
    return TWP_RUN_FAILED;
  }
  if (resolve_scenarios(&o, paths, files) != 0) {
    rc = TWP_RUN_BADINPUT;
    goto free_paths;
  }
  if (install_signals() != 0) {
    perror("tiltwin-plant: sigaction");
    rc = TWP_RUN_FAILED;
    goto free_paths;
  }
  o.stop = &stop_flag;
  twb_service_init(&svc);
  o.service = &svc;
  if ((rc = twp_run(&o, &st, err, sizeof err)) != TWP_RUN_OK)
    fprintf(stderr, "tiltwin-plant: %s\n", err);
  else if (!quiet)
    fprintf(stderr, "tiltwin-plant: %.3f s simulated in %.3f s (%.1fx real time), %lld steps, %lld samples, %d tipped over%s\n",
            st.sim_time, st.wall_time, st.wall_time > 0 ? st.sim_time / st.wall_time : 0.0, st.steps, st.samples,
            st.tipped, stop_flag ? " (stopped by signal)" : "");
free_paths:
  free(paths);
  free(files);
  return rc;
}
