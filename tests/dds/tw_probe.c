/* tw_probe: a test helper that publishes or checks every field of every tiltwin
 * topic with deterministic values derived from a seed, so multi-process DDS
 * tests can prove samples arrive intact, late joiners get every alert and
 * deadline and liveliness are reported in time.
 *
 *   tw_probe pub TOPIC [--seed S] [--count N] [--period-ms P] [--wait-match MS]
 *                      [--hold-ms H] [--ready-file F] [DDS options]
 *   tw_probe sub TOPIC [--seed S] [--count N] [--exact] [--timeout-ms T]
 *                      [--expect deadline|liveliness] [--kill-pid PID]
 *                      [--min-frac A] [--max-frac B] [DDS options]
 *   tw_probe fields    (one line per type: its name and the members the probe
 *                       fills and compares, for checking against the IDL)
 *
 * TOPIC is state, truth, command, estimate or alert. Sample k (k = 1, 2, ...)
 * carries k in its seq (alert_id for alerts); every other field is a hash of
 * (seed, k, field, element), so the reader regenerates the expected sample and
 * compares every byte that went over the wire. Exit status: 0 pass, 1 check
 * failed, 2 bad arguments or DDS failure. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_fields.h"
#include "tw_qos.h"

typedef struct topic_desc {
  const char *arg;
  tw_topic_id id;
} topic_desc;

static const topic_desc topic_descs[] = {
  {"state", TW_TOPIC_STATE},       {"truth", TW_TOPIC_TRUTH}, {"command", TW_TOPIC_COMMAND},
  {"estimate", TW_TOPIC_ESTIMATE}, {"alert", TW_TOPIC_ALERT},
};

/* ------------------------------------------------------------ values */

