/* tw_rtt: a ddsperf-style round trip on tiltwin's own topics and QoS, so
 * that it runs under the installation's DDS Security permissions (ddsperf's
 * topics are granted to no role): ping (a plant identity) writes a
 * ChassisState, pong (a twin identity) answers each with a TwinEstimate
 * carrying its seq in state_seq, ping times the answer.
 *   tw_rtt ping [--count N] [--rate HZ] [DDS options]   one JSON line:
 *       {"n":..,"lost":..,"p50_us":..,"p90_us":..,"p99_us":..,"max_us":..}
 *   tw_rtt pong [DDS options]                           until SIGTERM
 * Exit 0, 1 (nobody matched, or DDS failed), 2 (bad argument). */
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "tiltwin.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"

#define PROG "tw_rtt"
#define VEHICLE 4242
#define ANSWER_TIMEOUT DDS_MSECS(200) /* longer than this: counted lost */

typedef struct options {
  tw_dds_opts dds;
  int ping;
  long long count;
  double rate_hz;
} options;

static volatile sig_atomic_t stop;

static void on_signal(int sig)
{
  (void)sig;
  stop = 1;
}

static void usage(FILE *f)
{
  fprintf(f, "usage: tw_rtt ping [--count N] [--rate HZ] %s\n       tw_rtt pong %s\n", tw_dds_usage(),
          tw_dds_usage());
}

enum { OPT_COUNT = 'n', OPT_RATE = 'r' };

