/* tiltwin-reproduce: the source paper's nine situations (three series of
 * three), our ODE plant standing in for its ADAMS runs beside our analytic
 * model about the tilting side's edge (CVODE and the paper's 0.1 s fixed
 * step) and beside the twin engine as it runs; prints one table and writes
 * it as JSON, Markdown, CSV runs and figures (docs/reproduction.md). The
 * options are read here; the trp_*.c files do the rest. */
#include <getopt.h>
#include <stdlib.h>
#include <string.h>

#include "trp_internal.h"
#include "twb_cli.h"

#define GO_ON (-1) /* parse_args: run with the options read */

static void usage(FILE *f)
{
  fprintf(f, "usage: " TRP_PROG " [--out DIR] [--scenarios DIR] [--quick] [--no-plots]\n"
             "  --out DIR        write reproduce.json, table.md, runs/*.csv, figures.gp and the figures\n"
             "                   fig7_tilting_side.png, fig8_other_side.png, fig9_steering.png into DIR\n"
             "  --scenarios DIR  the folder of the paper_*.json scenarios (default: the source tree's)\n"
             "  --quick          simulate the first 2 s of each situation (the excursion peaks before 1 s)\n"
             "  --no-plots       write everything but the figures (no gnuplot needed)\n"
             "  -h, --help       print this and exit\n"
             "  --version        print the version and exit\n");
}

enum { OPT_OUT = 256, OPT_SCENARIOS, OPT_QUICK, OPT_NO_PLOTS, OPT_VERSION };

static const struct option LONG_OPTIONS[] = {
  {"out", required_argument, NULL, OPT_OUT},
  {"scenarios", required_argument, NULL, OPT_SCENARIOS},
  {"quick", no_argument, NULL, OPT_QUICK},
  {"no-plots", no_argument, NULL, OPT_NO_PLOTS},
  {"help", no_argument, NULL, 'h'},
  {"version", no_argument, NULL, OPT_VERSION},
  {NULL, 0, NULL, 0},
};

/* optarg as a directory of option name: refused when empty. */
static int take_dir(const char *name, const char **dir)
{
  if (optarg[0] == '\0') {
    fprintf(stderr, TRP_PROG ": option '--%s' needs a value\n", name);
    return TWB_CLI_BAD;
  }
  *dir = optarg;
  return GO_ON;
}

/* Reads the options into o. Returns GO_ON, or the exit status: 0 after
 * --help or --version, TWB_CLI_BAD after one line on stderr. */
static int parse_args(int argc, char **argv, trp_options *o)
{
  int c, rc = GO_ON;
  o->out = NULL;
  o->dir = TILTWIN_SOURCE_CONFIG "/scenarios";
  o->quick = 0;
  o->plots = 1;
  opterr = 0;
  while (rc == GO_ON && (c = getopt_long(argc, argv, ":h", LONG_OPTIONS, NULL)) != -1) {
    switch (c) {
    case OPT_OUT: rc = take_dir("out", &o->out); break;
    case OPT_SCENARIOS: rc = take_dir("scenarios", &o->dir); break;
    case OPT_QUICK: o->quick = 1; break;
    case OPT_NO_PLOTS: o->plots = 0; break;
    case 'h': usage(stdout); return 0;
    case OPT_VERSION: twb_cli_version(TRP_PROG); return 0;
    default: return twb_cli_bad_option(TRP_PROG, c, argv);
    }
  }
  if (rc == GO_ON && optind < argc) {
    fprintf(stderr, TRP_PROG ": unexpected argument '%s'\n", argv[optind]);
    return TWB_CLI_BAD;
  }
  return rc;
}

int main(int argc, char **argv)
{
  trp_options o;
  trp_row rows[TRP_NSIT];
  trp_plant_result *store;
  int rc = parse_args(argc, argv, &o);
  if (rc != GO_ON)
    return rc;
  if (o.out != NULL && trp__make_out_dirs(&o) != 0)
    return 2;
  if ((store = calloc(TRP_NSIT, sizeof *store)) == NULL) {
    fprintf(stderr, TRP_PROG ": out of memory\n");
    return 1;
  }
  memset(rows, 0, sizeof rows);
  rc = trp__run_rows(rows, store, &o);
  if (rc == 0) {
    trp__print_table(rows, &o);
    if (o.out != NULL)
      rc = trp__write_outputs(rows, &o);
  }
  trp__free_plants(store);
  free(store);
  return rc;
}
