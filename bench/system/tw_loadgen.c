/* tw_loadgen: the system benchmark's load generator. Replays recorded plant
 * states over DDS (ChassisState) and measures what comes back:
 *   fleet mode: N vehicles at RATE Hz each (distinct ids, fresh seq and
 *     t_ns), one datagram per state as N separate machines would send them
 *     (staggered phases), or with --gateway G as site gateways would: groups
 *     of G vehicles due at once, in one shard bucket (lg_ids: their states
 *     share a writer), flushed together (with Internal/WriteBatch in the
 *     configuration: a few messages per group). TwinEstimates matched by
 *     (vehicle_id, state_seq) give the latency from dds_write of the state to
 *     the estimate's arrival for every --timed-every'th vehicle (a sample:
 *     timing them all cost the generator more than the twin), and the share
 *     of the measured window's states, of all vehicles, that got an estimate;
 *   alert mode: one vehicle's recording (a tip-over) replayed RUNS times
 *     under fresh ids; Alerts matched by raise_t_ns give the latency from
 *     dds_write of that state to the alert's arrival.
 * Prints one JSON object line on stdout. Exit 0, 1 (DDS failure, nobody to
 * talk to) or 2 (bad argument or recording). */
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include <cjson/cJSON.h>
#include <dds/dds.h>

#include "lg_ids.h"
#include "lg_record.h"
#include "lg_send.h"
#include "lg_stats.h"
#include "tiltwin.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"
#include "tw_shard.h"
#include "tw_traj.h"

#define RING 256          /* per-vehicle write times kept: 2.56 s at 100 Hz */
#define RX_BATCH 64       /* samples per dds_take in the listeners */
#define MAX_VEHICLES 20000
#define MAX_RUNS 1000
/* Alert kinds timed: TIP_WARNING, TIP_IMMINENT, DIVERGENCE. STALE alerts are
 * not: their raise_t_ns names the last sample before a silence. */
#define TIMED_KINDS (tiltwin_ALERT_DIVERGENCE + 1)

typedef enum mode { MODE_FLEET, MODE_ALERT } mode;

typedef struct options {
  tw_dds_opts dds;
  const char *states;  /* plant log */
  mode mode;
  uint32_t vehicles;   /* fleet size */
  uint32_t id_base;    /* first vehicle id */
  uint32_t runs;       /* alert mode: replays */
  double rate_hz;      /* Hz per vehicle (default 100, the recording's rate) */
  double warmup_s;     /* s sent before the measured window */
  double window_s;     /* s, the measured window */
  double drain_s;      /* s waited after the last write for late answers */
  double match_s;      /* s to wait for the readers to appear */
  uint32_t readers;    /* ChassisState readers to wait for, per bucket writer */
  uint32_t gateway;    /* vehicles per gateway batch; 0: one datagram per state */
  uint32_t timed_every; /* the latency of every this many'th vehicle is timed */
} options;

typedef struct fleet_rx {
  lg_slot *ring;                   /* timed vehicles * RING */
  lg_ids ids;                      /* the fleet's vehicle ids */
  unsigned char *heard;            /* per vehicle index: 1 once a window's estimate of it came */
  uint32_t timed_every;
  uint64_t first_seq, last_seq;    /* the measured window's states */
  uint32_t *lat_ns;                /* latencies of the window's estimates */
  size_t lat_cap;
  _Atomic size_t lat_n;
  _Atomic uint64_t received, unmatched, foreign;
  void *own[RX_BATCH];             /* the listener's samples, refilled by each take */
} fleet_rx;

typedef struct alert_hit {
  int kind;
  uint32_t run;
  double lat_ns;     /* ns, state written -> Alert arrived */
  double est_ns;     /* ns, same state written -> its TwinEstimate arrived (NAN: not seen) */
  double compute_ns; /* ns, the twin's compute_ns for that estimate (NAN: not seen) */
} alert_hit;

