/* tiltwin-reproduce: the source paper's nine situations (three series of
 * three), our ODE plant standing in for its ADAMS runs beside our analytic
 * model about the tilting side's edge (CVODE and the paper's 0.1 s fixed
 * step) and beside the twin engine as it runs; prints one table and writes
 * it as JSON, Markdown, CSV runs and figures (docs/reproduction.md). The
 * options are read here; the trp_*.c files do the rest. */
#include <stdlib.h>
#include <string.h>

#include "trp_internal.h"

static void usage(FILE *f)
{
  fprintf(f, "usage: tiltwin-reproduce [--out DIR] [--scenarios DIR] [--quick] [--no-plots]\n"
             "  --out DIR     write reproduce.json, table.md, runs/*.csv, figures.gp and the figures\n"
             "                fig7_tilting_side.png, fig8_other_side.png, fig9_steering.png into DIR\n"
             "  --scenarios   the folder of the paper_*.json scenarios (default: the source tree's)\n"
             "  --quick       simulate the first 2 s of each situation (the excursion peaks before 1 s)\n"
             "  --no-plots    write everything but the figures (no gnuplot needed)\n");
}

static int parse_args(int argc, char **argv, trp_options *o)
{
  o->out = NULL;
  o->dir = TILTWIN_SOURCE_CONFIG "/scenarios";
  o->quick = 0;
  o->plots = 1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--quick") == 0) {
      o->quick = 1;
    } else if (strcmp(a, "--no-plots") == 0) {
      o->plots = 0;
    } else if (strcmp(a, "--out") == 0 || strcmp(a, "--scenarios") == 0) {
      if (i + 1 >= argc || argv[i + 1][0] == '\0') {
        fprintf(stderr, "tiltwin-reproduce: %s needs a value\n", a);
        return -1;
      }
      *(a[2] == 'o' ? &o->out : &o->dir) = argv[++i];
    } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      exit(0);
    } else {
      fprintf(stderr, "tiltwin-reproduce: unknown argument '%s'\n", a);
      usage(stderr);
      return -1;
    }
  }
  return 0;
}

int main(int argc, char **argv)
{
  trp_options o;
  trp_row rows[TRP_NSIT];
  trp_plant_result *store;
  int rc;
  if (parse_args(argc, argv, &o) != 0 || (o.out != NULL && trp__make_out_dirs(&o) != 0))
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
