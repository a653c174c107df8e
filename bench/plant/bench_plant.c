/* bench_plant: real-time factor (simulated / wall seconds) of tiltwin-plant's
 * simulation at a 1 ms step, without DDS or log: one vehicle standing (flat
 * ground, tilt table), driving (the paper's obstacle run with the direct and
 * the iterative solver, the slope traverse, rough ground), and fleets
 * of 1, 4 and 16 vehicles in one process. Prints the median of RUNS runs,
 * against wall time and against the process's CPU time (on a machine shared
 * with other work the CPU figure is the one that compares builds). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "twp_run.h"

#define RUNS 5

typedef struct bcase {
  const char *label;
  const char *file;   /* relative to the source tree */
  int fleet;
  double duration;    /* s per vehicle */
} bcase;

static const bcase cases[] = {
  {"1 vehicle, idle on flat ground", "config/scenarios/idle_flat.json", 1, 10.0},
  {"1 vehicle, tilt table (standing)", "config/scenarios/tilt_table.json", 1, 30.0},
  {"1 vehicle, paper obstacle run", "config/scenarios/paper_obstacle.json", 1, 6.0},
  {"1 vehicle, slope traverse to tip-over", "config/scenarios/slope_tipover.json", 1, 10.0},
  {"1 vehicle, paper run, quickstep 20", "bench/plant/paper_quickstep.json", 1, 6.0},
  {"1 vehicle, rough ground", "config/scenarios/rough_ground.json", 1, 10.0},
  {"fleet of 4, paper run", "config/scenarios/paper_obstacle.json", 4, 6.0},
  {"fleet of 16, paper run", "config/scenarios/paper_obstacle.json", 16, 6.0},
};

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double cpu_seconds(void)
{
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
    return NAN;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int run_case(const bcase *c, double *median_rtf, double *median_cpu_rtf)
{
  char path[1024], err[256];
  double rtf[RUNS], cpu_rtf[RUNS];
  snprintf(path, sizeof path, "%s/%s", TILTWIN_SOURCE_DIR, c->file);
  for (int i = 0; i < RUNS; i++) {
    twp_run_opts o;
    twp_run_stats st;
    twp_run_opts_default(&o);
    o.scenario = path;
    o.use_dds = 0;
    o.realtime = 0;
    o.fleet = c->fleet;
    o.duration = c->duration;
    double cpu0 = cpu_seconds();
    if (twp_run(&o, &st, err, sizeof err) != TWP_RUN_OK) {
      fprintf(stderr, "bench_plant: %s: %s\n", c->file, err);
      return -1;
    }
    rtf[i] = st.sim_time / st.wall_time;
    cpu_rtf[i] = st.sim_time / (cpu_seconds() - cpu0);
  }
  qsort(rtf, RUNS, sizeof rtf[0], cmp_double);
  qsort(cpu_rtf, RUNS, sizeof cpu_rtf[0], cmp_double);
  *median_rtf = rtf[RUNS / 2];
  *median_cpu_rtf = cpu_rtf[RUNS / 2];
  return 0;
}

int main(void)
{
  printf("tiltwin-plant real-time factor, 1 ms step, median of %d runs (includes the 0.5 s settling of each vehicle)\n", RUNS);
  printf("%-38s %10s %10s %16s\n", "case", "RTF wall", "RTF CPU", "vehicle-s/CPU-s");
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    double rtf, cpu_rtf;
    if (run_case(&cases[i], &rtf, &cpu_rtf) != 0)
      return 1;
    printf("%-38s %10.1f %10.1f %16.1f\n", cases[i].label, rtf, cpu_rtf, cpu_rtf * cases[i].fleet);
    fflush(stdout);
  }
  return 0;
}