typedef struct alert_rx {
  _Atomic int64_t *wtime;          /* ns, write time of sample k of the current run, 0: not yet */
  _Atomic int64_t *etime;          /* ns, arrival of its TwinEstimate, 0: not yet */
  _Atomic int64_t *ecomp;          /* ns, that estimate's compute_ns */
  size_t n;
  _Atomic uint32_t vehicle;        /* vehicle id of the current run */
  _Atomic int64_t t0_ns;           /* t_ns of its sample 0 */
  int64_t period_ns;
  _Atomic int seen[TIMED_KINDS];   /* this run already timed this kind */
  alert_hit *hit;                  /* runs * TIMED_KINDS */
  size_t hit_cap;
  _Atomic size_t hit_n;
  _Atomic uint32_t run;
  _Atomic uint64_t foreign;
} alert_rx;

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig)
{
  (void)sig;
  stop_flag = 1;
}

/* ------------------------------------------------------------ options */

static void usage(FILE *f)
{
  fprintf(f,
          "usage: tw_loadgen --states PLANT_LOG [--mode fleet|alert] [--vehicles N] [--id-base ID]\n"
          "                  [--rate HZ] [--warmup S] [--window S] [--drain S] [--runs R]\n"
          "                  [--match-timeout S] [--readers K] [--gateway G] [--timed-every M] %s\n"
          "Replays the recorded ChassisStates over DDS; fleet mode times TwinEstimates, alert mode\n"
          "times Alerts. One JSON line of results on stdout.\n"
          "--gateway G: send the fleet in batches of G vehicles of one shard bucket each (their ids\n"
          "  TW_SHARD_BUCKETS apart; default 0: one datagram per state, consecutive ids).\n"
          "--timed-every M: time the estimates of every M'th vehicle (default 10).\n",
          tw_dds_usage());
}

#define PROG "tw_loadgen"

enum { OPT_STATES = 's', OPT_MODE = 'm', OPT_VEHICLES = 'n', OPT_ID_BASE = 'i', OPT_RUNS = 'R', OPT_READERS = 'k',
       OPT_RATE = 'r', OPT_WARMUP = 'w', OPT_WINDOW = 'W', OPT_DRAIN = 'd', OPT_MATCH = 'M', OPT_GATEWAY = 'g',
       OPT_TIMED = 't' };

static const struct option long_options[] = {
  {"states", required_argument, NULL, OPT_STATES},       {"mode", required_argument, NULL, OPT_MODE},
  {"vehicles", required_argument, NULL, OPT_VEHICLES},   {"id-base", required_argument, NULL, OPT_ID_BASE},
  {"runs", required_argument, NULL, OPT_RUNS},           {"readers", required_argument, NULL, OPT_READERS},
  {"rate", required_argument, NULL, OPT_RATE},           {"warmup", required_argument, NULL, OPT_WARMUP},
  {"window", required_argument, NULL, OPT_WINDOW},       {"drain", required_argument, NULL, OPT_DRAIN},
  {"match-timeout", required_argument, NULL, OPT_MATCH}, {"gateway", required_argument, NULL, OPT_GATEWAY},
  {"timed-every", required_argument, NULL, OPT_TIMED},   TWB_CLI_LONG_OPTIONS,
  TW_DDS_LONG_OPTIONS,                                   {NULL, 0, NULL, 0}};

static int parse_num(const char *opt, double lo, double hi, double *out)
{
  return twb_cli_number(PROG, opt, optarg, lo, hi, out);
}

static int parse_count(const char *opt, long long lo, long long hi, uint32_t *out)
{
  long long v;
  if (twb_cli_whole(PROG, opt, optarg, lo, hi, &v) != 0)
    return -1;
  *out = (uint32_t)v;
  return 0;
}

