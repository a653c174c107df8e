/* tiltwin-plant: the ODE plant process; argument parsing and signals only,
 * the work is in twp_run (libtiltwin_plant). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "twb_cli.h"
#include "twp_run.h"

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig)
{
  (void)sig;
  stop_flag = 1;
}

static void usage(FILE *f)
{
  fprintf(f,
          "usage: tiltwin-plant run SCENARIO [SCENARIO...] [--log FILE] [--no-dds] [--fast|--realtime] [--rate HZ]\n"
          "                     [--fleet N] [--chassis FILE] [--duration S] [--seed N] [--quiet] %s\n",
          tw_dds_usage());
}

/* Parses a number option's value into *out within [lo, hi]; 0 or -1. */
static int num_arg(int argc, char **argv, int *i, double lo, double hi, double *out)
{
  const char *name = argv[*i];
  if (*i + 1 >= argc) {
    fprintf(stderr, "tiltwin-plant: %s needs a value\n", name);
    return -1;
  }
  return twb_cli_number("tiltwin-plant", name, argv[++*i], lo, hi, out);
}

static int str_arg(int argc, char **argv, int *i, const char **out)
{
  if (*i + 1 >= argc) {
    fprintf(stderr, "tiltwin-plant: %s needs a value\n", argv[*i]);
    return -1;
  }
  *out = argv[++*i];
  return 0;
}

static int parse_option(twp_run_opts *o, int argc, char **argv, int *i, int *quiet)
{
  const char *a = argv[*i];
  double x;
  if (strcmp(a, "--log") == 0)
    return str_arg(argc, argv, i, &o->log_path);
  if (strcmp(a, "--chassis") == 0)
    return str_arg(argc, argv, i, &o->chassis);
  if (strcmp(a, "--no-dds") == 0)
    o->use_dds = 0;
  else if (strcmp(a, "--fast") == 0)
    o->realtime = 0;
  else if (strcmp(a, "--realtime") == 0)
    o->realtime = 1;
  else if (strcmp(a, "--quiet") == 0)
    *quiet = 1;
  else if (strcmp(a, "--rate") == 0)
    return num_arg(argc, argv, i, 0.1, 1000.0, &o->rate);
  else if (strcmp(a, "--duration") == 0)
    return num_arg(argc, argv, i, 1e-3, 1e6, &o->duration);
  else if (strcmp(a, "--fleet") == 0) {
    if (num_arg(argc, argv, i, 1, 1024, &x) != 0 || x != floor(x))
      return -1;
    o->fleet = (int)x;
  } else if (strcmp(a, "--seed") == 0) {
    if (num_arg(argc, argv, i, 0, 9007199254740991.0, &x) != 0 || x != floor(x))
      return -1;
    o->seed = (uint64_t)x;
    o->have_seed = 1;
  } else {
    fprintf(stderr, "tiltwin-plant: unknown option %s\n", a);
    return -1;
  }
  return 0;
}

static int parse_args(twp_run_opts *o, int argc, char **argv, int *quiet)
{
  char err[256];
  if (argc < 3 || strcmp(argv[1], "run") != 0) {
    usage(stderr);
    return -1;
  }
  o->scenario = argv[2];
  /* Further scenario files (arguments up to the first option) run beside it. */
  o->more = (const char *const *)&argv[3];
  for (o->n_more = 0; 3 + o->n_more < argc && argv[3 + o->n_more][0] != '-'; o->n_more++)
    ;
  for (int i = 3 + o->n_more; i < argc; i++) {
    int rc = tw_dds_parse_arg(&o->dds, argc, argv, &i, err, sizeof err);
    if (rc < 0) {
      fprintf(stderr, "tiltwin-plant: %s\n", err);
      return -1;
    }
    if (rc == 0 && parse_option(o, argc, argv, &i, quiet) != 0)
      return -1;
  }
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
  char err[512];
  int quiet = 0, rc;
  if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
    usage(stdout);
    return 0;
  }
  twp_run_opts_default(&o);
  if (parse_args(&o, argc, argv, &quiet) != 0)
    return TWP_RUN_BADINPUT;
  if (install_signals() != 0) {
    perror("tiltwin-plant: sigaction");
    return TWP_RUN_FAILED;
  }
  o.stop = &stop_flag;
  rc = twp_run(&o, &st, err, sizeof err);
  if (rc != TWP_RUN_OK) {
    fprintf(stderr, "tiltwin-plant: %s\n", err);
    return rc;
  }
  if (!quiet)
    fprintf(stderr, "tiltwin-plant: %.3f s simulated in %.3f s (%.1fx real time), %lld steps, %lld samples, %d tipped over%s\n",
            st.sim_time, st.wall_time, st.wall_time > 0 ? st.sim_time / st.wall_time : 0.0, st.steps, st.samples,
            st.tipped, stop_flag ? " (stopped by signal)" : "");
  return TWP_RUN_OK;
}
