/* bench_mon_core: cost of the monitor's core per sample at fleet scale. Feeds
 * N vehicles x 100 Hz of synthetic ChassisState and TwinEstimate (64-point
 * trajectories) through twmon_on_state / twmon_on_estimate and prints the
 * median over several runs of ns per state, ns per estimate, and the share
 * of one core a fleet of N vehicles at 100 Hz needs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_mon_data.h"
#include "twmon_core.h"
#include "tw_traj.h"

#define RATE 100.0
#define RUNS 5

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static int no_emit(void *ud, const tiltwin_Alert *a)
{
  (void)a;
  (*(unsigned long *)ud)++;
  return 0;
}

static void fill_estimate(tiltwin_TwinEstimate *e, tw_traj_store *pts, uint32_t vid, uint64_t seq, int64_t t_ns)
{
  memset(e, 0, sizeof *e);
  tw_traj_attach(e, pts);
  e->vehicle_id = vid;
  e->seq = e->state_seq = seq;
  e->t_ns = t_ns;
  e->axis_dir[0] = 1.0; /* the right edge's tip axis: the roll above tilts toward it */
  e->axis_point[1] = -1.1;
  e->com[2] = 1.38;
  e->static_margin = 1.1;
  e->dyn_energy_margin = 1.2e5;
  e->fa_measure = 2.0e5;
  e->horizon = 2.0;
  e->time_to_tip = -1.0;
  for (uint32_t k = 0; k < tiltwin_MAX_PRED; k++)
    tw_traj_set(e, k, (float)(2.0 * k / (tiltwin_MAX_PRED - 1)), 0.02f, 0.0f);
  tw_traj_set_length(e, tiltwin_MAX_PRED);
}

/* One run: `secs` of data for n vehicles; ns per state and per estimate. */
static int run(uint32_t n, double secs, double *ns_state, double *ns_est)
{
  twmon_config cfg = twmon_config_default();
  unsigned long alerts = 0;
  twmon *m = twmon_create(&cfg, no_emit, &alerts);
  if (m == NULL)
    return -1;
  tiltwin_ChassisState s;
  tiltwin_TwinEstimate e;
  tw_traj_store pts;
  double t_state = 0, t_est = 0;
  uint64_t ticks = (uint64_t)(secs * RATE);
  for (uint64_t k = 1; k <= ticks; k++) {
    int64_t t_ns = (int64_t)k * 10000000LL;
    double t0 = now_s();
    for (uint32_t v = 1; v <= n; v++) {
      bench_mon_fill_state(&s, v, k, t_ns);
      twmon_on_state(m, &s, t_ns, NULL, NULL, 0);
    }
    double t1 = now_s();
    for (uint32_t v = 1; v <= n; v++) {
      fill_estimate(&e, &pts, v, k, t_ns);
      twmon_on_estimate(m, &e, t_ns, NULL, 0);
    }
    t_state += t1 - t0;
    t_est += now_s() - t1;
  }
  *ns_state = 1e9 * t_state / (double)(ticks * n);
  *ns_est = 1e9 * t_est / (double)(ticks * n);
  twmon_destroy(m);
  return alerts == 0 ? 0 : -1; /* calm synthetic data: any alert is a bug */
}

int main(int argc, char **argv)
{
  uint32_t n = argc > 1 ? (uint32_t)atoi(argv[1]) : 1000;
  double secs = argc > 2 ? atof(argv[2]) : 2.0;
  double st[RUNS], es[RUNS];
  if (n == 0 || !(secs > 0)) {
    fprintf(stderr, "usage: bench_mon_core [VEHICLES] [SECONDS]\n");
    return 2;
  }
  for (int r = 0; r < RUNS; r++)
    if (run(n, secs, &st[r], &es[r]) != 0) {
      fprintf(stderr, "bench_mon_core: run failed\n");
      return 1;
    }
  qsort(st, RUNS, sizeof st[0], cmp);
  qsort(es, RUNS, sizeof es[0], cmp);
  double ns = st[RUNS / 2], ne = es[RUNS / 2];
  printf("bench_mon_core: %u vehicles, %.1f s of 100 Hz data, median of %d runs (fill time included)\n", n, secs,
         RUNS);
  printf("  per state    %.0f ns (min %.0f, max %.0f)\n", ns, st[0], st[RUNS - 1]);
  printf("  per estimate %.0f ns (min %.0f, max %.0f)\n", ne, es[0], es[RUNS - 1]);
  printf("  one core's share for %u vehicles at 100 Hz: %.1f %%\n", n, 100.0 * (ns + ne) * 1e-9 * RATE * n);
  return 0;
}