static uint64_t mix(uint64_t x)
{
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

static uint64_t value_hash(uint64_t seed, uint64_t k, size_t fi, size_t elem)
{
  return mix(mix(mix(seed) ^ k) ^ ((uint64_t)fi << 32 | (uint64_t)elem));
}

/* Exactly representable, sign-mixed, full-mantissa doubles; never NaN or inf. */
static double hash_double(uint64_t h)
{
  return ldexp((double)(int64_t)(h >> 11) - 4503599627370496.0, -30);
}

static float hash_float(uint64_t h)
{
  return (float)(h >> 40) / 1024.0f - 8192.0f;
}

static uint32_t vehicle_of(uint64_t seed)
{
  return (uint32_t)(mix(seed) % 100000u) + 1u;
}

/* Fills the string: 1..size-1 printable characters, XML and quote characters included. */
static void fill_string(char *s, size_t size, uint64_t seed, uint64_t k, size_t fi)
{
  size_t len = 1 + (size_t)(value_hash(seed, k, fi, 0) % (size - 1));
  for (size_t i = 0; i < len; i++)
    s[i] = (char)(' ' + value_hash(seed, k, fi, i + 1) % 95);
  s[len] = '\0';
}


static void fill_scalar(unsigned char *p, const tw_field *f, uint64_t h, uint64_t seed, uint64_t k)
{
  uint8_t u8 = (uint8_t)h;
  bool b = (h & 1u) != 0;
  uint32_t u32 = f->kind == TW_F_KEY ? vehicle_of(seed) : f->kind == TW_F_ENUM ? (uint32_t)(h % f->mod) : (uint32_t)h;
  uint64_t u64 = f->kind == TW_F_INDEX ? k : h;
  double d = hash_double(h);
  float fl = hash_float(h);
  switch (f->kind) {
  case TW_F_U8: memcpy(p, &u8, 1); break;
  case TW_F_BOOL: memcpy(p, &b, sizeof b); break;
  case TW_F_KEY: case TW_F_U32: case TW_F_ENUM: memcpy(p, &u32, 4); break;
  case TW_F_INDEX: case TW_F_U64: case TW_F_I64: memcpy(p, &u64, 8); break;
  case TW_F_F32: memcpy(p, &fl, 4); break;
  case TW_F_F64: memcpy(p, &d, 8); break;
  default: break;
  }
}

static int fill_sample(void *sample, const tw_field *fields, uint64_t seed, uint64_t k);

/* Gives seq (a sequence of any element type: the generated ones share
 * dds_sequence_t's layout) k mod (MAX_PRED + 1) elements of elem bytes,
 * dds_alloc'd and released with the sample, none allocated when empty.
 * Their count, or -1 when out of memory. */
static int64_t seq_make(dds_sequence_t *seq, size_t elem, uint64_t k)
{
  uint32_t n = (uint32_t)(k % (tiltwin_MAX_PRED + 1));
  seq->_maximum = seq->_length = n;
  seq->_release = true;
  seq->_buffer = NULL;
  if (n > 0 && (seq->_buffer = dds_alloc(n * elem)) == NULL)
    return -1;
  return n;
}

/* Fills the trajectory (seq_make's points), point i as sample (k, i) of
 * tw_point_fields() under a seed of this field's own. 0, or -1 when out of
 * memory. */
static int fill_traj(dds_sequence_tiltwin_TiltPoint *seq, uint64_t seed, uint64_t k, size_t fi)
{
  int64_t n = seq_make((dds_sequence_t *)(void *)seq, sizeof seq->_buffer[0], k);
  for (int64_t i = 0; i < n; i++)
    (void)fill_sample(&seq->_buffer[i], tw_point_fields(), value_hash(seed, k, fi, 0), (uint64_t)i);
  return n < 0 ? -1 : 0;
}

/* Fills a sequence of floats (seq_make's), each from its own hash. 0, or -1
 * when out of memory. */
static int fill_floats(dds_sequence_float *seq, uint64_t seed, uint64_t k, size_t fi)
{
  int64_t n = seq_make((dds_sequence_t *)(void *)seq, sizeof seq->_buffer[0], k);
  for (int64_t i = 0; i < n; i++)
    seq->_buffer[i] = hash_float(value_hash(seed, k, fi, (size_t)i));
  return n < 0 ? -1 : 0;
}

/* Fills sample number k of a topic. Returns 0, or -1 when out of memory. */
static int fill_sample(void *sample, const tw_field *fields, uint64_t seed, uint64_t k)
{
  for (size_t fi = 0; fields[fi].name != NULL; fi++) {
    const tw_field *f = &fields[fi];
    unsigned char *p = (unsigned char *)sample + f->offset;
    if (f->kind == TW_F_STR) {
      fill_string((char *)p, f->size, seed, k, fi);
    } else if (f->kind == TW_F_TRAJ) {
      if (fill_traj((dds_sequence_tiltwin_TiltPoint *)(void *)p, seed, k, fi) != 0)
        return -1;
    } else if (f->kind == TW_F_SEQF32) {
      if (fill_floats((dds_sequence_float *)(void *)p, seed, k, fi) != 0)
        return -1;
    } else {
      for (size_t e = 0; e < f->size / tw_fkind_size(f->kind); e++)
        fill_scalar(p + e * tw_fkind_size(f->kind), f, value_hash(seed, k, fi, e), seed, k);
    }
  }
  return 0;
}

/* Two sequences of elements of elem bytes hold the same bytes. */
static bool seq_equal(const void *a, const void *b, size_t elem)
{
  const dds_sequence_t *x = a, *y = b;
  if (x->_length != y->_length)
    return false;
  return x->_length == 0 || memcmp(x->_buffer, y->_buffer, x->_length * elem) == 0;
}

/* Name of the first field where got differs from want, or NULL when all are equal. */
static const char *first_difference(const void *got, const void *want, const tw_field *fields)
{
  for (const tw_field *f = fields; f->name != NULL; f++) {
    const unsigned char *g = (const unsigned char *)got + f->offset;
    const unsigned char *w = (const unsigned char *)want + f->offset;
    bool same;
    if (f->kind == TW_F_STR)
      same = strncmp((const char *)g, (const char *)w, f->size) == 0;
    else if (f->kind == TW_F_TRAJ)
      same = seq_equal(g, w, sizeof(tiltwin_TiltPoint));
    else if (f->kind == TW_F_SEQF32)
      same = seq_equal(g, w, sizeof(float));
    else
      same = memcmp(g, w, f->size) == 0;
    if (!same)
      return f->name;
  }
  return NULL;
}

static uint64_t index_of(const void *sample, const tw_field *fields)
{
  uint64_t k = 0;
  for (const tw_field *f = fields; f->name != NULL; f++)
    if (f->kind == TW_F_INDEX)
      memcpy(&k, (const unsigned char *)sample + f->offset, sizeof k);
  return k;
}

/* ------------------------------------------------------------ options */

typedef struct probe_opts {
  bool pub;
  const topic_desc *topic;
  uint64_t seed;
  uint64_t count;       /* pub: samples to write (0: until signalled); sub: samples needed */
  long long period_ms;  /* pub: time between samples */
  long long wait_match_ms; /* pub: wait this long for a reader before writing (0: do not wait) */
  long long hold_ms;    /* pub: stay alive this long after writing (-1: until signalled) */
  const char *ready_file; /* pub: created once every sample is written (and acknowledged) */
  bool exact;           /* sub: samples 1..count, each exactly once */
  long long timeout_ms; /* sub: give up after this long */
  const char *expect;   /* sub: NULL, "deadline" or "liveliness" */
  long kill_pid;        /* sub: SIGKILL this process once count samples arrived */
  double min_frac, max_frac; /* sub: accepted delay, as fractions of the reader's deadline or lease */
  tw_dds_opts dds;
} probe_opts;

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
  (void)sig;
  stop_requested = 1;
}

