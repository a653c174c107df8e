/* test_plant_speculative: the speculative solve (physics_step in
 * twp_solve.c) gives the bounded problem's solution. Each scenario runs
 * twice, as shipped and with "speculative": false (every step solved with
 * all bounds, data/SCENARIO_bounded.json); the two runs must take the speculative
 * path as the counters say (kept in most steps, some failed tries; none
 * without it) and agree sample by sample in tilt, normal forces and CoM.
 * Usage: test_plant_speculative SCENARIO BOUNDED [SCENARIO BOUNDED ...] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "plant_test.h"
#include "twb_math.h"

#define G 9.81 /* m/s^2, the chassis files' gravity (for the weight only) */
#define MAX_SAMPLES 8192
/* The two solves differ by round-off in a step (the same LCP, its rows in
 * another order), but the runs are stiff contact dynamics: a strike or a
 * tyre landing on rough ground amplifies a 1e-12 difference, and the force
 * of one sample at a strike moves with a fraction of a step's shift (so the
 * forces are compared by their mean difference). Measured (13 Dec 2026)
 * between the two on the paper run / slope / rough ground: tilt 0.013 /
 * 0.0009 / 0.0033 deg, CoM 2.9 / 0.03 / 0.08 mm (at 5 m/s a shift of half a
 * step is 2.5 mm), normal-force sum 0.080 / 0.0003 / 0.011 % of m g on
 * average; the tilt table is quasi-static and agrees to the printed digits.
 * A speculative solve kept whatever its bounds say (tried: physics_step
 * accepting every try) differs by 6.6 / 3.4 / 2.4 deg, 2.3 m / 26 / 104 mm
 * and 29 / 5.7 / 16 %. The bounds lie between the two. */
#define TOL_TILT 0.05   /* deg */
#define TOL_FORCE 0.005 /* of m g, the mean difference of the normal-force sum */
#define TOL_COM 0.01    /* m */
/* Every step tries the speculative solve; it must be kept in at least this
 * share of them (measured: 98 % on rough ground and the slope, 99 % on the
 * paper run and the tilt table). */
#define MIN_KEPT 0.9

typedef struct trace {
  int n;
  int overflow;                /* more samples than MAX_SAMPLES (the run is not compared whole) */
  double tilt[MAX_SAMPLES];    /* rad */
  double force[MAX_SAMPLES];   /* N, sum of the normal forces */
  double com[MAX_SAMPLES][3];  /* m */
  double weight;               /* N, m g */
  twp_solver_stats solver;
} trace;

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  trace *t = user;
  (void)st;
  double com[3];
  twp_vehicle_solver_stats(v, &t->solver);
  twp_vehicle_com(v, &t->weight, com);
  t->weight *= G;
  if (tr == NULL)
    return;
  if (t->n >= MAX_SAMPLES) {
    t->overflow = 1;
    return;
  }
  t->tilt[t->n] = tr->tilt_angle;
  t->force[t->n] = tr->normal_force[0] + tr->normal_force[1] + tr->normal_force[2] + tr->normal_force[3];
  for (int i = 0; i < 3; i++)
    t->com[t->n][i] = tr->com[i];
  t->n++;
}

static int run(const char *path, trace *t, twp_run_stats *st)
{
  twp_run_opts o = plant_test_opts(path, on_sample, t);
  t->n = 0;
  t->overflow = 0;
  return plant_test_run(&o, st);
}

/* Largest differences between the runs a and b over their samples. */
/* Largest differences between the runs a and b over their samples (tilt,
 * CoM, normal-force sum) and the mean one of the normal-force sum. */
static void compare(const trace *a, const trace *b, double *tilt, double *com, double *force_max, double *force_mean)
{
  int n = a->n < b->n ? a->n : b->n;
  *tilt = *com = *force_max = *force_mean = 0.0;
  for (int i = 0; i < n; i++) {
    double df = fabs(a->force[i] - b->force[i]);
    *tilt = fmax(*tilt, fabs(a->tilt[i] - b->tilt[i]) * TWB_DEG_PER_RAD);
    *force_max = fmax(*force_max, df);
    *force_mean += df / n;
    for (int j = 0; j < 3; j++)
      *com = fmax(*com, fabs(a->com[i][j] - b->com[i][j]));
  }
}

static int check_pair(const char *spec_path, const char *bounded_path)
{
  static trace a, b;
  twp_run_stats sa, sb;
  double tilt, com, force_max, force, weight, kept;
  int ok = 1;
  if (run(spec_path, &a, &sa) != 0 || run(bounded_path, &b, &sb) != 0)
    return 0;
  weight = b.weight;
  compare(&a, &b, &tilt, &com, &force_max, &force);
  kept = (double)a.solver.kept / fmax(1.0, (double)(a.solver.kept + a.solver.failed));
  printf("%s: %d samples; speculative solves kept %lld, failed %lld (%.1f %% kept) | bounded run: kept %lld, "
         "failed %lld | largest differences: tilt %.5f deg, CoM %.6f m, normal-force sum %.1f N; its mean difference "
         "%.1f N (%.4f %% of m g = %.0f N)\n",
         spec_path, a.n, a.solver.kept, a.solver.failed, 100.0 * kept, b.solver.kept, b.solver.failed, tilt, com,
         force_max, force, 100.0 * force / weight, weight);
  if (a.n != b.n || a.n == 0 || a.overflow || b.overflow) {
    fprintf(stderr, "  FAIL: %d against %d samples (at most %d compared)\n", a.n, b.n, MAX_SAMPLES);
    ok = 0;
  }
  if (b.solver.kept != 0 || b.solver.failed != 0) {
    fprintf(stderr, "  FAIL: the bounded run took the speculative path\n");
    ok = 0;
  }
  if (!(kept >= MIN_KEPT)) {
    fprintf(stderr, "  FAIL: speculative solve kept in %.1f %% of the steps (at least %.0f %%)\n", 100.0 * kept,
            100.0 * MIN_KEPT);
    ok = 0;
  }
  if (!(tilt <= TOL_TILT && force <= TOL_FORCE * weight && com <= TOL_COM)) {
    fprintf(stderr, "  FAIL: runs differ beyond %.2f deg / %.1f %% of m g on average / %.3f m\n", TOL_TILT,
            100.0 * TOL_FORCE, TOL_COM);
    ok = 0;
  }
  return ok;
}

int main(int argc, char **argv)
{
  int ok = 1;
  if (argc < 3 || argc % 2 != 1) {
    fprintf(stderr, "usage: test_plant_speculative SCENARIO BOUNDED [SCENARIO BOUNDED ...]\n");
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2)
    ok &= check_pair(argv[i], argv[i + 1]);
  printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
