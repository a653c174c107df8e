/* sys_garbage: publishes bad samples for the garbage system test, made by the
 * makers of sys_bad.c (one per validator reason), from a real plant state as
 * the template of every good sample.
 *
 *   sys_garbage table --template LOG [--base ID] [--count N] [--period-ms P]
 *                     [--state-readers R] [--estimate-readers R] [DDS options]
 *     every state maker i on its own vehicle BASE+i: N rounds of a good
 *     sample, then the maker's bad one (1 ms later unless the maker sets the
 *     time), P ms a round; every estimate maker i on vehicle BASE+50+i: one
 *     bad TwinEstimate a round.
 *   sys_garbage flood --template LOG [--base ID] [--rate HZ] [--seconds S]
 *                     [--state-readers R] [DDS options]
 *     vehicle BASE: 20 good samples at 100 Hz, then S seconds of bad samples
 *     at HZ (the state makers in turn; a writer slowed by the machine's load
 *     sends fewer in the S s, never for longer), 0.3 s of silence, 20 good
 *     samples.
 *
 * Before writing it waits until the state writer has matched R readers
 * (and the estimate writer its R), so that discovery loses nothing. It
 * prints one line per thing the test checks:
 *   state MAKER VEHICLE REASON BAD_SENT           (table)
 *   estimate MAKER VEHICLE REASON BAD_SENT|refused (table; refused: the writer
 *                                                 cannot send such a sample)
 *   inactive MAKER REASON                         (the validator lacks the reason)
 *   flood VEHICLE SENT RATE_HZ START_NS END_NS    (wall clock, ns since the epoch)
 *   recover VEHICLE SEQ                           (the first good sample after the flood)
 * Exit 0, 1 when DDS fails or a validator reason has no maker, 2 on bad arguments. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>
#include <dds/dds.h>

#include "sys_bad.h"
#include "tiltwin.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"

#define PROG "sys_garbage"
#define LINE_MAX_CHARS 65536
#define MS 1000000LL          /* ns */
#define EST_BASE_OFFSET 50    /* estimate makers' vehicles after the state makers': at most 50 state makers */
#define MAX_EST_MAKERS 16
#define FLOOD_GOOD 20         /* good samples before and after the flood */
#define FLOOD_PAUSE_NS (300 * MS)

typedef struct options {
  tw_dds_opts dds;
  int flood;                /* the sub-command: 0 table, 1 flood */
  const char *template_path;
  long base;                /* first vehicle id */
  long count;               /* table: rounds */
  long period_ms;           /* table: ms a round */
  long state_readers, estimate_readers; /* readers to match before writing */
  double rate_hz, seconds;  /* flood: bad samples per second, for how long */
} options;

/* ------------------------------------------------------------ template */

/* Copies the JSON array `key` of n numbers into v. 0, or -1 naming the field. */
static int get_vec(const cJSON *o, const char *key, double *v, int n, const char *path)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
  if (n == 1 && cJSON_IsNumber(a)) {
    v[0] = a->valuedouble;
    return 0;
  }
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != n) {
    fprintf(stderr, PROG ": %s: state field \"%s\": expected %d numbers\n", path, key, n);
    return -1;
  }
  for (int i = 0; i < n; i++) {
    const cJSON *e = cJSON_GetArrayItem(a, i);
    if (!cJSON_IsNumber(e)) {
      fprintf(stderr, PROG ": %s: state field \"%s\"[%d]: not a number\n", path, key, i);
      return -1;
    }
    v[i] = e->valuedouble;
  }
  return 0;
}

static int fill_state(const cJSON *o, tiltwin_ChassisState *s, const char *path)
{
  struct {
    const char *key;
    double *v;
    int n;
  } f[] = {{"att_q", s->att_q, 4},         {"gyro", s->gyro, 3},
           {"vel", s->vel, 3},             {"accel", s->accel, 3},
           {"artic_angle", &s->artic_angle, 1}, {"artic_rate", &s->artic_rate, 1},
           {"leg_angle", s->leg_angle, 4}, {"leg_rate", s->leg_rate, 4},
           {"leg_length", s->leg_length, 4}, {"wheel_speed", s->wheel_speed, 4},
           {"leg_cyl_force", s->leg_cyl_force, 4}, {"steer_torque", &s->steer_torque, 1},
           {"drive_torque", s->drive_torque, 4}};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
    if (get_vec(o, f[i].key, f[i].v, f[i].n, path) != 0)
      return -1;
  return 0;
}

