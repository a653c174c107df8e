/* trp_plot: the files tiltwin-reproduce writes besides its JSON: runs as
 * CSV, and figures drawn by gnuplot from a script it writes next to them
 * (so a reader can restyle and redraw them by hand). */
#ifndef TRP_PLOT_H
#define TRP_PLOT_H

#include <stddef.h>
#include <stdio.h>

#define TRP_PLOT_MAXCURVES 12

/* Writes a CSV file: the header line, then nrow rows of ncol numbers
 * (col[c][r], "%.9g"; a non-finite value is written empty). Returns 0, or
 * -1 with the reason (naming path) in err. */
int trp_csv_write(const char *path, const char *header, int ncol, const double *const *col, int nrow,
                  char *err, size_t errlen);

/* One curve of a figure: columns x and y (1-based) of a CSV file. */
typedef struct trp_curve {
  const char *csv;   /* path relative to the output directory (no single quote) */
  int xcol, ycol;
  const char *title; /* legend text (no single quote) */
  int colour;        /* 0..5: one colour per situation */
  int dash;          /* 0 solid (measured), 1 dashed, 2 dotted (models) */
} trp_curve;

/* One PNG figure. */
typedef struct trp_figure {
  const char *png;               /* file name relative to the output directory */
  const char *title, *xlabel, *ylabel;
  double xmin, xmax;             /* x range (a NAN bound: gnuplot's autoscale) */
  int n;
  trp_curve curve[TRP_PLOT_MAXCURVES];
} trp_figure;

/* Writes a gnuplot script drawing the figures (pngcairo, 900 x 560) to f.
 * Returns 0 or -1 (a write failed, or a string holds a single quote). */
int trp_plot_script(FILE *f, const trp_figure *fig, int nfig);

/* Runs `gnuplot SCRIPT` with dir as working directory. Returns 0, or -1
 * with the reason in err (gnuplot missing, failed or killed). */
int trp_plot_run(const char *dir, const char *script, char *err, size_t errlen);

#endif
