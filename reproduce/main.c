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

enum { OPT_OUT = 256, OPT_SCENARIOS, OPT_QUICK, OPT_NO_PLOTS };

static const struct option LONG_OPTIONS[] = {
  {"out", required_argument, NULL, OPT_OUT},
  {"scenarios", required_argument, NULL, OPT_SCENARIOS},
  {"quick", no_argument, NULL, OPT_QUICK},
  {"no-plots", no_argument, NULL, OPT_NO_PLOTS},
  TWB_CLI_LONG_OPTIONS,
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
  return 0;
}

/* twb_cli_option_fn: one of tiltwin-reproduce's own options into the trp_options. */
static int apply_option(void *user, int c)
{
  trp_options *o = user;
  switch (c) {
  case OPT_OUT: return take_dir("out", &o->out);
  case OPT_SCENARIOS: return take_dir("scenarios", &o->dir);
  case OPT_QUICK: o->quick = 1; return 0;
  case OPT_NO_PLOTS: o->plots = 0; return 0;
  default: return TWB_CLI_BAD;
  }
}

int main(int argc, char **argv)
{
  trp_options o;
  trp_row rows[TRP_NSIT];
  trp_plant_result *store;
  int rc;
  o.out = NULL;
  o.dir = TILTWIN_SOURCE_CONFIG "/scenarios";
  o.quick = 0;
  o.plots = 1;
  if ((rc = twb_cli_parse(TRP_PROG, argc, argv, LONG_OPTIONS, usage, apply_option, &o, NULL)) != 0)
    return rc == 1 ? 0 : rc;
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