#define PROG "tw_probe"

static void usage(FILE *f)
{
  fprintf(f, "usage: tw_probe pub TOPIC [--seed S] [--count N] [--period-ms P] [--wait-match MS]\n"
             "                          [--hold-ms H] [--ready-file F] [DDS options]\n"
             "       tw_probe sub TOPIC [--seed S] [--count N] [--exact] [--timeout-ms T]\n"
             "                          [--expect deadline|liveliness] [--kill-pid PID]\n"
             "                          [--min-frac A] [--max-frac B] [DDS options]\n"
             "       tw_probe fields\n"
             "TOPIC: state, truth, command, estimate or alert. DDS options: %s\n",
          tw_dds_usage());
}

enum { OPT_SEED = 's', OPT_COUNT = 'n', OPT_PERIOD = 'p', OPT_WAIT_MATCH = 'w', OPT_HOLD = 'H', OPT_READY = 'r',
       OPT_EXACT = 'x', OPT_TIMEOUT = 't', OPT_EXPECT = 'e', OPT_KILL_PID = 'k', OPT_MIN_FRAC = 'a',
       OPT_MAX_FRAC = 'b' };

static const struct option long_options[] = {
  {"seed", required_argument, NULL, OPT_SEED},             {"count", required_argument, NULL, OPT_COUNT},
  {"period-ms", required_argument, NULL, OPT_PERIOD},      {"wait-match", required_argument, NULL, OPT_WAIT_MATCH},
  {"hold-ms", required_argument, NULL, OPT_HOLD},          {"ready-file", required_argument, NULL, OPT_READY},
  {"exact", no_argument, NULL, OPT_EXACT},                 {"timeout-ms", required_argument, NULL, OPT_TIMEOUT},
  {"expect", required_argument, NULL, OPT_EXPECT},         {"kill-pid", required_argument, NULL, OPT_KILL_PID},
  {"min-frac", required_argument, NULL, OPT_MIN_FRAC},     {"max-frac", required_argument, NULL, OPT_MAX_FRAC},
  TWB_CLI_LONG_OPTIONS,                                    TW_DDS_LONG_OPTIONS,
  {NULL, 0, NULL, 0}};

static const topic_desc *find_topic(const char *arg)
{
  for (size_t i = 0; i < sizeof topic_descs / sizeof topic_descs[0]; i++)
    if (strcmp(arg, topic_descs[i].arg) == 0)
      return &topic_descs[i];
  return NULL;
}

/* The whole-number value of option opt into *out; 0, or -1 (reported). */
static int whole(const char *opt, long long lo, long long hi, long long *out)
{
  return twb_cli_whole(PROG, opt, optarg, lo, hi, out);
}

/* Applies option c, one with a whole-number value; 0, or -1 (reported). */
static int apply_whole(probe_opts *o, int c)
{
  long long v;
  switch (c) {
  case OPT_SEED:
    if (whole("--seed", 0, 4000000000LL, &v) != 0)
      return -1;
    o->seed = (uint64_t)v;
    return 0;
  case OPT_COUNT:
    if (whole("--count", 0, 10000000, &v) != 0)
      return -1;
    o->count = (uint64_t)v;
    return 0;
  case OPT_KILL_PID:
    if (whole("--kill-pid", 2, 4194304, &v) != 0)
      return -1;
    o->kill_pid = (long)v;
    return 0;
  case OPT_PERIOD: return whole("--period-ms", 0, 100000, &o->period_ms);
  case OPT_WAIT_MATCH: return whole("--wait-match", 0, 1000000, &o->wait_match_ms);
  case OPT_HOLD: return whole("--hold-ms", -1, 10000000, &o->hold_ms);
  case OPT_TIMEOUT: return whole("--timeout-ms", 1, 10000000, &o->timeout_ms);
  default: return -1; /* no whole-number option */
  }
}

