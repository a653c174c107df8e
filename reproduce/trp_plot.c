/* trp_plot: CSV files and gnuplot figures for tiltwin-reproduce. */
#define _POSIX_C_SOURCE 200809L
#include "trp_plot.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* One colour per situation within a figure (colour-blind safe: Okabe-Ito). */
static const char *const COLOUR[6] = {"#000000", "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00"};

static int write_row(FILE *f, int ncol, const double *const *col, int r)
{
  for (int c = 0; c < ncol; c++) {
    if (c > 0 && fputc(',', f) == EOF)
      return -1;
    if (isfinite(col[c][r]) && fprintf(f, "%.9g", col[c][r]) < 0)
      return -1;
  }
  return fputc('\n', f) == EOF ? -1 : 0;
}

int trp_csv_write(const char *path, const char *header, int ncol, const double *const *col, int nrow,
                  char *err, size_t errlen)
{
  FILE *f = fopen(path, "w");
  int rc = 0;
  if (f == NULL) {
    snprintf(err, errlen, "%s: %s", path, strerror(errno));
    return -1;
  }
  if (fprintf(f, "%s\n", header) < 0)
    rc = -1;
  for (int r = 0; r < nrow && rc == 0; r++)
    rc = write_row(f, ncol, col, r);
  if (fclose(f) != 0)
    rc = -1;
  if (rc != 0)
    snprintf(err, errlen, "%s: write failed", path);
  return rc;
}

static int script_curve(FILE *f, const trp_curve *c, int last)
{
  static const char *const DASH[3] = {"lw 2.2 dt 1", "lw 1.6 dt 2", "lw 1.6 dt 3"};
  int d = c->dash >= 0 && c->dash < 3 ? c->dash : 0;
  return fprintf(f, "  '%s' using %d:%d with lines lc rgb '%s' %s title '%s' noenhanced%s\n", c->csv, c->xcol, c->ycol,
                 COLOUR[c->colour % 6], DASH[d], c->title, last ? "" : ", \\") < 0
             ? -1
             : 0;
}

/* 1 when a string to be quoted in the script holds a single quote. */
static int quote_in(const trp_figure *g)
{
  int bad = strchr(g->png, '\'') || strchr(g->title, '\'') || strchr(g->xlabel, '\'') || strchr(g->ylabel, '\'');
  for (int i = 0; i < g->n; i++)
    bad |= strchr(g->curve[i].csv, '\'') || strchr(g->curve[i].title, '\'');
  return bad;
}

static int script_figure(FILE *f, const trp_figure *g)
{
  int rc;
  if (quote_in(g))
    return -1;
  rc = fprintf(f, "\nset output '%s'\nset title '%s'\nset xlabel '%s'\nset ylabel '%s'\n", g->png, g->title,
                   g->xlabel, g->ylabel) < 0;
  if (isfinite(g->xmin) && isfinite(g->xmax))
    rc |= fprintf(f, "set xrange [%.6g:%.6g]\n", g->xmin, g->xmax) < 0;
  else
    rc |= fprintf(f, "set autoscale x\n") < 0;
  rc |= fprintf(f, "plot \\\n") < 0;
  for (int i = 0; i < g->n && rc == 0; i++)
    rc = script_curve(f, &g->curve[i], i + 1 == g->n);
  return rc ? -1 : 0;
}

int trp_plot_script(FILE *f, const trp_figure *fig, int nfig)
{
  int rc = fprintf(f, "# written by tiltwin-reproduce; redraw with: gnuplot figures.gp (in this folder)\n"
                      "set terminal pngcairo size 900,560 font 'sans,10'\n"
                      "set datafile separator ','\n"
                      "set key bottom left box opaque\n"
                      "set grid\n"
                      "set xzeroaxis lt -1\n") < 0 ? -1 : 0;
  for (int i = 0; i < nfig && rc == 0; i++)
    rc = script_figure(f, &fig[i]);
  if (rc == 0 && fprintf(f, "\nunset output\n") < 0)
    rc = -1;
  return rc;
}

int trp_plot_run(const char *dir, const char *script, char *err, size_t errlen)
{
  int status;
  pid_t pid = fork();
  if (pid < 0) {
    snprintf(err, errlen, "gnuplot: fork: %s", strerror(errno));
    return -1;
  }
  if (pid == 0) {
    if (chdir(dir) != 0)
      _exit(126);
    execlp("gnuplot", "gnuplot", script, (char *)NULL);
    _exit(127);
  }
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      snprintf(err, errlen, "gnuplot: waitpid: %s", strerror(errno));
      return -1;
    }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    return 0;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    snprintf(err, errlen, "gnuplot not found (Debian package gnuplot-nox; or run with --no-plots)");
  else if (WIFEXITED(status))
    snprintf(err, errlen, "gnuplot %s/%s failed with exit status %d", dir, script, WEXITSTATUS(status));
  else
    snprintf(err, errlen, "gnuplot %s/%s killed by signal %d", dir, script, WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return -1;
}