/* Applies the option getopt_long returned as c; 0, or -1 (reported). */
static int apply_option(void *user, int c)
{
  options *o = user;
  switch (c) {
  case OPT_STATES: o->states = optarg; return 0;
  case OPT_MODE:
    if (strcmp(optarg, "fleet") != 0 && strcmp(optarg, "alert") != 0) {
      fprintf(stderr, PROG ": --mode: '%s' is neither 'fleet' nor 'alert'\n", optarg);
      return -1;
    }
    o->mode = optarg[0] == 'f' ? MODE_FLEET : MODE_ALERT;
    return 0;
  case OPT_VEHICLES: return parse_count("--vehicles", 1, MAX_VEHICLES, &o->vehicles);
  case OPT_ID_BASE: return parse_count("--id-base", 0, 4000000000LL, &o->id_base);
  case OPT_RUNS: return parse_count("--runs", 1, MAX_RUNS, &o->runs);
  case OPT_READERS: return parse_count("--readers", 1, 100, &o->readers);
  case OPT_RATE: return parse_num("--rate", 0.1, 10000.0, &o->rate_hz);
  case OPT_WARMUP: return parse_num("--warmup", 0.0, 3600.0, &o->warmup_s);
  case OPT_WINDOW: return parse_num("--window", 0.01, 3600.0, &o->window_s);
  case OPT_DRAIN: return parse_num("--drain", 0.0, 60.0, &o->drain_s);
  case OPT_MATCH: return parse_num("--match-timeout", 0.1, 600.0, &o->match_s);
  case OPT_GATEWAY: return parse_count("--gateway", 0, MAX_VEHICLES, &o->gateway);
  case OPT_TIMED: return parse_count("--timed-every", 1, MAX_VEHICLES, &o->timed_every);
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
}

/* What the options leave to check; 0, or -1 (reported). */
static int check_options(const options *o)
{
  if (o->states == NULL) {
    fprintf(stderr, PROG ": --states PLANT_LOG is required (see --help)\n");
    return -1;
  }
  lg_ids ids = lg_ids_make(o->id_base, o->vehicles, o->gateway);
  if ((uint64_t)o->id_base + o->vehicles + o->runs > 0xffffffffull || lg_ids_max(&ids) > 0xffffffffull) {
    fprintf(stderr, PROG ": --id-base: ids would pass 2^32-1\n");
    return -1;
  }
  return 0;
}

/* Returns 0 to run, 1 after --help or --version, TWB_CLI_BAD on a bad
 * argument (reported). */
static int parse_args(options *o, int argc, char **argv)
{
  tw_dds_opts dds;
  int rc;
  tw_dds_opts_default(&dds);
  *o = (options){.dds = dds, .mode = MODE_FLEET, .vehicles = 10, .id_base = 1000, .runs = 10,
                 .rate_hz = 100.0, .warmup_s = 2.0, .window_s = 10.0, .drain_s = 1.0, .match_s = 20.0,
                 .readers = 1, .gateway = 0, .timed_every = 10};
  if ((rc = twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, o, NULL)) != 0)
    return rc;
  return check_options(o) == 0 ? 0 : TWB_CLI_BAD;
}

/* ------------------------------------------------------------ DDS helpers */

/* Makes the state writers of the vehicles of ids (one per bucket: each
 * vehicle's states go out in its shard bucket's partition). 0, or the
 * first negative DDS return code. */
static dds_return_t make_writers(tw_bucket_writers *bw, const lg_ids *ids)
{
  for (uint32_t v = 0; v < ids->n; v++) {
    dds_entity_t wr = tw_bucket_writer(bw, lg_ids_id(ids, v));
    if (wr < 0)
      return wr;
  }
  return 0;
}

/* True when every writer made in bw has at least `readers` matched readers. */
static bool writers_matched(const tw_bucket_writers *bw, uint32_t readers)
{
  dds_publication_matched_status_t pm;
  for (uint32_t k = 0; k < TW_SHARD_BUCKETS; k++)
    if (bw->wr[k] > 0 && (dds_get_publication_matched_status(bw->wr[k], &pm) < 0 || pm.current_count < readers))
      return false;
  return true;
}

/* Waits until every writer of bw has at least `readers` matched readers
 * and `rd` at least one matched writer. 0, or -1 on timeout or signal. */
static int wait_matched(const tw_bucket_writers *bw, dds_entity_t rd, uint32_t readers, double timeout_s)
{
  int64_t end = lg_mono_ns() + (int64_t)(timeout_s * 1e9);
  dds_subscription_matched_status_t sm;
  while (!stop_flag && lg_mono_ns() < end) {
    if (dds_get_subscription_matched_status(rd, &sm) < 0)
      return -1;
    if (sm.current_count >= 1 && writers_matched(bw, readers))
      return 0;
    dds_sleepfor(DDS_MSECS(10));
  }
  fprintf(stderr, "tw_loadgen: after %.1f s, %s\n", timeout_s,
          "the expected readers of ChassisState or the writer of the answers did not appear");
  return -1;
}

