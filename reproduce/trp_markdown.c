/* trp_markdown: table.md: the table, the series errors and the findings in
 * Markdown. */
#include <math.h>

#include "trp_internal.h"

static void md_series(FILE *f, const trp_row *rows)
{
  fprintf(f, "| series | CVODE vs plant | fixed 0.1 s vs plant | twin vs plant | tyres vs plant | paper*: calculation "
             "vs ADAMS |\n| --- | ---: | ---: | ---: | ---: | ---: |\n");
  for (int s = 1; s <= TRP_NSERIES; s++) {
    char e[4][TRP_CELL];
    const int m[4] = {0, 1, TRP_TWIN, TRP_TYRES};
    for (int k = 0; k < 4; k++)
      trp__fmt(e[k], trp__series_error(rows, s, m[k]), 2, 0);
    fprintf(f, "| %d | %s | %s | %s | %s | %s |\n", s, e[0], e[1], e[2], e[3], trp__paper_series_error[s - 1].text);
  }
}

static void md_findings(FILE *f, const trp_row *rows)
{
  trp_verdict v[TRP_NVERDICT];
  fprintf(f, "| adjustment |");
  for (int k = 0; k < TRP_NVERDICT; k++)
    fprintf(f, " %s |", trp__verdict_key[k]);
  fprintf(f, "\n| --- |");
  for (int k = 0; k < TRP_NVERDICT; k++)
    fprintf(f, " --- |");
  fprintf(f, "\n");
  for (int i = 0; i < TRP_NSIT; i++) {
    if (isnan(rows[i].sit->adams_change.v))
      continue;
    trp__row_verdicts(rows, &rows[i], v);
    fprintf(f, "| %s |", rows[i].sit->name);
    for (int k = 0; k < TRP_NVERDICT; k++)
      fprintf(f, " %s |", trp__verdict_name[v[k]]);
    fprintf(f, "\n");
  }
  fprintf(f, "| lifting the tilting side beats shortening the other side |");
  for (int k = 0; k < TRP_NVERDICT; k++)
    fprintf(f, " %s |", trp__yes_no(trp__lift_beats_shorten(rows, k)));
  fprintf(f, "\n");
}

int trp__write_markdown(const trp_row *rows, const trp_options *o, const char *path)
{
  FILE *f = trp__open_out(path);
  if (f == NULL)
    return 1;
  fprintf(f, "# The paper's nine situations: plant against model%s\n\n", o->quick ? " (quick: first 2 s)" : "");
  fprintf(f, "Written by " TRP_PROG " (docs/reproduction.md defines every column). Peak tilt in deg, "
             "negative = to the left; accel = the average tilting angular acceleration (deg/s^2) of the "
             "first excursion; change = its change rate against no adjustment (%%). plant = our ODE plant "
             "(for the paper's ADAMS); CVODE, fixed = our model about the tilting side's edge (CVODE, the "
             "paper's 0.1 s step); twin = the twin engine as it runs; tyres = the machine as a free body on its "
             "tyres (tyres that slide only); * = the paper's numbers, quoted.\n\n");
  char setup[512];
  trp__setup_line(o, setup, sizeof setup);
  fprintf(f, "%c%s.\n\n", setup[0] - 32, setup + 1);
  trp__md_table(f, rows);
  fprintf(f, "\nMean |change of model - change of plant| over each series' two adjustments (%%):\n\n");
  md_series(f, rows);
  fprintf(f, "\nThe paper's findings (helps: average acceleration up and |peak| down; hurts: both the "
             "other way; mixed: one each):\n\n");
  md_findings(f, rows);
  return trp__close_out(f, path);
}
