/* trp_figures: the paper's Figures 7-9 from the CSV runs: figures.gp, and
 * gnuplot run on it unless --no-plots. */
#include <math.h>

#include "trp_internal.h"
#include "trp_plot.h"

static const char *const FIGURE_PNG[TRP_NSERIES] = {"fig7_tilting_side.png", "fig8_other_side.png",
                                                    "fig9_steering.png"};
static const char *const FIGURE_TITLE[TRP_NSERIES] = {
  "Figure 7: the tilting-side legs lifted or shortened at 60 deg/s^2",
  "Figure 8: the other-side legs lifted or shortened at 60 deg/s^2",
  "Figure 9: steering toward and away from the tilting side at 30 deg/s^2"};

/* Figure of series s: tilting angular velocity of each situation, plant
 * (solid), CVODE (dashed) and the fixed step (dotted), from just before
 * the contact to after the latest peak. */
static void series_figure(const trp_row *rows, int s, trp_figure *g, char names[][128], char titles[][96])
{
  int colour = 0;
  g->png = FIGURE_PNG[s - 1];
  g->title = FIGURE_TITLE[s - 1];
  g->xlabel = "time (s)";
  g->ylabel = "tilting angular velocity toward the tilting side (deg/s)";
  g->xmin = INFINITY;
  g->xmax = -INFINITY;
  g->n = 0;
  for (int i = 0; i < TRP_NSIT; i++) {
    const trp_row *r = trp__row_named(rows, rows[i].sit->name);
    if (rows[i].sit->series != s)
      continue;
    g->xmin = fmin(g->xmin, r->plant->t_contact - 0.05);
    g->xmax = fmax(g->xmax, r->plant->x.t_peak + 0.3);
    for (int src = 0; src <= TRP_NMETHOD; src++, g->n++) {
      trp_curve *c = &g->curve[g->n];
      trp__run_csv_name(names[g->n], 128, r, src);
      snprintf(titles[g->n], 96, "%s: %s", r->sit->name,
               src == 0 ? "plant" : src == 1 ? "model, CVODE" : "model, 0.1 s step");
      c->csv = names[g->n];
      c->xcol = 1;
      c->ycol = src == 0 ? 4 : 3;
      c->title = titles[g->n];
      c->colour = colour;
      c->dash = src;
    }
    colour++;
  }
}

int trp__write_figures(const trp_row *rows, const trp_options *o)
{
  trp_figure fig[TRP_NSERIES];
  char names[TRP_NSERIES][TRP_PLOT_MAXCURVES][128], titles[TRP_NSERIES][TRP_PLOT_MAXCURVES][96];
  char path[TWP_PATH_MAX + 64], err[TWP_PATH_MAX + 128];
  FILE *f;
  for (int s = 1; s <= TRP_NSERIES; s++)
    series_figure(rows, s, &fig[s - 1], names[s - 1], titles[s - 1]);
  if (trp__out_path(path, sizeof path, o->out, "figures.gp") != 0 || (f = trp__open_out(path)) == NULL)
    return 1;
  if (trp_plot_script(f, fig, TRP_NSERIES) != 0) {
    fprintf(stderr, TRP_PROG ": %s: a title or file name with a single quote\n", path);
    fclose(f);
    return 1;
  }
  if (trp__close_out(f, path) != 0)
    return 1;
  if (!o->plots)
    return 0;
  if (trp_plot_run(o->out, "figures.gp", err, sizeof err) != 0) {
    fprintf(stderr, TRP_PROG ": %s\n", err);
    return 1;
  }
  return 0;
}