static dds_entity_t make_reader(dds_entity_t pp, tw_topic_id id, dds_on_data_available_fn fn, void *arg)
{
  dds_listener_t *l = dds_create_listener(arg);
  dds_entity_t rd;
  if (l == NULL)
    return DDS_RETCODE_OUT_OF_RESOURCES;
  dds_lset_data_available(l, fn);
  rd = tw_endpoint_create(pp, id, TW_ROLE_READER, 0, l);
  dds_delete_listener(l);
  return rd;
}

/* ------------------------------------------------------------ fleet mode */

static void fleet_account(fleet_rx *x, const tiltwin_TwinEstimate *e, int64_t now)
{
  uint32_t v;
  lg_slot *s;
  uint64_t s1, s2;
  int64_t t;
  if (!lg_ids_index(&x->ids, e->vehicle_id, &v)) {
    atomic_fetch_add(&x->foreign, 1);
    return;
  }
  if (e->state_seq < x->first_seq || e->state_seq > x->last_seq)
    return;
  atomic_fetch_add(&x->received, 1);
  x->heard[v] = 1; /* the listener's alone until the reader is deleted */
  if (v % x->timed_every != 0)
    return;
  s = &x->ring[(size_t)(v / x->timed_every) * RING + e->state_seq % RING];
  s1 = atomic_load(&s->seq);
  t = atomic_load(&s->t);
  s2 = atomic_load(&s->seq);
  if (s1 != e->state_seq || s2 != s1) {
    atomic_fetch_add(&x->unmatched, 1); /* older than the ring, or not ours */
    return;
  }
  size_t i = atomic_fetch_add(&x->lat_n, 1);
  if (i < x->lat_cap)
    x->lat_ns[i] = (uint32_t)((now - t) > 0xffffffffLL ? 0xffffffffLL : (now - t));
}

/* Takes every waiting sample of rd and hands each valid one, with its
 * arrival time, to each(arg, sample, now): into own[0..RX_BATCH) when given
 * (samples whose buffers are kept and refilled: no allocation per sample),
 * else loaned. */
static void take_all(dds_entity_t rd, void *const *own, void *arg, void (*each)(void *, const void *, int64_t))
{
  void *ptrs[RX_BATCH];
  dds_sample_info_t info[RX_BATCH];
  dds_return_t n;
  for (;;) {
    if (own != NULL)
      memcpy(ptrs, own, sizeof ptrs);
    else
      ptrs[0] = NULL;
    if ((n = dds_take(rd, ptrs, info, RX_BATCH, RX_BATCH)) <= 0)
      return;
    int64_t now = lg_mono_ns();
    for (int k = 0; k < n; k++)
      if (info[k].valid_data)
        each(arg, ptrs[k], now);
    if (own == NULL)
      (void)dds_return_loan(rd, ptrs, n);
  }
}

static void fleet_each(void *arg, const void *e, int64_t now)
{
  fleet_account(arg, e, now);
}

static void on_estimates(dds_entity_t rd, void *arg)
{
  fleet_rx *x = arg;
  take_all(rd, x->own, arg, fleet_each);
}

/* Frees the estimate listener's own samples (those made). */
static void own_samples_free(fleet_rx *x)
{
  for (int k = 0; k < RX_BATCH; k++)
    if (x->own[k] != NULL)
      tiltwin_TwinEstimate_free(x->own[k], DDS_FREE_ALL);
}

/* The estimate listener's own samples, their trajectories (today's form,
 * tw_traj.h) allocated at their largest; 0, or -1 out of memory (what was
 * made, freed). */
static int own_samples_make(fleet_rx *x)
{
  for (int k = 0; k < RX_BATCH; k++) {
    tiltwin_TwinEstimate *e = x->own[k] = tiltwin_TwinEstimate__alloc();
    if (e == NULL || tw_traj_reserve(e) != 0) {
      own_samples_free(x);
      return -1;
    }
  }
  return 0;
}

static double cpu_s(void)
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
         1e-6 * (double)ru.ru_stime.tv_usec;
}

static void add_us(cJSON *o, const char *key, double ns)
{
  if (isfinite(ns))
    cJSON_AddNumberToObject(o, key, round(ns / 10.0) / 100.0);
  else
    cJSON_AddNullToObject(o, key);
}

