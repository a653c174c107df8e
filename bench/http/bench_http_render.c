/* bench_http_render: what the monitor's HTTP threads spend rendering one
 * snapshot of N vehicles (default 1000, every alert kind active somewhere):
 * the /metrics exposition, /api/vehicles and the live stream's fleet event
 * (columns), RUNS times each,
 * median and max time and the size. No server, no DDS: the CPU cost alone
 * (bench_http.sh measures it through curl on a live monitor).
 * usage: bench_http_render [--vehicles N] [--runs R] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "twh_prom.h"
#include "twmon_http_internal.h"

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* A snapshot of n vehicles with plausible, varied values. */
static void fill(twmon_web_snap *w, size_t n)
{
  static const double le[] = {0.001, 0.01, 0.1, 1.0};
  memset(w, 0, sizeof *w);
  w->s.rows = calloc(n, sizeof *w->s.rows);
  if (w->s.rows == NULL)
    exit(1);
  w->s.n = n;
  w->s.monitor_id = 1;
  for (size_t i = 0; i < n; i++) {
    twmon_row *r = &w->s.rows[i];
    r->id = (uint32_t)(1000 + i);
    r->tilt = 0.01 * sin((double)i);
    r->tilt_rate = 0.001 * cos((double)i);
    r->pred_tilt = r->tilt * 1.01;
    r->static_margin = 0.9 + 0.001 * (double)(i % 300);
    r->dem = 40000.0 + 13.0 * (double)i;
    r->fa = 90000.0 - 7.0 * (double)i;
    r->time_to_tip = i % 97 == 0 ? 1.25 : NAN;
    r->state_age = 0.004 + 1e-6 * (double)i;
    r->est_age = 0.006 + 1e-6 * (double)i;
    r->state_t_ns = 123456789000LL + (int64_t)i;
    r->active[i % TWMON_NKINDS] = i % 50 == 0;
  }
  (void)twh_hist_init(&w->fsync, le, 4);
  (void)twh_hist_init(&w->latency, le, 4);
}

typedef void render_fn(twh_buf *b, const twmon_web_snap *w);

/* twmon__metrics with the renderers' argument order. */
static void metrics(twh_buf *b, const twmon_web_snap *w)
{
  twmon__metrics(w, b);
}

static void measure(const char *what, const twmon_web_snap *w, int runs, render_fn *render)
{
  double *t = malloc((size_t)runs * sizeof *t);
  size_t size = 0;
  if (t == NULL)
    exit(1);
  for (int k = 0; k < runs; k++) {
    twh_buf b = twh_buf_init();
    double t0 = now_s();
    render(&b, w);
    t[k] = now_s() - t0;
    size = b.len;
    twh_buf_free(&b);
  }
  qsort(t, (size_t)runs, sizeof *t, cmp);
  printf("  %-14s %zu vehicles: median %.2f ms, max %.2f ms over %d runs; %zu bytes\n", what, w->s.n,
         t[(runs - 1) / 2] * 1e3, t[runs - 1] * 1e3, runs, size);
  free(t);
}

int main(int argc, char **argv)
{
  size_t n = 1000;
  int runs = 50;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (strcmp(argv[i], "--vehicles") == 0)
      n = (size_t)strtoul(argv[i + 1], NULL, 10);
    else if (strcmp(argv[i], "--runs") == 0)
      runs = atoi(argv[i + 1]);
  }
  if (n == 0 || n > 1000000 || runs < 1 || runs > 100000) {
    fprintf(stderr, "bench_http_render: --vehicles 1..1000000, --runs 1..100000\n");
    return 2;
  }
  twmon_web_snap w;
  fill(&w, n);
  printf("bench_http_render: rendering one snapshot (the HTTP threads' CPU cost)\n");
  measure("/metrics", &w, runs, metrics);
  measure("/api/vehicles", &w, runs, twmon__fleet_json);
  measure("fleet event", &w, runs, twmon__fleet_columns);
  free(w.s.rows);
  return 0;
}