static int apply_option(void *user, int c)
{
  options *o = user;
  switch (c) {
  case OPT_COUNT: return twb_cli_whole(PROG, "--count", optarg, 1, 10000000, &o->count);
  case OPT_RATE: return twb_cli_number(PROG, "--rate", optarg, 0.1, 100000.0, &o->rate_hz);
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
}

/* Returns 0 to run, 1 after --help/--version, TWB_CLI_BAD on a bad argument. */
static int parse_args(options *o, int argc, char **argv)
{
  static const char *const commands[] = {"ping", "pong", NULL};
  static const struct option long_options[] = {
    {"count", required_argument, NULL, OPT_COUNT}, {"rate", required_argument, NULL, OPT_RATE},
    TWB_CLI_LONG_OPTIONS, TW_DDS_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  int cmd, status;
  memset(o, 0, sizeof *o);
  o->count = 1000;
  o->rate_hz = 100.0;
  tw_dds_opts_default(&o->dds);
  if ((cmd = twb_cli_subcommand(PROG, argc, argv, commands, usage, &status)) < 0)
    return status == 0 ? 1 : status;
  o->ping = cmd == 0;
  return twb_cli_parse(PROG, argc - 1, argv + 1, long_options, usage, apply_option, o, NULL);
}

/* Waits up to 30 s until wr has a reader and rd a writer; 0, or -1 (said). */
static int wait_matched(dds_entity_t wr, dds_entity_t rd)
{
  dds_publication_matched_status_t pm;
  dds_subscription_matched_status_t sm;
  for (int i = 0; i < 3000 && !stop; i++) {
    if (dds_get_publication_matched_status(wr, &pm) < 0 || dds_get_subscription_matched_status(rd, &sm) < 0)
      break;
    if (pm.current_count > 0 && sm.current_count > 0)
      return 0;
    dds_sleepfor(DDS_MSECS(10));
  }
  fprintf(stderr, PROG ": the other side did not match within 30 s\n");
  return -1;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double quantile(const double *sorted, long long n, double q)
{
  long long i = (long long)ceil(q * (double)n) - 1;
  return sorted[i < 0 ? 0 : i >= n ? n - 1 : i];
}

/* Takes estimates until the one answering seq arrives or the time is up; true when it came. */
static bool await_answer(dds_entity_t rd, dds_entity_t ws, uint64_t seq, dds_time_t deadline)
{
  tiltwin_TwinEstimate e;
  void *buf[1] = {&e};
  dds_sample_info_t info;
  memset(&e, 0, sizeof e);
  while (!stop && dds_time() < deadline) {
    (void)dds_waitset_wait_until(ws, NULL, 0, deadline);
    while (dds_take(rd, buf, &info, 1, 1) == 1) {
      bool hit = info.valid_data && e.state_seq == seq;
      tiltwin_TwinEstimate_free(&e, DDS_FREE_CONTENTS);
      memset(&e, 0, sizeof e);
      if (hit)
        return true;
    }
  }
  return false;
}

static void report(double *rtt, long long n, long long lost)
{
  qsort(rtt, (size_t)n, sizeof *rtt, cmp_double);
  if (n == 0) {
    printf("{\"n\":0,\"lost\":%lld}\n", lost);
    return;
  }
  printf("{\"n\":%lld,\"lost\":%lld,\"p50_us\":%.1f,\"p90_us\":%.1f,\"p99_us\":%.1f,\"max_us\":%.1f}\n", n, lost,
         quantile(rtt, n, 0.5), quantile(rtt, n, 0.9), quantile(rtt, n, 0.99), rtt[n - 1]);
}

static int run_ping(dds_entity_t pp, const options *o)
{
  dds_entity_t wr = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_WRITER, 0, NULL);
  dds_entity_t rd = tw_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_READER, 0, NULL);
  dds_entity_t ws = dds_create_waitset(pp);
  dds_duration_t period = (dds_duration_t)(1e9 / o->rate_hz);
  double *rtt = malloc((size_t)o->count * sizeof *rtt);
  long long n = 0, lost = 0;
  int rc = 1;
  if (rtt == NULL || wr < 0 || rd < 0 || ws < 0 || dds_set_status_mask(rd, DDS_DATA_AVAILABLE_STATUS) < 0 ||
      dds_waitset_attach(ws, rd, rd) < 0) {
    fprintf(stderr, PROG ": cannot set up the ping: %s\n", wr < 0 ? dds_strretcode(wr) : dds_strretcode(rd));
    goto done;
  }
  if (wait_matched(wr, rd) != 0)
    goto done;
  dds_sleepfor(DDS_MSECS(500)); /* the pong's reader and writer settle */
  for (long long k = 1; k <= o->count && !stop; k++) {
    tiltwin_ChassisState st;
    dds_time_t t0 = dds_time(), next = t0 + period;
    memset(&st, 0, sizeof st);
    st.vehicle_id = VEHICLE;
    st.seq = (uint64_t)k;
    st.t_ns = t0;
    if (dds_write(wr, &st) < 0) {
      fprintf(stderr, PROG ": dds_write failed\n");
      goto done;
    }
    if (await_answer(rd, ws, (uint64_t)k, t0 + ANSWER_TIMEOUT))
      rtt[n++] = (double)(dds_time() - t0) * 1e-3;
    else
      lost++;
    if (dds_time() < next)
      dds_sleepfor(next - dds_time());
  }
  report(rtt, n, lost);
  rc = 0;
done:
  free(rtt);
  return rc;
}

static int run_pong(dds_entity_t pp)
{
  dds_entity_t rd = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_READER, 0, NULL);
  dds_entity_t wr = tw_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, 0, NULL);
  dds_entity_t ws = dds_create_waitset(pp);
  tiltwin_ChassisState st;
  void *buf[1] = {&st};
  dds_sample_info_t info;
  if (wr < 0 || rd < 0 || ws < 0 || dds_set_status_mask(rd, DDS_DATA_AVAILABLE_STATUS) < 0 ||
      dds_waitset_attach(ws, rd, rd) < 0) {
    fprintf(stderr, PROG ": cannot set up the pong: %s\n", wr < 0 ? dds_strretcode(wr) : dds_strretcode(rd));
    return 1;
  }
  while (!stop) {
    (void)dds_waitset_wait(ws, NULL, 0, DDS_MSECS(100));
    while (dds_take(rd, buf, &info, 1, 1) == 1) {
      tiltwin_TwinEstimate e;
      if (!info.valid_data)
        continue;
      memset(&e, 0, sizeof e);
      e.vehicle_id = st.vehicle_id;
      e.seq = st.seq;
      e.state_seq = st.seq;
      e.t_ns = st.t_ns;
      if (dds_write(wr, &e) < 0) {
        fprintf(stderr, PROG ": dds_write failed\n");
        return 1;
      }
    }
  }
  return 0;
}

int main(int argc, char **argv)
{
  options o;
  char err[512];
  dds_entity_t pp;
  struct sigaction sa;
  int rc;
  if ((rc = parse_args(&o, argc, argv)) != 0)
    return rc == 1 ? 0 : 2;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  if ((pp = tw_dds_participant_create(&o.dds, err, sizeof err)) < 0) {
    fprintf(stderr, PROG ": %s\n", err);
    return 1;
  }
  rc = o.ping ? run_ping(pp, &o) : run_pong(pp);
  tw_dds_participant_delete(pp);
  return rc;
}
