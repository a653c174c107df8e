/* bench_model: medians over several runs of the per-call cost of the
 * support polygon + margins for one state, and of 3 s tilt predictions
 * (rigid body with CVODE and with the 0.1 s fixed step, and the chassis with
 * prescribed leg motion). usage: bench_model [chassis.json] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "twm_chassis.h"
#include "twm_margins.h"
#include "twm_predict.h"
#include "twb_math.h"

#define RUNS 9

typedef struct bench_ctx {
  twm_support s;
  twm_margin_input in;
  twm_tilt_solver *sol;
  twm_tilt_config cfg;
  twm_chassis c;
  twm_chassis_tilt ct;
  double sink; /* keeps results alive */
  int failed;
} bench_ctx;

static const double CONTACTS[4][3] = {{2.0, 1.3, 0.0}, {2.0, -1.3, 0.05}, {-2.0, -1.3, 0.0}, {-2.0, 1.3, -0.05}};
static const double COM[3] = {0.1, -0.2, 1.3};
static const double INERTIA[3][3] = {{8000, 0, 0}, {0, 30000, 0}, {0, 0, 32000}};

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void op_margins(bench_ctx *b)
{
  twm_margins m;
  if (twm_support_from_polygon(CONTACTS, 4, COM, &b->s) || twm_margins_compute(&b->s, &b->in, &m))
    b->failed = 1;
  b->sink += m.force_angle_measure;
}

static void op_rigid(bench_ctx *b)
{
  twm_prediction p;
  if (twm_predict_rigid(b->sol, &b->s, 1, 18000.0, INERTIA, NULL, 9.81, 0.0, 30 * TWB_RAD_PER_DEG, 3.0, 64,
                        &b->cfg, &p))
    b->failed = 1;
  b->sink += p.peak_tilt;
}

static void op_chassis(bench_ctx *b)
{
  twm_prediction p;
  if (twm_predict_chassis(b->sol, &b->ct, 0.0, 60 * TWB_RAD_PER_DEG, 3.0, 64, &b->cfg, &p))
    b->failed = 1;
  b->sink += p.peak_tilt;
}

/* Median over RUNS runs of the mean cost (us) of reps calls of op. */
static double median_us(bench_ctx *b, void (*op)(bench_ctx *), int reps)
{
  double t[RUNS];
  for (int r = 0; r < RUNS; r++) {
    double t0 = now_s();
    for (int i = 0; i < reps; i++)
      op(b);
    t[r] = (now_s() - t0) / reps * 1e6;
  }
  qsort(t, RUNS, sizeof t[0], cmp_double);
  return t[RUNS / 2];
}

static int setup(bench_ctx *b, const char *chassis_path)
{
  char err[256];
  memset(b, 0, sizeof *b);
  b->in = twm_margin_input_default();
  b->in.mass = 18000.0;
  b->in.accel[1] = 1.5;
  memcpy(b->in.inertia, INERTIA, sizeof INERTIA);
  b->in.omega[0] = 0.2;
  if (twm_support_from_polygon(CONTACTS, 4, COM, &b->s) || twm_tilt_create(&b->sol))
    return -1;
  if (twm_chassis_load(chassis_path, &b->c, err, sizeof err)) {
    fprintf(stderr, "bench_model: %s\n", err);
    return -1;
  }
  b->ct.chassis = &b->c;
  b->ct.wheel_a = TWM_FR;
  b->ct.wheel_b = TWM_RR;
  b->ct.wheel_c = TWM_FL;
  for (int k = 0; k < TWM_NWHEELS; k++)
    b->ct.j0.theta[k] = b->c.leg_angle0;
  b->ct.j0.theta_ddot[TWM_FR] = b->ct.j0.theta_ddot[TWM_RR] = 60 * TWB_RAD_PER_DEG;
  b->cfg = twm_tilt_default_config();
  return 0;
}

int main(int argc, char **argv)
{
  bench_ctx b;
  const char *path = argc > 1 ? argv[1] : TILTWIN_SOURCE_DIR "/config/chassis/ecolog570d.json";
  if (setup(&b, path))
    return 1;
  printf("bench_model: medians of %d runs, per call\n", RUNS);
  printf("  margins (polygon + all measures, 4 edges)   %8.3f us  (goal < 5 us)\n",
         median_us(&b, op_margins, 100000));
  printf("  predict rigid 3 s, CVODE rtol 1e-8          %8.3f us  (goal < 200 us; ends at touchdown)\n",
         median_us(&b, op_rigid, 2000));
  b.cfg.rtol = 1e-6;
  printf("  predict rigid 3 s, CVODE rtol 1e-6          %8.3f us\n", median_us(&b, op_rigid, 2000));
  b.cfg = twm_tilt_default_config();
  b.cfg.tyre_k = 2.0 * 1.9e6 * 2.6 * 2.6; /* two 1.9e6 N/m tyres at the 2.6 m track */
  b.cfg.tyre_c = 2.0 * 1.48e4 * 2.6 * 2.6;
  printf("  predict rigid 3 s, tyre rebounds, CVODE     %8.3f us  (full horizon)\n",
         median_us(&b, op_rigid, 500));
  b.cfg = twm_tilt_default_config();
  b.cfg.method = TWM_TILT_FIXED;
  printf("  predict rigid 3 s, fixed step 0.1 s         %8.3f us\n", median_us(&b, op_rigid, 20000));
  b.cfg = twm_tilt_default_config();
  printf("  predict chassis 3 s, legs 60 deg/s^2, CVODE %8.3f us\n", median_us(&b, op_chassis, 50));
  b.cfg.rtol = 1e-6;
  printf("  predict chassis 3 s, legs moving, rtol 1e-6 %8.3f us\n", median_us(&b, op_chassis, 50));
  b.cfg = twm_tilt_default_config();
  twm_joints moving = b.ct.j0;
  memset(b.ct.j0.theta_ddot, 0, sizeof b.ct.j0.theta_ddot);
  printf("  predict chassis 3 s, joints still, CVODE    %8.3f us\n", median_us(&b, op_chassis, 500));
  b.ct.j0 = moving;
  b.cfg.method = TWM_TILT_FIXED;
  printf("  predict chassis 3 s, fixed step 0.1 s       %8.3f us\n", median_us(&b, op_chassis, 200));
  twm_tilt_destroy(b.sol);
  if (b.failed || !isfinite(b.sink)) {
    fprintf(stderr, "bench_model: a call failed\n");
    return 1;
  }
  return 0;
}
