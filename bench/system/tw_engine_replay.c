/* tw_engine_replay: the twin's engine alone (no DDS) on the fleet
 * benchmark's load: recorded plant states replayed for V vehicles with
 * staggered phases, fresh seq and t_ns, through twt_engine_process. Prints
 * medians over several runs of the cost per sample, by stage, and the fleet
 * at 100 Hz that one core could serve at that cost: the ceiling tiltwin-twin
 * cannot pass, whatever DDS does. Also prints a checksum of every estimate
 * (all but compute_ns), to show that a change to the engine left its
 * results as they were; the checksum has a run of its own, outside the
 * timed ones (hashing every estimate cost about a tenth of the engine).
 * usage: tw_engine_replay PLANT_LOG [VEHICLES [CHASSIS]] (bench_system.sh runs it) */
#include <getopt.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lg_record.h"
#include "lg_stats.h"
#include "twb_cli.h"
#include "twm_chassis.h"
#include "twb_error.h"
#include "tw_traj.h"
#include "twt_engine.h"

#define RUNS 5
#define RATE_HZ 100.0

typedef struct run_cost {
  double us_total, us_stage[4]; /* us per sample: wall, validate, estimate, margins, predict */
  double predicted;             /* share of samples that ran a prediction */
  uint64_t checksum;            /* FNV-1a of the estimates */
} run_cost;

/* FNV-1a over n bytes, continuing from h. */
static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++)
    h = (h ^ b[i]) * 1099511628211u;
  return h;
}

/* Folds one estimate into h: every field but compute_ns (the fields before
 * the trajectory as laid out, padding included: the estimate starts zeroed
 * and only its fields are ever written), the trajectory's points each as
 * t, angle, rate (the bytes of a TiltPoint, as when the points travelled as
 * those: the same sum for the same estimates). */
static uint64_t fold_estimate(uint64_t h, const tiltwin_TwinEstimate *e)
{
  h = fnv1a(h, e, offsetof(tiltwin_TwinEstimate, trajectory));
  for (uint32_t k = 0, n = tw_traj_length(e); k < n; k++) {
    tiltwin_TiltPoint p = tw_traj_point(e, k);
    h = fnv1a(h, &p.t, sizeof p.t);
    h = fnv1a(h, &p.angle, sizeof p.angle);
    h = fnv1a(h, &p.rate, sizeof p.rate);
  }
  return fnv1a(h, e->axis_wheels, sizeof e->axis_wheels);
}

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One replay of the whole recording for `vehicles` vehicles on a new
 * engine; with hash, the checksum of its estimates into out->checksum. */
static int replay(const twm_chassis *c, const lg_record *rec, unsigned vehicles, int hash, run_cost *out)
{
  twt_config cfg = twt_default_config();
  twt_engine *e;
  twt_counters k;
  static tw_traj_store traj;
  tiltwin_TwinEstimate est;
  int64_t period = rec->period_ns;
  double t0;
  uint64_t sum = 14695981039346656037u;
  int rc = twt_engine_create(c, &cfg, &e);
  memset(&est, 0, sizeof est); /* padding too: the checksum reads it */
  tw_traj_attach(&est, &traj);
  if (rc != TWB_OK) {
    fprintf(stderr, "tw_engine_replay: cannot create the engine: %s\n", twb_strerror(rc));
    return -1;
  }
  t0 = now_s();
  for (size_t step = 0; step < rec->n; step++)
    for (unsigned v = 0; v < vehicles; v++) {
      tiltwin_ChassisState s = rec->state[((size_t)v * rec->n / vehicles + step) % rec->n];
      s.vehicle_id = 1000 + v;
      s.seq = step + 1;
      s.t_ns = (int64_t)step * period + (int64_t)v * period / vehicles + period;
      if (twt_engine_process(e, &s, &est, NULL) == 0 && hash)
        sum = fold_estimate(sum, &est);
    }
  double wall = now_s() - t0;
  twt_engine_counters(e, &k, NULL);
  twt_engine_destroy(e);
  double n = (double)k.samples;
  out->us_total = 1e6 * wall / n;
  out->us_stage[0] = 1e-3 * (double)k.ns_validate / n;
  out->us_stage[1] = 1e-3 * (double)k.ns_estimate / n;
  out->us_stage[2] = 1e-3 * (double)k.ns_margins / n;
  out->us_stage[3] = 1e-3 * (double)k.ns_predict / n;
  out->predicted = (double)k.predictions / n;
  out->checksum = sum;
  return k.estimates == k.samples ? 0 : (fprintf(stderr, "tw_engine_replay: %llu of %llu samples gave no estimate\n",
                                                 (unsigned long long)(k.samples - k.estimates),
                                                 (unsigned long long)k.samples), -1);
}