/* Applies the option getopt_long returned as c; 0, or -1 (reported). */
static int apply_option(void *user, int c)
{
  probe_opts *o = user;
  switch (c) {
  case OPT_EXACT: o->exact = true; return 0;
  case OPT_READY: o->ready_file = optarg; return 0;
  case OPT_EXPECT:
    if (strcmp(optarg, "deadline") != 0 && strcmp(optarg, "liveliness") != 0) {
      fprintf(stderr, PROG ": --expect must be deadline or liveliness: '%s'\n", optarg);
      return -1;
    }
    o->expect = optarg;
    return 0;
  case OPT_MIN_FRAC: return twb_cli_number(PROG, "--min-frac", optarg, 0, 100, &o->min_frac);
  case OPT_MAX_FRAC: return twb_cli_number(PROG, "--max-frac", optarg, 0, 100, &o->max_frac);
  case OPT_SEED: case OPT_COUNT: case OPT_PERIOD: case OPT_WAIT_MATCH: case OPT_HOLD: case OPT_TIMEOUT:
  case OPT_KILL_PID:
    return apply_whole(o, c);
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
}

/* Parses "pub|sub TOPIC [options]" (argv[0] is pub or sub). Returns 0 to
 * run, 1 after --help or --version, TWB_CLI_BAD on a bad argument (reported). */
static int parse_command(probe_opts *o, int argc, char **argv)
{
  int first, rc = twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, o, &first);
  if (rc != 0)
    return rc;
  if (first + 1 != argc) {
    fprintf(stderr, PROG ": %s needs one TOPIC (state, truth, command, estimate, alert; see --help)\n", argv[0]);
    return TWB_CLI_BAD;
  }
  if ((o->topic = find_topic(argv[first])) == NULL) {
    fprintf(stderr, PROG ": unknown topic '%s' (state, truth, command, estimate, alert)\n", argv[first]);
    return TWB_CLI_BAD;
  }
  if (o->kill_pid != 0 && (o->expect == NULL || strcmp(o->expect, "liveliness") != 0)) {
    fprintf(stderr, PROG ": --kill-pid needs --expect liveliness\n");
    return TWB_CLI_BAD;
  }
  return 0;
}

/* Prints each type's name and the members its table fills and compares,
 * one line per type ("ChassisState vehicle_id seq ..."). Returns 0. */
static int print_fields(void)
{
  for (size_t i = 0; i <= sizeof topic_descs / sizeof topic_descs[0]; i++) {
    int last = i == sizeof topic_descs / sizeof topic_descs[0];
    const char *type = last ? "tiltwin::TiltPoint" : tw_topic_descriptor(topic_descs[i].id)->m_typename;
    const char *colon = strrchr(type, ':');
    printf("%s", colon != NULL ? colon + 1 : type);
    for (const tw_field *f = last ? tw_point_fields() : tw_fields(topic_descs[i].id); f->name != NULL; f++)
      printf(" %s", f->name);
    printf("\n");
  }
  return 0;
}

/* Defaults, then the command line. Returns as parse_command; 1 after
 * "fields" (printed). */
