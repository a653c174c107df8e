/* trp_table: the table's columns and cells, printed as text on stdout with
 * the series errors and the findings, and as Markdown rows for table.md. */
#include <math.h>

#include "trp_internal.h"

/* The table's columns: Markdown header, text width, left-aligned, a "|"
 * after it in the text table (end of a group). */
#define NCOL 25
typedef struct column {
  const char *md;
  int width, left, bar;
} column;
static const column COL[NCOL] = {
  {"s", 1, 1, 0},            {"situation", 14, 1, 0},    {"start (s)", 5, 0, 0},     {"rate0 (deg/s)", 6, 0, 1},
  {"peak plant", 6, 0, 0},   {"peak CVODE", 6, 0, 0},    {"peak fixed", 6, 0, 0},    {"peak twin", 6, 0, 0},
  {"peak tyres", 6, 0, 0},   {"peak ADAMS*", 6, 0, 0},   {"peak calc*", 6, 0, 1},    {"accel plant", 6, 0, 0},
  {"accel CVODE", 6, 0, 0},  {"accel fixed", 6, 0, 0},   {"accel twin", 6, 0, 0},    {"accel tyres", 6, 0, 0},
  {"accel ADAMS*", 6, 0, 0}, {"accel calc*", 6, 0, 1},   {"change plant", 6, 0, 0},  {"change CVODE", 6, 0, 0},
  {"change fixed", 6, 0, 0}, {"change tyres", 6, 0, 0},  {"change ADAMS*", 6, 0, 0}, {"change calc*", 6, 0, 1},
  {"twin scan", 5, 1, 0},
};
typedef char cell_text[TRP_CELL];

void trp__fmt(char c[TRP_CELL], double v, int prec, int with_sign)
{
  if (!isfinite(v))
    snprintf(c, sizeof(cell_text), "n/a");
  else
    snprintf(c, sizeof(cell_text), with_sign ? "%+.*f" : "%.*f", prec, v);
}

/* The paper's number as it prints it (a sign added when signed), or "n/a". */
static void quote(cell_text c, const trp_quoted *q, int with_sign)
{
  if (q->text == NULL)
    snprintf(c, sizeof(cell_text), "n/a");
  else
    snprintf(c, sizeof(cell_text), "%s%s", with_sign && q->text[0] != '-' ? "+" : "", q->text);
}

/* Seven cells from k on: plant, CVODE, fixed, twin, tyres, ADAMS*, calc*. */
static int model_cells(const trp_row *r, double (*of)(const trp_row *, int), double plant, const trp_quoted *adams,
                       const trp_quoted *calc, int prec, cell_text *c, int k)
{
  trp__fmt(c[k++], plant, prec, 0);
  for (int m = 0; m < TRP_NMODEL; m++)
    trp__fmt(c[k++], of(r, m), prec, 0);
  quote(c[k++], adams, 0);
  quote(c[k++], calc, 0);
  return k;
}

/* The row's cells, in COL's order. */
static void row_cells(const trp_row *rows, const trp_row *r, cell_text c[NCOL])
{
  const trp_situation *s = r->sit;
  double ch[TRP_NCHANGE];
  int k = 4;
  snprintf(c[0], sizeof c[0], "%d", s->series);
  snprintf(c[1], sizeof c[1], "%s", s->name);
  trp__fmt(c[2], r->plant->x.t_start, 3, 0);
  trp__fmt(c[3], r->plant->x.w0 / TWB_RAD_PER_DEG, 1, 0);
  k = model_cells(r, trp__model_peak_signed, trp__plant_peak_signed(r), &s->adams_peak, &s->calc_peak, 2, c, k);
  k = model_cells(r, trp__model_accel, trp__plant_accel(r), &s->adams_accel, &s->calc_accel, 1, c, k);
  if (isnan(s->adams_change.v)) {
    for (int i = 0; i < 6; i++)
      snprintf(c[k++], sizeof c[0], "-");
  } else {
    trp__row_changes(rows, r, ch);
    for (int i = 0; i < 1 + TRP_NMETHOD; i++)
      trp__fmt(c[k++], ch[i], 2, 1);
    trp__fmt(c[k++], ch[1 + TRP_TYRES], 2, 1);
    quote(c[k++], &s->adams_change, 1);
    quote(c[k++], &s->calc_change, 1);
  }
  snprintf(c[k], sizeof c[0], "%d/%d", r->plant->scan_tracking, r->plant->scan_n);
}

static void print_row(const trp_row *rows, const trp_row *r)
{
  cell_text c[NCOL];
  row_cells(rows, r, c);
  for (int i = 0; i < NCOL; i++) {
    printf(COL[i].left ? "%s%-*s" : "%s%*s", i ? " " : "", COL[i].width, c[i]);
    if (COL[i].bar)
      printf(" |");
  }
  printf("\n");
}

