/* tiltwin-reproduce: the source paper's nine situations (three series of
 * three), our ODE plant standing in for its ADAMS runs beside our analytic
 * model about the tilting side's edge (CVODE and the paper's 0.1 s fixed
 * step) and beside the twin engine as it runs; prints one table and writes
 * it as JSON, Markdown, CSV runs and figures (docs/reproduction.md). The
 * options are read here; the trp_*.c files do the rest. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "trp_internal.h"
#include "twb_cli.h"
#include "twb_data.h"


static void usage(FILE *f)
{
  fprintf(f, "usage: " TRP_PROG " [--out DIR] [--scenarios DIR] [--quick] [--no-plots] [--tyre stick|adams]\n"
             "                         [--hump-height M | --calibrate]\n"
             "  --out DIR        write reproduce.json, table.md, runs/*.csv, figures.gp and the figures\n"
             "                   fig7_tilting_side.png, fig8_other_side.png, fig9_steering.png into DIR\n"
             "  --scenarios DIR  the folder of the paper_*.json scenarios (default: the installation's,\n"
             "                   PREFIX/share/tiltwin/scenarios, or $TILTWIN_DATA_DIR/scenarios)\n"
             "  --quick          simulate the first 2 s of each situation (the excursion peaks before 1 s)\n"
             "  --no-plots       write everything but the figures (no gnuplot needed)\n"
             "  --tyre MODE      stick: tyres that grip (default); adams: the paper's ADAMS tyre, each\n"
             "                   situation's paper_*_adams.json\n"
             "  --hump-height M  the obstacle's height in m (0.05..0.6) instead of the scenarios'\n"
             "  --calibrate      the table with the scenarios' hump, then the hump's height fitted on the\n"
             "                   no-adjustment run alone to the paper's ADAMS peak (-13.57 deg) and the table\n"
             "                   again at that height; --out gets the calibrated run (table_uncalibrated.md too)\n"
             "  -h, --help       print this and exit\n"
             "  --version        print the version and exit\n");
}

enum { OPT_OUT = 256, OPT_SCENARIOS, OPT_QUICK, OPT_NO_PLOTS, OPT_TYRE, OPT_HUMP, OPT_CALIBRATE };

static const struct option LONG_OPTIONS[] = {
  {"out", required_argument, NULL, OPT_OUT},
  {"scenarios", required_argument, NULL, OPT_SCENARIOS},
  {"quick", no_argument, NULL, OPT_QUICK},
  {"no-plots", no_argument, NULL, OPT_NO_PLOTS},
  {"tyre", required_argument, NULL, OPT_TYRE},
  {"hump-height", required_argument, NULL, OPT_HUMP},
  {"calibrate", no_argument, NULL, OPT_CALIBRATE},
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
  case OPT_TYRE:
    if (strcmp(optarg, "stick") != 0 && strcmp(optarg, "adams") != 0) {
      fprintf(stderr, TRP_PROG ": --tyre: '%s' is not stick or adams\n", optarg);
      return TWB_CLI_BAD;
    }
    o->adams = strcmp(optarg, "adams") == 0;
    return 0;
  case OPT_HUMP: return twb_cli_number(TRP_PROG, "--hump-height", optarg, 0.05, 0.6, &o->hump_height) ? TWB_CLI_BAD : 0;
  case OPT_CALIBRATE: o->calibrate = 1; return 0;
  default: return TWB_CLI_BAD;
  }
}

/* Runs the nine rows under o and prints their table; the runs' results
 * stay in rows and store (the caller frees store's traces). */
static int run_table(trp_row rows[TRP_NSIT], trp_plant_result *store, trp_options *o)
{
  int rc;
  if (!isnan(o->hump_height) && (rc = trp__write_variants(o)) != 0)
    return rc;
  memset(rows, 0, TRP_NSIT * sizeof rows[0]);
  memset(store, 0, TRP_NSIT * sizeof store[0]);
  if ((rc = trp__run_rows(rows, store, o)) == 0)
    trp__print_table(rows, o);
  return rc;
}

/* The table at the scenarios' hump (its Markdown as table_uncalibrated.md),
 * then the fit, and o left at the fitted height. */
static int uncalibrated_then_fit(trp_row rows[TRP_NSIT], trp_plant_result *store, trp_options *o)
{
  char md[TWP_PATH_MAX + 64];
  double h, peak;
  int rc = run_table(rows, store, o);
  if (rc == 0 && o->out != NULL)
    rc = trp__out_path(md, sizeof md, o->out, "table_uncalibrated.md") || trp__write_markdown(rows, o, md);
  trp__free_plants(store);
  if (rc == 0 && (rc = trp__calibrate(o, &h, &peak)) == 0) {
    o->fitted_peak = peak;
    printf("\n");
  }
  return rc;
}

int main(int argc, char **argv)
{
  trp_options o;
  trp_row rows[TRP_NSIT];
  trp_plant_result *store;
  char scen[TWB_DATA_PATH_MAX], err[TWB_DATA_PATH_MAX + 256];
  int rc;
  memset(&o, 0, sizeof o);
  o.dir = NULL; /* the installation's scenarios (twb_data) */
  o.plots = 1;
  o.hump_height = NAN;
  if ((rc = twb_cli_parse(TRP_PROG, argc, argv, LONG_OPTIONS, usage, apply_option, &o, NULL)) != 0)
    return rc == 1 ? 0 : rc;
  if (o.calibrate && !isnan(o.hump_height)) {
    fprintf(stderr, TRP_PROG ": --calibrate fits the hump's height: give it or --hump-height, not both\n");
    return TWB_CLI_BAD;
  }
  if (o.dir == NULL) {
    if (twb_data_find("scenarios/paper_obstacle.json", scen, sizeof scen, err, sizeof err) != 0) {
      fprintf(stderr, TRP_PROG ": %s\n", err);
      return 2;
    }
    scen[strlen(scen) - strlen("/paper_obstacle.json")] = '\0';
    o.dir = scen;
  }
  if (o.out != NULL && trp__make_out_dirs(&o) != 0)
    return 2;
  if ((store = calloc(TRP_NSIT, sizeof *store)) == NULL) {
    fprintf(stderr, TRP_PROG ": out of memory\n");
    return 1;
  }
  rc = o.calibrate ? uncalibrated_then_fit(rows, store, &o) : 0;
  if (rc == 0)
    rc = run_table(rows, store, &o);
  if (rc == 0 && o.out != NULL)
    rc = trp__write_outputs(rows, &o);
  trp__free_plants(store);
  trp__remove_variants(&o);
  free(store);
  return rc;
}