static int parse_args(probe_opts *o, int argc, char **argv)
{
  static const char *const commands[] = {"pub", "sub", "fields", NULL};
  int cmd, status;
  memset(o, 0, sizeof *o);
  o->seed = 1;
  o->count = 100;
  o->period_ms = 5;
  o->wait_match_ms = 10000;
  o->hold_ms = -1;
  o->timeout_ms = 10000;
  o->max_frac = 100;
  tw_dds_opts_default(&o->dds);
  if ((cmd = twb_cli_subcommand(PROG, argc, argv, commands, usage, &status)) < 0)
    return status == 0 ? 1 : status;
  if (cmd == 2) {
    static const struct option no_options[] = {TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
    if ((status = twb_cli_parse(PROG, argc - 1, argv + 1, no_options, usage, NULL, NULL, NULL)) != 0)
      return status;
    return print_fields() == 0 ? 1 : TWB_CLI_BAD;
  }
  o->pub = cmd == 0;
  return parse_command(o, argc - 1, argv + 1);
}

/* ------------------------------------------------------------ time */

static double now_ms(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static void sleep_ms(double ms)
{
  struct timespec ts = {(time_t)(ms / 1e3), (long)(fmod(ms, 1e3) * 1e6)};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR && !stop_requested)
    ;
}

/* ------------------------------------------------------------ publisher */

static int wait_for_reader(dds_entity_t wr, long long timeout_ms)
{
  double t0 = now_ms();
  dds_publication_matched_status_t st;
  while (!stop_requested && now_ms() - t0 < (double)timeout_ms) {
    if (dds_get_publication_matched_status(wr, &st) < 0)
      return -1;
    if (st.current_count > 0)
      return 0;
    sleep_ms(5);
  }
  fprintf(stderr, "tw_probe pub: no reader matched within %lld ms\n", timeout_ms);
  return -1;
}

/* Writes sample k, retrying while a reliable writer's history is full. */
static int write_one(dds_entity_t wr, const probe_opts *o, uint64_t k, uint64_t *retries)
{
  const dds_topic_descriptor_t *desc = tw_topic_descriptor(o->topic->id);
  void *s = dds_alloc(desc->m_size);
  dds_return_t rc;
  if (s == NULL || fill_sample(s, tw_fields(o->topic->id), o->seed, k) != 0) {
    fprintf(stderr, "tw_probe pub: out of memory\n");
    if (s != NULL)
      dds_sample_free(s, desc, DDS_FREE_ALL);
    return -1;
  }
  while ((rc = dds_write(wr, s)) == DDS_RETCODE_TIMEOUT && !stop_requested)
    ++*retries;
  dds_sample_free(s, desc, DDS_FREE_ALL);
  if (rc < 0 && !stop_requested) {
    fprintf(stderr, "tw_probe pub: dds_write: %s\n", dds_strretcode(rc));
    return -1;
  }
  return 0;
}

static int touch(const char *path)
{
  FILE *f = fopen(path, "w");
  if (f == NULL || fclose(f) != 0) {
    fprintf(stderr, "tw_probe pub: cannot create ready file '%s': %s\n", path, strerror(errno));
    return -1;
  }
  return 0;
}

static int run_pub(dds_entity_t pp, const probe_opts *o)
{
  uint64_t k, retries = 0;
  double t_hold;
  dds_entity_t wr = tw_endpoint_create(pp, o->topic->id, TW_ROLE_WRITER, 0, NULL);
  if (wr < 0) {
    fprintf(stderr, "tw_probe pub: cannot create writer: %s\n", dds_strretcode(wr));
    return 2;
  }
  if (o->wait_match_ms > 0 && wait_for_reader(wr, o->wait_match_ms) != 0)
    return 1;
  for (k = 1; !stop_requested && (o->count == 0 || k <= o->count); k++) {
    if (write_one(wr, o, k, &retries) != 0)
      return 2;
    if (o->period_ms > 0)
      sleep_ms((double)o->period_ms);
  }
  if (o->wait_match_ms > 0 && !stop_requested)
    (void)dds_wait_for_acks(wr, DDS_SECS(5));
  printf("pub %s: wrote %llu samples (%llu write retries)\n", o->topic->arg, (unsigned long long)(k - 1),
         (unsigned long long)retries);
  fflush(stdout);
  if (o->ready_file != NULL && touch(o->ready_file) != 0)
    return 2;
  t_hold = now_ms();
  while (!stop_requested && (o->hold_ms < 0 || now_ms() - t_hold < (double)o->hold_ms))
    sleep_ms(10);
  return 0;
}

/* ------------------------------------------------------------ subscriber */

typedef struct sub_state {
  const probe_opts *o;
  void *expected;       /* scratch sample for regeneration */
  uint8_t *seen;        /* --exact: seen[k] for k in 1..count */
  uint64_t distinct;    /* distinct intact samples */
  uint64_t corrupt, duplicates, out_of_range;
  dds_time_t last_source_ts; /* newest source timestamp taken (writer's real-time clock), ns */
  double t_kill_ms;     /* when the writer was killed, or 0 */
  double event_delay_ms; /* measured delay of the expected event, < 0 until seen */
  double period_ms;     /* the reader's deadline (--expect deadline) or liveliness lease, ms */
} sub_state;

static void check_sample(sub_state *st, const void *got)
{
  const probe_opts *o = st->o;
  const dds_topic_descriptor_t *desc = tw_topic_descriptor(o->topic->id);
  uint64_t k = index_of(got, tw_fields(o->topic->id));
  const char *diff;
  dds_sample_free(st->expected, desc, DDS_FREE_CONTENTS);
  memset(st->expected, 0, desc->m_size);
  if (fill_sample(st->expected, tw_fields(o->topic->id), o->seed, k) != 0) {
    st->corrupt++;
    return;
  }
  if ((diff = first_difference(got, st->expected, tw_fields(o->topic->id))) != NULL) {
    if (st->corrupt++ == 0)
      fprintf(stderr, "tw_probe sub %s: sample %llu: field '%s' differs\n", o->topic->arg,
              (unsigned long long)k, diff);
    return;
  }
  if (st->seen == NULL) {
    st->distinct++;
  } else if (k < 1 || k > o->count) {
    st->out_of_range++;
  } else if (st->seen[k]) {
    st->duplicates++;
  } else {
    st->seen[k] = 1;
    st->distinct++;
  }
}

static int take_all(dds_entity_t rd, sub_state *st)
{
  void *buf[64] = {NULL};
  dds_sample_info_t info[64];
  dds_return_t n;
  while ((n = dds_take(rd, buf, info, 64, 64)) > 0) {
    for (int i = 0; i < n; i++) {
      if (!info[i].valid_data)
        continue;
      check_sample(st, buf[i]);
      if (info[i].source_timestamp > st->last_source_ts)
        st->last_source_ts = info[i].source_timestamp;
    }
    (void)dds_return_loan(rd, buf, n);
  }
  if (n < 0) {
    fprintf(stderr, "tw_probe sub: dds_take: %s\n", dds_strretcode(n));
    return -1;
  }
  return 0;
}

/* Looks at the deadline and liveliness statuses; records the delay of the expected event. */
static int check_events(dds_entity_t rd, sub_state *st)
{
  dds_requested_deadline_missed_status_t dl;
  dds_liveliness_changed_status_t lv;
  bool have_all = st->distinct >= st->o->count;
  if (dds_get_requested_deadline_missed_status(rd, &dl) < 0 || dds_get_liveliness_changed_status(rd, &lv) < 0)
    return -1;
  if (st->o->expect == NULL || !have_all || st->event_delay_ms >= 0)
    return 0;
  /* The deadline runs from each sample's arrival, so measure from the newest
   * one's source timestamp (same host: same real-time clock), which a slow
   * wake-up of this process cannot shift. */
  if (strcmp(st->o->expect, "deadline") == 0 && dl.total_count_change > 0)
    st->event_delay_ms = (double)(dds_time() - st->last_source_ts) * 1e-6;
  else if (strcmp(st->o->expect, "liveliness") == 0 && st->t_kill_ms > 0 && lv.not_alive_count_change > 0)
    st->event_delay_ms = now_ms() - st->t_kill_ms;
  return 0;
}

static bool sub_done(const sub_state *st)
{
  if (st->distinct < st->o->count)
    return false;
  return st->o->expect == NULL || st->event_delay_ms >= 0;
}

static int kill_writer_once(sub_state *st)
{
  if (st->o->kill_pid == 0 || st->t_kill_ms > 0 || st->distinct < st->o->count)
    return 0;
  if (kill((pid_t)st->o->kill_pid, SIGKILL) != 0) {
    fprintf(stderr, "tw_probe sub: cannot kill %ld: %s\n", st->o->kill_pid, strerror(errno));
    return -1;
  }
  st->t_kill_ms = now_ms();
  return 0;
}

static int sub_loop(dds_entity_t rd, dds_entity_t ws, sub_state *st)
{
  double t0 = now_ms();
  while (!stop_requested && !sub_done(st)) {
    if (now_ms() - t0 > (double)st->o->timeout_ms)
      return 1;
    if (dds_waitset_wait(ws, NULL, 0, DDS_MSECS(20)) < 0 || take_all(rd, st) != 0 || check_events(rd, st) != 0 ||
        kill_writer_once(st) != 0)
      return 2;
  }
  return sub_done(st) ? 0 : 1;
}

static int report_sub(const sub_state *st, int rc)
{
  const probe_opts *o = st->o;
  bool bad = st->corrupt > 0 || st->duplicates > 0 || st->out_of_range > 0;
  printf("sub %s: %llu intact samples of %llu needed, %llu corrupt, %llu duplicate, %llu out of range\n",
         o->topic->arg, (unsigned long long)st->distinct, (unsigned long long)o->count,
         (unsigned long long)st->corrupt, (unsigned long long)st->duplicates, (unsigned long long)st->out_of_range);
  if (o->expect != NULL && st->event_delay_ms >= 0) {
    double lo = o->min_frac * st->period_ms, hi = o->max_frac * st->period_ms;
    printf("sub %s: %s reported %.1f ms after the %s; %s %.0f ms, accepted %.0f..%.0f ms\n", o->topic->arg,
           o->expect, st->event_delay_ms, strcmp(o->expect, "deadline") == 0 ? "last sample" : "SIGKILL",
           strcmp(o->expect, "deadline") == 0 ? "deadline" : "lease", st->period_ms, lo, hi);
    bad = bad || st->event_delay_ms < lo || st->event_delay_ms > hi;
  } else if (o->expect != NULL) {
    printf("sub %s: %s never reported\n", o->topic->arg, o->expect);
  }
  if (rc == 1)
    printf("sub %s: timed out after %lld ms\n", o->topic->arg, o->timeout_ms);
  fflush(stdout);
  return rc != 0 ? rc : bad ? 1 : 0;
}

/* The period the expected event is measured against: the reader's deadline or its liveliness lease, in ms. */
static int reader_period_ms(dds_entity_t rd, const char *expect, double *out)
{
  dds_qos_t *q = dds_create_qos();
  dds_duration_t d = DDS_INFINITY;
  dds_liveliness_kind_t kind;
  int rc = -1;
  *out = 0;
  if (q == NULL || dds_get_qos(rd, q) < 0)
    goto free_qos;
  if (expect != NULL && strcmp(expect, "deadline") == 0 && !dds_qget_deadline(q, &d))
    goto free_qos;
  if (expect != NULL && strcmp(expect, "liveliness") == 0 && !dds_qget_liveliness(q, &kind, &d))
    goto free_qos;
  *out = d == DDS_INFINITY ? 0 : (double)d * 1e-6;
  rc = 0;
free_qos:
  dds_delete_qos(q);
  return rc;
}

static int run_sub(dds_entity_t pp, const probe_opts *o)
{
  const dds_topic_descriptor_t *desc = tw_topic_descriptor(o->topic->id);
  sub_state st = {.o = o, .event_delay_ms = -1.0};
  dds_entity_t rd, ws;
  int rc = 2;
  if ((st.expected = dds_alloc(desc->m_size)) == NULL)
    return 2;
  memset(st.expected, 0, desc->m_size);
  if (o->exact && (st.seen = calloc(o->count + 1, 1)) == NULL)
    goto free_expected;
  if ((rd = tw_endpoint_create(pp, o->topic->id, TW_ROLE_READER, 0, NULL)) < 0) {
    fprintf(stderr, "tw_probe sub: cannot create reader: %s\n", dds_strretcode(rd));
    goto free_seen;
  }
  if ((ws = dds_create_waitset(pp)) < 0 ||
      dds_set_status_mask(rd, DDS_DATA_AVAILABLE_STATUS | DDS_REQUESTED_DEADLINE_MISSED_STATUS |
                                  DDS_LIVELINESS_CHANGED_STATUS) < 0 ||
      dds_waitset_attach(ws, rd, rd) < 0) {
    fprintf(stderr, "tw_probe sub: cannot set up the waitset\n");
    goto free_seen;
  }
  if (reader_period_ms(rd, o->expect, &st.period_ms) != 0) {
    fprintf(stderr, "tw_probe sub: cannot read the reader's QoS\n");
    goto free_seen;
  }
  rc = report_sub(&st, sub_loop(rd, ws, &st));
free_seen:
  free(st.seen);
free_expected:
  dds_sample_free(st.expected, desc, DDS_FREE_ALL);
  return rc;
}

/* ------------------------------------------------------------ main */

int main(int argc, char **argv)
{
  probe_opts o;
  char err[256];
  dds_entity_t pp;
  struct sigaction sa;
  int rc;
  if ((rc = parse_args(&o, argc, argv)) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  if ((pp = tw_dds_participant_create(&o.dds, err, sizeof err)) < 0) {
    fprintf(stderr, "tw_probe: %s\n", err);
    return 2;
  }
  rc = o.pub ? run_pub(pp, &o) : run_sub(pp, &o);
  tw_dds_participant_delete(pp);
  return rc;
}