static int print_json(cJSON *o)
{
  char *text = o ? cJSON_PrintUnformatted(o) : NULL;
  int rc = text != NULL && printf("%s\n", text) > 0 && fflush(stdout) == 0 ? 0 : 1;
  free(text);
  cJSON_Delete(o);
  if (rc != 0)
    fprintf(stderr, "tw_loadgen: cannot print the results\n");
  return rc;
}

/* Wall-clock (CLOCK_REALTIME) bounds of the measured window's sends. */
typedef struct window_rt {
  double start_s, end_s; /* s since the epoch */
} window_rt;

static int fleet_report(const options *o, const lg_sender *s, fleet_rx *x, uint64_t window_sent, double window_wall_s,
                        window_rt wrt, double wall_s, double cpu)
{
  size_t n = atomic_load(&x->lat_n) < x->lat_cap ? atomic_load(&x->lat_n) : x->lat_cap;
  double *lat = malloc((n ? n : 1) * sizeof *lat);
  cJSON *r = cJSON_CreateObject();
  uint64_t got = atomic_load(&x->received);
  if (lat == NULL || r == NULL) {
    free(lat);
    cJSON_Delete(r);
    fprintf(stderr, "tw_loadgen: out of memory\n");
    return 1;
  }
  for (size_t i = 0; i < n; i++)
    lat[i] = x->lat_ns[i];
  cJSON_AddStringToObject(r, "mode", "fleet");
  cJSON_AddNumberToObject(r, "vehicles", o->vehicles);
  cJSON_AddNumberToObject(r, "gateway", o->gateway);
  cJSON_AddNumberToObject(r, "timed_vehicles", (o->vehicles + o->timed_every - 1) / o->timed_every);
  cJSON_AddNumberToObject(r, "rate_hz", 1e9 / (double)s->period_ns);
  cJSON_AddNumberToObject(r, "window_s", o->window_s);
  cJSON_AddNumberToObject(r, "states_sent", (double)window_sent);
  cJSON_AddNumberToObject(r, "send_rate_hz", round((double)window_sent / window_wall_s));
  cJSON_AddNumberToObject(r, "window_start_s", wrt.start_s);
  cJSON_AddNumberToObject(r, "window_end_s", wrt.end_s);
  cJSON_AddNumberToObject(r, "estimates_received", (double)got);
  cJSON_AddNumberToObject(r, "ratio", window_sent ? (double)got / (double)window_sent : 0.0);
  uint32_t heard = 0;
  for (uint32_t v = 0; v < x->ids.n; v++)
    heard += x->heard[v];
  cJSON_AddNumberToObject(r, "vehicles_answered", heard);
  add_us(r, "lat_median_us", lg_quantile(lat, n, 0.5));
  add_us(r, "lat_p99_us", lg_quantile(lat, n, 0.99));
  add_us(r, "lat_max_us", n ? lat[n - 1] : NAN);
  cJSON_AddNumberToObject(r, "unmatched", (double)atomic_load(&x->unmatched));
  cJSON_AddNumberToObject(r, "foreign", (double)atomic_load(&x->foreign)); /* ids not of this fleet */
  cJSON_AddNumberToObject(r, "write_errors", (double)s->write_errors);
  cJSON_AddNumberToObject(r, "late_writes", (double)s->late);
  add_us(r, "late_max_us", (double)s->late_max_ns);
  cJSON_AddNumberToObject(r, "loadgen_cpu_share", round(1000.0 * cpu / wall_s) / 1000.0);
  free(lat);
  return print_json(r);
}

/* Sends cycles [k0, k1) of every vehicle; stops early on a signal. */
static void send_cycles(lg_sender *s, fleet_rx *x, uint64_t k0, uint64_t k1)
{
  uint32_t n = x->ids.n;
  for (uint64_t k = k0; k < k1 && !stop_flag; k++)
    for (uint32_t v = 0; v < n; v++) {
      lg_slot *sl = v % x->timed_every == 0 ? &x->ring[(size_t)(v / x->timed_every) * RING + (k + 1) % RING] : NULL;
      lg_send_one(s, sl, NULL, lg_ids_id(&x->ids, v), v, n, k);
    }
}