static double median_field(run_cost *r, size_t off)
{
  double v[RUNS];
  for (int i = 0; i < RUNS; i++)
    v[i] = *(double *)((char *)&r[i] + off);
  return lg_quantile(v, RUNS, 0.5);
}

#define PROG "tw_engine_replay"

static void usage(FILE *f)
{
  fprintf(f, "usage: tw_engine_replay PLANT_LOG [VEHICLES (1..100000, default 100) [CHASSIS]]\n");
}

/* PLANT_LOG [VEHICLES [CHASSIS]] into *log, *vehicles, *chassis. Returns 0
 * to run, 1 after --help or --version, TWB_CLI_BAD on a bad argument (reported). */
static int parse_args(int argc, char **argv, const char **log, long long *vehicles, const char **chassis)
{
  static const struct option long_options[] = {
    TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  int first, n, rc = twb_cli_parse(PROG, argc, argv, long_options, usage, NULL, NULL, &first);
  if (rc != 0)
    return rc;
  n = argc - first;
  if (n < 1 || n > 3) {
    fprintf(stderr, PROG ": needs PLANT_LOG [VEHICLES [CHASSIS]] (see --help)\n");
    return TWB_CLI_BAD;
  }
  *log = argv[first];
  if (n > 1 && twb_cli_whole(PROG, "VEHICLES", argv[first + 1], 1, 100000, vehicles) != 0)
    return TWB_CLI_BAD;
  if (n > 2)
    *chassis = argv[first + 2];
  return 0;
}

int main(int argc, char **argv)
{
  const char *log = NULL, *chassis = TILTWIN_SOURCE_CONFIG "/chassis/ecolog570d.json";
  long long vehicles = 100;
  static const char *const stage[4] = {"validate", "estimate", "margins", "predict"};
  char err[512];
  lg_record rec;
  twm_chassis c;
  run_cost r[RUNS], check;
  int rc = parse_args(argc, argv, &log, &vehicles, &chassis);
  if (rc != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if (twm_chassis_load(chassis, &c, err, sizeof err) != 0 || lg_record_load(log, UINT32_MAX, &rec, err, sizeof err) != 0) {
    fprintf(stderr, "tw_engine_replay: %s\n", err);
    return 2;
  }
  for (int i = -1; i < RUNS; i++)
    if (replay(&c, &rec, (unsigned)vehicles, i < 0, i < 0 ? &check : &r[i]) != 0) {
      lg_record_free(&rec);
      return 1;
    }
  double total = median_field(r, offsetof(run_cost, us_total));
  printf("tw_engine_replay: twt_engine alone, %lld vehicles x %zu recorded states (%s), medians of %d runs\n"
         "  (the checksum from a run of its own, untimed)\n", vehicles, rec.n, log, RUNS);
  printf("  per sample %8.2f us (wall, one thread)", total);
  for (int k = 0; k < 4; k++)
    printf("  %s %.2f", stage[k], median_field(r, offsetof(run_cost, us_stage) + (size_t)k * sizeof(double)));
  printf(" us\n  samples that ran a prediction: %.1f %%\n", 100.0 * median_field(r, offsetof(run_cost, predicted)));
  printf("  estimates checksum %016llx (FNV-1a, all fields but compute_ns)\n", (unsigned long long)check.checksum);
  printf("  one core at this cost serves at most %.0f vehicles at %.0f Hz (goal: 1000)\n", 1e6 / total / RATE_HZ, RATE_HZ);
  lg_record_free(&rec);
  return 0;
}