/* One line of words in the findings' columns: the first padded, the last
 * ending the line. */
static void print_findings_line(const char *label, const char *const word[TRP_NVERDICT])
{
  printf("  %-14s", label);
  for (int k = 0; k < TRP_NVERDICT; k++)
    printf(k + 1 < TRP_NVERDICT ? " %-12s" : " %s\n", word[k]);
}

static void print_verdicts(const trp_row *rows, const trp_row *r)
{
  trp_verdict v[TRP_NVERDICT];
  const char *word[TRP_NVERDICT];
  if (isnan(r->sit->adams_change.v))
    return;
  trp__row_verdicts(rows, r, v);
  for (int k = 0; k < TRP_NVERDICT; k++)
    word[k] = trp__verdict_name[v[k]];
  print_findings_line(r->sit->name, word);
}

static void print_lift_beats_shorten(const trp_row *rows)
{
  const char *word[TRP_NVERDICT];
  for (int k = 0; k < TRP_NVERDICT; k++)
    word[k] = trp__yes_no(trp__lift_beats_shorten(rows, k));
  print_findings_line("lift > o.short", word);
}

static void print_header(const trp_options *o)
{
  char setup[512];
  trp__setup_line(o, setup, sizeof setup);
  printf(TRP_PROG ": the paper's nine situations%s; plant = our ODE plant (for the paper's ADAMS), CVODE / fixed =\n"
         "our model about the tilting side's edge (CVODE / the paper's 0.1 s step), twin = the twin engine as it runs,\n"
         "tyres = the machine as a free body on its tyres (tyres that slide only)\n",
         o->quick ? " [quick]" : "");
  printf("tilt: negative = to the left; start = free-tilt start (largest outward rate), rate0 = plant's rate there;\n"
         "peak = first excursion's peak; avg accel = start rate / time from start to peak; n/a = no such number\n");
  printf("%s\n", setup);
  printf("%-16s %5s %6s |%-49s |%-49s |%-42s | %s\n", "", "start", "rate0", " peak tilt (deg)",
         " avg tilt accel (deg/s^2)", " change of avg accel (%)", "twin");
  printf("%-16s %5s %6s |", "s situation", "(s)", "(dps)");
  for (int k = 0; k < 2; k++)
    printf(" %6s %6s %6s %6s %6s %6s %6s |", "plant", "CVODE", "fixed", "twin", "tyres", "ADAMS*", "calc*");
  printf(" %6s %6s %6s %6s %6s %6s | %s\n", "plant", "CVODE", "fixed", "tyres", "ADAMS*", "calc*", "scan");
}

void trp__print_table(const trp_row *rows, const trp_options *o)
{
  print_header(o);
  for (int i = 0; i < TRP_NSIT; i++)
    print_row(rows, &rows[i]);
  printf("* the paper's numbers, quoted (ADAMS simulation and its calculation); every other number is computed in this run\n");
  printf("twin scan k/n: of the n published samples from contact to peak, fed with those before to one twin engine,\n"
         "k gave a prediction of this excursion (its critical edge on the tilting side and a rising tilt)\n");
  printf("mean |change of model - change of plant| over each series' two adjustments (%%):\n");
  for (int s = 1; s <= TRP_NSERIES; s++) {
    cell_text e[4];
    const int m[4] = {0, 1, TRP_TWIN, TRP_TYRES};
    for (int k = 0; k < 4; k++)
      trp__fmt(e[k], trp__series_error(rows, s, m[k]), 2, 0);
    printf("  series %d: CVODE %5s  fixed %5s  twin %5s  tyres %5s  (paper*, its calculation vs ADAMS: %s)\n", s, e[0],
           e[1], e[2], e[3], trp__paper_series_error[s - 1].text);
  }
  printf("the paper's findings (helps: avg accel up and |peak| down; hurts: both the other way):\n");
  print_findings_line("", trp__verdict_key);
  for (int i = 0; i < TRP_NSIT; i++)
    print_verdicts(rows, &rows[i]);
  print_lift_beats_shorten(rows);
}

static void md_line(FILE *f, cell_text *c, int n)
{
  for (int i = 0; i < n; i++)
    fprintf(f, "| %s ", c[i]);
  fprintf(f, "|\n");
}

void trp__md_table(FILE *f, const trp_row *rows)
{
  cell_text c[NCOL];
  for (int i = 0; i < NCOL; i++)
    snprintf(c[i], sizeof c[i], "%s", COL[i].md);
  md_line(f, c, NCOL);
  for (int i = 0; i < NCOL; i++)
    snprintf(c[i], sizeof c[i], "%s", COL[i].left ? "---" : "---:");
  md_line(f, c, NCOL);
  for (int i = 0; i < TRP_NSIT; i++) {
    row_cells(rows, &rows[i], c);
    md_line(f, c, NCOL);
  }
}