static int run_fleet(const options *o, dds_entity_t pp, const lg_record *rec)
{
  fleet_rx x = {.ids = lg_ids_make(o->id_base, o->vehicles, o->gateway), .timed_every = o->timed_every};
  uint32_t timed = (o->vehicles + o->timed_every - 1) / o->timed_every;
  tw_bucket_writers bw;
  lg_sender s;
  dds_entity_t wr, rd;
  uint64_t kw, km, sent_before;
  int64_t t_start, t_window;
  double c0;
  int rc = 1;
  x.ring = calloc((size_t)timed * RING, sizeof *x.ring);
  x.heard = calloc(o->vehicles ? o->vehicles : 1, 1);
  tw_bucket_writers_init(&bw, pp, TW_TOPIC_STATE);
  lg_sender_start(&s, &bw, o->gateway, rec, o->rate_hz, &stop_flag); /* its period; started again once matched */
  kw = (uint64_t)llround(o->warmup_s * 1e9 / (double)s.period_ns);
  km = (uint64_t)llround(o->window_s * 1e9 / (double)s.period_ns);
  x.first_seq = kw + 1;
  x.last_seq = kw + km;
  x.lat_cap = (size_t)(km * timed);
  x.lat_ns = malloc(x.lat_cap * sizeof *x.lat_ns);
  if (x.ring == NULL || x.heard == NULL || x.lat_ns == NULL || own_samples_make(&x) != 0) {
    fprintf(stderr, "tw_loadgen: out of memory for %u vehicles\n", (unsigned)o->vehicles);
    goto free_mem;
  }
  wr = make_writers(&bw, &x.ids);
  rd = make_reader(pp, TW_TOPIC_ESTIMATE, on_estimates, &x);
  if (wr < 0 || rd < 0) {
    fprintf(stderr, "tw_loadgen: cannot create the state writers or estimate reader: %s\n",
            dds_strretcode(wr < 0 ? wr : rd));
    goto free_mem;
  }
  if (wait_matched(&bw, rd, o->readers, o->match_s) != 0)
    goto delete_endpoints;
  t_start = lg_mono_ns();
  c0 = cpu_s();
  lg_sender_start(&s, &bw, o->gateway, rec, o->rate_hz, &stop_flag);
  send_cycles(&s, &x, 0, kw);
  sent_before = s.sent;
  t_window = lg_mono_ns();
  window_rt wrt = {.start_s = (double)dds_time() / 1e9};
  send_cycles(&s, &x, kw, kw + km);
  double window_wall = (double)(lg_mono_ns() - t_window) / 1e9;
  wrt.end_s = (double)dds_time() / 1e9;
  lg_sleep_until(lg_mono_ns() + (int64_t)(o->drain_s * 1e9), &stop_flag);
  /* Deleting the reader waits for a running listener: afterwards x is ours alone. */
  (void)dds_delete(rd);
  rd = 0;
  rc = stop_flag ? 1 : fleet_report(o, &s, &x, s.sent - sent_before, window_wall, wrt,
                                     (double)(lg_mono_ns() - t_start) / 1e9, cpu_s() - c0);
delete_endpoints:
  if (rd > 0)
    (void)dds_delete(rd);
free_mem:
  own_samples_free(&x);
  free(x.lat_ns);
  free(x.ring);
  free(x.heard);
  return rc;
}

/* ------------------------------------------------------------ alert mode */

static void alert_account(alert_rx *x, const tiltwin_Alert *a, int64_t now)
{
  int64_t d = a->raise_t_ns - atomic_load(&x->t0_ns), w, et;
  int kind = (int)a->kind;
  size_t k = d >= 0 ? (size_t)(d / x->period_ns) : 0;
  if (a->state != tiltwin_ALERT_RAISED || a->vehicle_id != atomic_load(&x->vehicle) || kind < 0 ||
      kind >= TIMED_KINDS || d < 0 || d % x->period_ns != 0 || k >= x->n || (w = atomic_load(&x->wtime[k])) == 0) {
    atomic_fetch_add(&x->foreign, 1); /* earlier runs (transient-local), clears, stale, other vehicles */
    return;
  }
  if (atomic_exchange(&x->seen[kind], 1) != 0)
    return;
  et = atomic_load(&x->etime[k]);
  size_t i = atomic_fetch_add(&x->hit_n, 1);
  if (i < x->hit_cap)
    x->hit[i] = (alert_hit){kind, atomic_load(&x->run), (double)(now - w), et ? (double)(et - w) : NAN,
                            et ? (double)atomic_load(&x->ecomp[k]) : NAN};
}