/* The last "state" record of the plant log at path. 0, or -1 (reported). */
static int load_template(const char *path, tiltwin_ChassisState *s)
{
  static char line[LINE_MAX_CHARS];
  FILE *f = fopen(path, "r");
  int found = 0, rc = 0;
  if (f == NULL) {
    fprintf(stderr, PROG ": %s: cannot open: %s\n", path, strerror(errno));
    return -1;
  }
  while (rc == 0 && fgets(line, sizeof line, f) != NULL) {
    cJSON *o = cJSON_Parse(line);
    const cJSON *type = cJSON_GetObjectItemCaseSensitive(o, "type");
    if (cJSON_IsString(type) && strcmp(type->valuestring, "state") == 0) {
      rc = fill_state(o, s, path);
      found = 1;
    }
    cJSON_Delete(o);
  }
  fclose(f);
  if (rc == 0 && !found) {
    fprintf(stderr, PROG ": %s: no \"state\" record\n", path);
    rc = -1;
  }
  return rc;
}

/* ------------------------------------------------------------ options */

static void usage(FILE *f)
{
  fprintf(f, "usage: sys_garbage table --template PLANT_LOG [--base ID] [--count N] [--period-ms P]\n"
             "                         [--state-readers R] [--estimate-readers R] [DDS options]\n"
             "       sys_garbage flood --template PLANT_LOG [--base ID] [--rate HZ] [--seconds S]\n"
             "                         [--state-readers R] [DDS options]\n"
             "DDS options: %s\n",
          tw_dds_usage());
}

/* A whole-number option's value in [lo, hi] into *out; 0, or -1 (reported). */
static int long_arg(const char *name, long lo, long hi, long *out)
{
  long long v;
  if (twb_cli_whole(PROG, name, optarg, lo, hi, &v) != 0)
    return -1;
  *out = (long)v;
  return 0;
}

