/* bench_kin: cost of the per-sample kinematics of the twin (wheel centres,
 * six bodies, contact estimation) and of ground contacts, on the default
 * chassis; prints the median of several runs in ns per call. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "twm_chassis.h"
#include "twm_estimate.h"
#include "twm_kin.h"
#include "twm_mass.h"

#define RUNS 9
#define CALLS 20000

typedef struct bench_ctx {
  twm_chassis c;
  twm_joints j;
  twm_ground g;
  twm_pose P;
  double sink; /* keeps results alive */
} bench_ctx;

static double now_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e9 + ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* A model call failing here means the benchmark measures nothing: stop. */
static void must(int rc, const char *what)
{
  if (rc != TWB_OK) {
    fprintf(stderr, "bench_kin: %s failed (%d)\n", what, rc);
    exit(1);
  }
}

static void step_joints(bench_ctx *b, int i)
{
  b->j.theta[i & 3] = b->c.leg_angle0 + 1e-6 * (i & 7); /* defeat hoisting */
}

static void run_centres(bench_ctx *b, int i)
{
  double cen[4][3];
  step_joints(b, i);
  must(twm_kin_wheel_centres(&b->c, &b->j, cen), "wheel_centres");
  b->sink += cen[i & 3][2];
}

static void run_bodies(bench_ctx *b, int i)
{
  twm_bodyset s;
  double m, com[3], I[3][3];
  step_joints(b, i);
  must(twm_mass_bodies(&b->c, &b->j, &s), "mass_bodies");
  twm_mass_total(&s, &m, com, I);
  b->sink += com[2] + I[0][0];
}

static void run_estimate(bench_ctx *b, int i)
{
  const twm_est_sensors s = {.down_O = {0.05, -0.17, -0.98}, .cyl_force = {1.1e5, 1.0e5, 1.2e5, 0.9e5}};
  double p[4][3], N[4];
  int in[4];
  step_joints(b, i);
  must(twm_estimate_contacts(&b->c, &b->j, &s, p, in, N, NULL), "estimate_contacts");
  b->sink += N[i & 3];
}

static void run_contacts(bench_ctx *b, int i)
{
  double p[4][3];
  int in[4];
  step_joints(b, i);
  must(twm_kin_contacts(&b->c, &b->P, &b->j, &b->g, p, in, 0.01), "kin_contacts");
  b->sink += p[i & 3][2];
}

static double median_ns(bench_ctx *b, void (*fn)(bench_ctx *, int))
{
  double t[RUNS];
  for (int r = 0; r < RUNS; r++) {
    double t0 = now_ns();
    for (int i = 0; i < CALLS; i++)
      fn(b, i);
    t[r] = (now_ns() - t0) / CALLS;
  }
  qsort(t, RUNS, sizeof t[0], cmp_double);
  return t[RUNS / 2];
}

int main(int argc, char **argv)
{
  static bench_ctx b;
  char err[256];
  const char *path = argc > 1 ? argv[1] : "config/chassis/ecolog570d.json";
  if (twm_chassis_load(path, &b.c, err, sizeof err) != TWB_OK) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  for (int k = 0; k < 4; k++)
    b.j.theta[k] = b.c.leg_angle0;
  b.j.gamma = 0.2;
  b.j.gamma_dot = 0.1;
  twm_ground_flat(&b.g);
  twm_ground_set_slope(&b.g, 0.1, 0.5);
  must(twm_ground_add(&b.g, TWM_OBST_BUMP, 1.5, 1.1, 1.0, 0.0, 0.3), "ground_add");
  must(twm_ground_add(&b.g, TWM_OBST_BLOCK, -2.5, -1.1, 0.4, 0.4, 0.2), "ground_add");
  const double q[4] = {1, 0, 0, 0}, t[3] = {0, 0, 0.96};
  twm_pose_from_quat(q, t, &b.P);
  printf("bench_kin (median of %d runs x %d calls, ns per call)\n", RUNS, CALLS);
  printf("wheel_centres      %8.1f\n", median_ns(&b, run_centres));
  printf("mass_bodies+total  %8.1f\n", median_ns(&b, run_bodies));
  printf("estimate_contacts  %8.1f\n", median_ns(&b, run_estimate));
  printf("kin_contacts       %8.1f  (slope, bump, block)\n", median_ns(&b, run_contacts));
  return b.sink == 12345.678 ? 1 : 0;
}