/* Estimates of the current run's vehicle: when each arrived. */
static void run_estimate(alert_rx *x, const tiltwin_TwinEstimate *e, int64_t now)
{
  int64_t zero = 0;
  if (e->vehicle_id != atomic_load(&x->vehicle) || e->state_seq < 1 || e->state_seq > x->n)
    return;
  atomic_store(&x->ecomp[e->state_seq - 1], e->compute_ns);
  (void)atomic_compare_exchange_strong(&x->etime[e->state_seq - 1], &zero, now);
}

static void run_each(void *arg, const void *e, int64_t now)
{
  run_estimate(arg, e, now);
}

static void on_run_estimates(dds_entity_t rd, void *arg)
{
  take_all(rd, NULL, arg, run_each);
}

static void alert_each(void *arg, const void *al, int64_t now)
{
  alert_account(arg, al, now);
}

static void on_alerts(dds_entity_t rd, void *arg)
{
  take_all(rd, NULL, arg, alert_each);
}

/* One replay of the recording under vehicle id `id`. */
static void alert_run(const options *o, lg_sender *s, alert_rx *x, uint32_t run, uint32_t id)
{
  atomic_store(&x->vehicle, UINT32_MAX);
  for (size_t k = 0; k < x->n; k++) {
    atomic_store(&x->wtime[k], 0);
    atomic_store(&x->etime[k], 0);
  }
  for (int k = 0; k < TIMED_KINDS; k++)
    atomic_store(&x->seen[k], 0);
  lg_sender_start(s, s->bw, 0, s->rec, o->rate_hz, &stop_flag);
  atomic_store(&x->run, run);
  atomic_store(&x->t0_ns, s->t0_data);
  atomic_store(&x->vehicle, id);
  for (size_t k = 0; k < x->n && !stop_flag; k++)
    lg_send_one(s, NULL, &x->wtime[k], id, 0, 1, k);
  lg_sleep_until(lg_mono_ns() + (int64_t)(o->drain_s * 1e9), &stop_flag);
  /* The vehicle leaves: twin and monitor may forget it. */
  tiltwin_ChassisState key = {.vehicle_id = id};
  (void)dds_unregister_instance(tw_bucket_writer(s->bw, id), &key);
}

/* Adds the values of field `off` of kind `kind`'s hits, in us, as array `key`,
 * and their median and p99 as key_median / key_p99. Returns how many. */
static size_t add_series(cJSON *o, const alert_rx *x, size_t n, int kind, size_t off, const char *key)
{
  double *v = malloc((n ? n : 1) * sizeof *v);
  char name[64];
  size_t m = 0;
  if (v == NULL)
    return 0;
  for (size_t i = 0; i < n; i++) {
    double ns = *(const double *)((const char *)&x->hit[i] + off);
    if (x->hit[i].kind == kind && isfinite(ns))
      v[m++] = round(ns / 10.0) / 100.0;
  }
  cJSON_AddItemToObject(o, key, cJSON_CreateDoubleArray(v, (int)m));
  snprintf(name, sizeof name, "%s_median", key);
  add_us(o, name, 1e3 * lg_quantile(v, m, 0.5));
  snprintf(name, sizeof name, "%s_p99", key);
  add_us(o, name, 1e3 * lg_quantile(v, m, 0.99));
  free(v);
  return m;
}

/* Latency statistics of one alert kind over the runs. */
static cJSON *kind_stats(const alert_rx *x, size_t n, int kind, uint32_t runs)
{
  cJSON *o = cJSON_CreateObject();
  if (o == NULL)
    return NULL;
  cJSON_AddNumberToObject(o, "kind", kind);
  cJSON_AddNumberToObject(o, "runs", runs);
  cJSON_AddNumberToObject(o, "runs_raised", (double)add_series(o, x, n, kind, offsetof(alert_hit, lat_ns), "lat_us"));
  (void)add_series(o, x, n, kind, offsetof(alert_hit, est_ns), "est_lat_us");
  (void)add_series(o, x, n, kind, offsetof(alert_hit, compute_ns), "compute_us");
  return o;
}