/* Applies the option getopt_long returned as c; 0, or -1 (reported). */
static int apply_option(void *user, int c)
{
  options *o = user;
  switch (c) {
  case 't': o->template_path = optarg; return 0;
  case 'b': return long_arg("--base", 1, 4000000000L, &o->base);
  case 'n': return long_arg("--count", 1, 100000, &o->count);
  case 'p': return long_arg("--period-ms", 2, 10000, &o->period_ms);
  case 's': return long_arg("--state-readers", 0, 1000, &o->state_readers);
  case 'e': return long_arg("--estimate-readers", 0, 1000, &o->estimate_readers);
  case 'r': return twb_cli_number(PROG, "--rate", optarg, 1, 1e6, &o->rate_hz);
  case 'S': return twb_cli_number(PROG, "--seconds", optarg, 1e-3, 600, &o->seconds);
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
}

/* Defaults, then argv. Returns 0 to run, 1 after --help or --version,
 * TWB_CLI_BAD on a bad argument (reported). */
static int parse_args(int argc, char **argv, options *o)
{
  static const char *const commands[] = {"table", "flood", NULL};
  static const struct option long_options[] = {
    {"template", required_argument, NULL, 't'},      {"base", required_argument, NULL, 'b'},
    {"count", required_argument, NULL, 'n'},         {"period-ms", required_argument, NULL, 'p'},
    {"state-readers", required_argument, NULL, 's'}, {"estimate-readers", required_argument, NULL, 'e'},
    {"rate", required_argument, NULL, 'r'},          {"seconds", required_argument, NULL, 'S'},
    TWB_CLI_LONG_OPTIONS,                            TW_DDS_LONG_OPTIONS,
    {NULL, 0, NULL, 0}};
  int cmd, status;
  memset(o, 0, sizeof *o);
  tw_dds_opts_default(&o->dds);
  o->base = 900;
  o->count = 10;
  o->period_ms = 20;
  o->state_readers = o->estimate_readers = 1;
  o->rate_hz = 10000;
  o->seconds = 3;
  if ((cmd = twb_cli_subcommand(PROG, argc, argv, commands, usage, &status)) < 0)
    return status == 0 ? 1 : status;
  o->flood = cmd == 1;
  if ((status = twb_cli_parse(PROG, argc - 1, argv + 1, long_options, usage, apply_option, o, NULL)) != 0)
    return status;
  if (o->template_path == NULL) {
    fprintf(stderr, PROG ": --template PLANT_LOG is required (see --help)\n");
    return TWB_CLI_BAD;
  }
  return 0;
}

/* ------------------------------------------------------------ DDS */

/* Waits up to 5 s until wr has matched n readers, then 300 ms for the
 * readers' side of discovery. 0, or -1 (reported). */
static int wait_readers(dds_entity_t wr, long n)
{
  dds_publication_matched_status_t st;
  for (int i = 0; i < 100; i++) {
    dds_return_t rc = dds_get_publication_matched_status(wr, &st);
    if (rc != DDS_RETCODE_OK) {
      fprintf(stderr, PROG ": matched status: %s\n", dds_strretcode(rc));
      return -1;
    }
    if ((long)st.current_count >= n) {
      dds_sleepfor(DDS_MSECS(300));
      return 0;
    }
    dds_sleepfor(DDS_MSECS(50));
  }
  fprintf(stderr, PROG ": matched %u of %ld readers after 5 s\n", st.current_count, n);
  return -1;
}

/* A writer on topic id that has matched n readers; negative (reported) otherwise. */
static dds_entity_t writer(dds_entity_t pp, tw_topic_id id, long n)
{
  dds_entity_t wr = tw_endpoint_create(pp, id, TW_ROLE_WRITER, 0, NULL);
  if (wr < 0) {
    fprintf(stderr, PROG ": writer on %s: %s\n", tw_topic_name(id), dds_strretcode(wr));
    return wr;
  }
  return wait_readers(wr, n) == 0 ? wr : -1;
}

static int write_state(dds_entity_t wr, const tiltwin_ChassisState *s)
{
  dds_return_t rc = dds_write(wr, s);
  if (rc != DDS_RETCODE_OK)
    fprintf(stderr, PROG ": dds_write: %s\n", dds_strretcode(rc));
  return rc == DDS_RETCODE_OK ? 0 : -1;
}

/* The template as vehicle id's sample seq at time t_ns. */
static tiltwin_ChassisState sample(const tiltwin_ChassisState *tmpl, long id, unsigned long long seq, long long t_ns)
{
  tiltwin_ChassisState s = *tmpl;
  s.vehicle_id = (uint32_t)id;
  s.seq = seq;
  s.t_ns = t_ns;
  return s;
}

/* ------------------------------------------------------------ table */

typedef struct table_run {
  dds_entity_t wr_state, wr_est;
  const tiltwin_ChassisState *tmpl;
  long est_sent[MAX_EST_MAKERS], est_refused[MAX_EST_MAKERS]; /* per estimate maker */
} table_run;

/* Round k of every active state maker: the good sample at t, then its bad one. */
static int table_states(table_run *r, const options *o, long k, long long t, int bad)
{
  for (size_t i = 0; i < sys_state_maker_count; i++) {
    const sys_state_maker *m = &sys_state_makers[i];
    if (!sys_bad_reason_known(m->reason))
      continue;
    tiltwin_ChassisState s = sample(r->tmpl, o->base + (long)i, (unsigned long long)(2 * k + 1 + bad), t);
    if (bad) {
      s.t_ns = t + 1 * MS;
      m->spoil(&s, k, t);
      if (sys_bad_check_state(m, &s, t) != 0)
        return -1;
    }
    if (write_state(r->wr_state, &s) != 0)
      return -1;
  }
  return 0;
}

/* Round k of every active estimate maker: one bad estimate at t. A write the
 * writer refuses is counted as refused; any other failure is an error. */
static int table_estimates(table_run *r, const options *o, long k, long long t)
{
  static sys_bad_points pts;
  for (size_t i = 0; i < sys_est_maker_count; i++) {
    const sys_est_maker *m = &sys_est_makers[i];
    tiltwin_TwinEstimate e;
    if (!sys_bad_reason_known(m->reason))
      continue;
    sys_bad_good_estimate(&e, (uint32_t)(o->base + EST_BASE_OFFSET + (long)i), (unsigned long long)k + 1, t);
    m->spoil(&e, &pts);
    if (sys_bad_check_estimate(m, &e) != 0)
      return -1;
    dds_return_t rc = dds_write(r->wr_est, &e);
    if (rc == DDS_RETCODE_OK)
      r->est_sent[i]++;
    else if (rc == DDS_RETCODE_BAD_PARAMETER || rc == DDS_RETCODE_ERROR)
      r->est_refused[i]++;
    else {
      fprintf(stderr, PROG ": dds_write of an estimate: %s\n", dds_strretcode(rc));
      return -1;
    }
  }
  return 0;
}

static void table_report(const table_run *r, const options *o)
{
  for (size_t i = 0; i < sys_state_maker_count; i++) {
    const sys_state_maker *m = &sys_state_makers[i];
    if (sys_bad_reason_known(m->reason))
      printf("state %s %ld %s %ld\n", m->name, o->base + (long)i, m->reason, o->count);
    else
      printf("inactive %s %s\n", m->name, m->reason);
  }
  for (size_t i = 0; i < sys_est_maker_count; i++) {
    const sys_est_maker *m = &sys_est_makers[i];
    long id = o->base + EST_BASE_OFFSET + (long)i;
    if (!sys_bad_reason_known(m->reason))
      printf("inactive %s %s\n", m->name, m->reason);
    else if (r->est_refused[i] == o->count)
      printf("estimate %s %ld %s refused\n", m->name, id, m->reason);
    else
      printf("estimate %s %ld %s %ld\n", m->name, id, m->reason, r->est_sent[i]);
  }
}

static int run_table(dds_entity_t pp, const options *o, const tiltwin_ChassisState *tmpl)
{
  table_run r = {.tmpl = tmpl};
  if ((r.wr_state = writer(pp, TW_TOPIC_STATE, o->state_readers)) < 0 ||
      (r.wr_est = writer(pp, TW_TOPIC_ESTIMATE, o->estimate_readers)) < 0)
    return -1;
  for (long k = 0; k < o->count; k++) {
    long long t = (k + 1) * o->period_ms * MS;
    if (table_states(&r, o, k, t, 0) != 0)
      return -1;
    dds_sleepfor(DDS_MSECS(o->period_ms) / 2);
    if (table_states(&r, o, k, t, 1) != 0 || table_estimates(&r, o, k, t) != 0)
      return -1;
    dds_sleepfor(DDS_MSECS(o->period_ms) / 2);
  }
  for (size_t i = 0; i < sys_est_maker_count; i++)
    if (r.est_refused[i] != 0 && r.est_refused[i] != o->count) {
      fprintf(stderr, PROG ": %s: %ld of %ld estimates refused by the writer\n", sys_est_makers[i].name,
              r.est_refused[i], o->count);
      return -1;
    }
  table_report(&r, o);
  return 0;
}

/* ------------------------------------------------------------ flood */

static long long mono_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static long long wall_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static void sleep_until_mono(long long t_ns)
{
  struct timespec ts = {(time_t)(t_ns / 1000000000LL), (long)(t_ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
    ;
}

/* The vehicle's samples in one flood run: seq and data time go on across the phases. */
typedef struct flood_run {
  dds_entity_t wr;
  const tiltwin_ChassisState *tmpl;
  long id;
  unsigned long long seq;
  long long t, t_good; /* ns: data time of the last sample, of the last good one */
} flood_run;

/* n good samples at 100 Hz. */
static int flood_good(flood_run *f, int n)
{
  for (int i = 0; i < n; i++) {
    f->t += 10 * MS;
    tiltwin_ChassisState s = sample(f->tmpl, f->id, ++f->seq, f->t);
    if (write_state(f->wr, &s) != 0)
      return -1;
    f->t_good = f->t;
    dds_sleepfor(DDS_MSECS(10));
  }
  return 0;
}

/* Up to n bad samples at rate_hz on a fixed schedule, the active makers in
 * turn, for at most seconds of the clock: a writer slowed by a loaded
 * machine sends fewer, never for longer (time-ahead's samples, 4.5 s past
 * the last good one, are only bad while less than 3.5 s have passed since
 * it). Returns the number sent, or -1. */
static long flood_bad(flood_run *f, long n, double rate_hz, double seconds)
{
  size_t act[EST_BASE_OFFSET], na = 0;
  long long start = mono_ns(), period = (long long)(1e9 / rate_hz), end = start + (long long)(seconds * 1e9);
  long j;
  for (size_t i = 0; i < sys_state_maker_count; i++)
    if (sys_bad_reason_known(sys_state_makers[i].reason))
      act[na++] = i;
  for (j = 0; j < n && mono_ns() < end; j++) {
    long long due = start + j * period;
    if (due - mono_ns() > 200000) /* batch the writes that are due within 0.2 ms */
      sleep_until_mono(due);
    f->t += period;
    tiltwin_ChassisState s = sample(f->tmpl, f->id, ++f->seq, f->t);
    const sys_state_maker *m = &sys_state_makers[act[(size_t)j % na]];
    m->spoil(&s, j / (long)na, f->t_good);
    if (sys_bad_check_state(m, &s, f->t_good) != 0 || write_state(f->wr, &s) != 0)
      return -1;
  }
  return j;
}

static int run_flood(dds_entity_t pp, const options *o, const tiltwin_ChassisState *tmpl)
{
  flood_run f = {.tmpl = tmpl, .id = o->base};
  long n = (long)(o->rate_hz * o->seconds);
  long long w0, w1, m0, m1;
  if ((f.wr = writer(pp, TW_TOPIC_STATE, o->state_readers)) < 0 || flood_good(&f, FLOOD_GOOD) != 0)
    return -1;
  w0 = wall_ns();
  m0 = mono_ns();
  if ((n = flood_bad(&f, n, o->rate_hz, o->seconds)) < 0)
    return -1;
  m1 = mono_ns();
  w1 = wall_ns();
  printf("flood %ld %ld %.0f %lld %lld\n", f.id, n, (double)n * 1e9 / (double)(m1 - m0), w0, w1);
  sleep_until_mono(m1 + FLOOD_PAUSE_NS);
  printf("recover %ld %llu\n", f.id, f.seq + 1);
  return flood_good(&f, FLOOD_GOOD);
}

int main(int argc, char **argv)
{
  options o;
  tiltwin_ChassisState tmpl;
  char err[256];
  const char *missing;
  int status = 1, rc;
  memset(&tmpl, 0, sizeof tmpl);
  if ((rc = parse_args(argc, argv, &o)) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if (sys_state_maker_count > EST_BASE_OFFSET || sys_est_maker_count > MAX_EST_MAKERS) {
    fprintf(stderr, PROG ": more makers than vehicle ids set aside for them\n");
    return 1;
  }
  if ((missing = sys_bad_uncovered()) != NULL) {
    fprintf(stderr, PROG ": the validator's reason '%s' has no bad-sample maker (add one to tests/system/sys_bad.c)\n",
            missing);
    return 1;
  }
  if (load_template(o.template_path, &tmpl) != 0)
    return TWB_CLI_BAD;
  dds_entity_t pp = tw_dds_participant_create(&o.dds, err, sizeof err);
  if (pp < 0) {
    fprintf(stderr, PROG ": %s\n", err);
    return 1;
  }
  if ((o.flood ? run_flood(pp, &o, &tmpl) : run_table(pp, &o, &tmpl)) == 0)
    status = 0;
  fflush(stdout);
  tw_dds_participant_delete(pp);
  return status;
}
