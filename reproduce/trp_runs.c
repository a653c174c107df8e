/* trp_runs: the runs as CSV files in the output directory's runs folder:
 * each situation's plant run and its side model's trajectories. */
#include <stdlib.h>

#include "trp_internal.h"
#include "trp_plot.h"

void trp__run_csv_name(char *buf, size_t len, const trp_row *r, int source)
{
  snprintf(buf, len, TRP_RUNS_DIR "/%s_%s.csv", r->sit->name, source == 0 ? "plant" : trp__method_key[source - 1]);
}

static int csv_out(const trp_options *o, const char *rel, const char *header, int ncol, const double *const *col,
                   int n)
{
  char path[TWP_PATH_MAX + 64], err[TWP_PATH_MAX + 128];
  if (trp__out_path(path, sizeof path, o->out, rel) != 0)
    return 1;
  if (trp_csv_write(path, header, ncol, col, n, err, sizeof err) != 0) {
    fprintf(stderr, TRP_PROG ": %s\n", err);
    return 1;
  }
  return 0;
}

/* The plant's whole run: time, tilt (the paper's sign) and the outward tilt and rate. */
static int write_plant_csv(const trp_row *r, const trp_options *o)
{
  const trp_plant_result *p = r->plant;
  int n = p->trace_n, rc;
  double *buf = malloc((size_t)(n > 0 ? n : 1) * 4 * sizeof *buf);
  const double *col[4];
  char rel[128];
  if (buf == NULL) {
    fprintf(stderr, TRP_PROG ": out of memory for the CSV\n");
    return 1;
  }
  for (int i = 0; i < n; i++) {
    buf[i] = p->trace[i].t;
    buf[n + i] = -p->sc.tilting_side * p->trace[i].tilt / TWB_RAD_PER_DEG;
    buf[2 * n + i] = p->trace[i].tilt / TWB_RAD_PER_DEG;
    buf[3 * n + i] = p->trace[i].rate / TWB_RAD_PER_DEG;
  }
  for (int c = 0; c < 4; c++)
    col[c] = buf + (size_t)c * (size_t)n;
  trp__run_csv_name(rel, sizeof rel, r, 0);
  rc = csv_out(o, rel, "t_s,tilt_deg,outward_tilt_deg,outward_rate_dps", 4, col, n);
  free(buf);
  return rc;
}

/* The side model's trajectory on the plant's clock (from the free-tilt start). */
static int write_model_csv(const trp_row *r, int m, const trp_options *o)
{
  const trp_model_result *x = &r->model[m];
  double t[TWM_TILT_MAXOUT], phi[TWM_TILT_MAXOUT], rate[TWM_TILT_MAXOUT];
  const double *col[3] = {t, phi, rate};
  char rel[128];
  for (int i = 0; i < x->trace_n; i++) {
    t[i] = r->plant->x.t_start + x->trace[i].t;
    phi[i] = x->trace[i].phi / TWB_RAD_PER_DEG;
    rate[i] = x->trace[i].phi_dot / TWB_RAD_PER_DEG;
  }
  trp__run_csv_name(rel, sizeof rel, r, 1 + m);
  return csv_out(o, rel, "t_s,outward_tilt_deg,outward_rate_dps", 3, col, x->trace_n);
}

/* Each situation's runs once (the base appears in every series). */
int trp__write_runs(const trp_row *rows, const trp_options *o)
{
  int rc = 0;
  for (int i = 0; i < TRP_NSIT && rc == 0; i++) {
    if (trp__row_named(rows, rows[i].sit->name) != &rows[i])
      continue;
    rc = write_plant_csv(&rows[i], o);
    for (int m = 0; m < TRP_NMETHOD && rc == 0; m++)
      rc = write_model_csv(&rows[i], m, o);
  }
  return rc;
}