static int alert_report(const options *o, const alert_rx *x)
{
  size_t n = atomic_load(&x->hit_n) < x->hit_cap ? atomic_load(&x->hit_n) : x->hit_cap;
  cJSON *r = cJSON_CreateObject(), *kinds = cJSON_AddArrayToObject(r, "kinds");
  if (kinds == NULL) {
    cJSON_Delete(r);
    return 1;
  }
  cJSON_AddStringToObject(r, "mode", "alert");
  cJSON_AddNumberToObject(r, "runs", o->runs);
  cJSON_AddNumberToObject(r, "samples_per_run", (double)x->n);
  cJSON_AddNumberToObject(r, "foreign", (double)atomic_load(&x->foreign));
  for (int k = 0; k < TIMED_KINDS; k++)
    cJSON_AddItemToArray(kinds, kind_stats(x, n, k, o->runs));
  return print_json(r);
}

static int run_alerts(const options *o, dds_entity_t pp, const lg_record *rec)
{
  alert_rx x = {.n = rec->n};
  tw_bucket_writers bw;
  lg_sender s;
  dds_entity_t wr, rd, erd = 0;
  int rc = 1;
  x.wtime = calloc(rec->n, sizeof *x.wtime);
  x.etime = calloc(rec->n, sizeof *x.etime);
  x.ecomp = calloc(rec->n, sizeof *x.ecomp);
  x.hit_cap = (size_t)o->runs * TIMED_KINDS;
  x.hit = calloc(x.hit_cap, sizeof *x.hit);
  atomic_store(&x.vehicle, UINT32_MAX);
  if (x.wtime == NULL || x.etime == NULL || x.ecomp == NULL || x.hit == NULL) {
    fprintf(stderr, "tw_loadgen: out of memory\n");
    goto free_mem;
  }
  tw_bucket_writers_init(&bw, pp, TW_TOPIC_STATE);
  lg_sender_start(&s, &bw, 0, rec, o->rate_hz, &stop_flag);
  x.period_ns = s.period_ns;
  lg_ids run_ids = lg_ids_make(o->id_base, o->runs, 0);
  wr = make_writers(&bw, &run_ids);
  rd = make_reader(pp, TW_TOPIC_ALERT, on_alerts, &x);
  erd = make_reader(pp, TW_TOPIC_ESTIMATE, on_run_estimates, &x);
  if (wr < 0 || rd < 0 || erd < 0) {
    fprintf(stderr, "tw_loadgen: cannot create the state writer or alert/estimate reader: %s\n",
            dds_strretcode(wr < 0 ? wr : rd < 0 ? rd : erd));
    goto free_mem;
  }
  if (wait_matched(&bw, rd, o->readers, o->match_s) != 0)
    goto delete_endpoints;
  for (uint32_t r = 0; r < o->runs && !stop_flag; r++)
    alert_run(o, &s, &x, r, o->id_base + r);
  (void)dds_delete(rd);
  (void)dds_delete(erd);
  rd = erd = 0;
  rc = stop_flag ? 1 : alert_report(o, &x);
delete_endpoints:
  if (rd > 0)
    (void)dds_delete(rd);
  if (erd > 0)
    (void)dds_delete(erd);
free_mem:
  free(x.hit);
  free(x.ecomp);
  free(x.etime);
  free(x.wtime);
  return rc;
}

/* ------------------------------------------------------------ main */

int main(int argc, char **argv)
{
  options o;
  lg_record rec;
  char err[512];
  dds_entity_t pp;
  struct sigaction sa;
  int rc = parse_args(&o, argc, argv);
  if (rc != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if (lg_record_load(o.states, UINT32_MAX, &rec, err, sizeof err) != 0) {
    fprintf(stderr, "tw_loadgen: %s\n", err);
    return 2;
  }
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if ((pp = tw_dds_participant_create(&o.dds, err, sizeof err)) < 0) {
    fprintf(stderr, "tw_loadgen: %s\n", err);
    rc = 1;
    goto free_record;
  }
  rc = o.mode == MODE_FLEET ? run_fleet(&o, pp, &rec) : run_alerts(&o, pp, &rec);
  (void)tw_dds_participant_delete(pp);
free_record:
  lg_record_free(&rec);
  return rc;
}
