/* tiltwin-twin: runs the analytic model on every vehicle's ChassisState as it
 * arrives and publishes a TwinEstimate for each (DDS glue around twt_engine).
 * With --threads N, N workers each serve the vehicles with id % N == their
 * index: own engine, own query conditions on the shared readers, own writer
 * (alive while the worker runs). With --shard K/N it reads only its shard's
 * vehicles, with --standby it is the hot standby of that shard (twf_fleet.h,
 * docs/twin.md "Fleets"). */
#define _GNU_SOURCE /* pthread_setname_np: the workers' names, for top -H, gdb and the hang test */
#include <getopt.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"
#include "tw_traj.h"
#include "twb_data.h"
#include "twb_service.h"
#include "twm_chassis.h"
#include "twb_error.h"
#include "twm_tilt.h"
#include "twf_fleet.h"
#include "twt_engine.h"
#include "twt_http.h"

#define BATCH 256    /* samples taken per dds_take */
#define MAX_WORKERS 4 /* --threads: one query-condition filter per worker index below */

typedef struct options {
  tw_dds_opts dds;
  const char *chassis;   /* chassis parameter file */
  twt_config cfg;
  double duration;       /* s of wall time, 0: until signalled */
  double stats_every;    /* s between counter lines on stderr, 0: only at exit */
  int threads;           /* worker threads, 1..MAX_WORKERS */
  const char *http;      /* --http [ADDR:]PORT: serve /metrics; NULL: off */
  twf_config fleet;      /* shard, role, warm-up */
} options;

/* One worker thread: its vehicles' engine, its conditions, its buffers. */
typedef struct worker {
  struct twin *t;
  int index;
  pthread_t thread;
  int started;
  twt_engine *engine;
  pthread_mutex_t lock;   /* guards the snapshot below, copied after every batch */
  twt_counters snap;      /* the engine's counters, skipped samples, active vehicles */
  uint64_t snap_skipped;
  size_t snap_active;
  twh_hist latency;       /* s, take to estimate write (this worker's) */
  twh_hist snap_latency;
  twh_hist per_take;      /* states each of its takes returned */
  twh_hist snap_per_take;
  uint64_t snap_write_failures;
  bool snap_warming;      /* its gate held estimates back at the snapshot */
  dds_entity_t wr;        /* its own TwinEstimate writer (MANUAL_BY_TOPIC: alive while it runs) */
  twf_alive alive;
  dds_entity_t ws, state_cond, cmd_cond;
  tiltwin_ChassisState states[BATCH];
  dds_sample_info_t infos[BATCH];
  tiltwin_TwinEstimate est;
  tw_traj_store traj;     /* est's trajectory */
  uint64_t write_failures;
  twf_gate gate;          /* quiet for --warmup after the start */
  atomic_llong loop_ns;   /* monotonic time its loop last came round, ns (the main thread watches it) */
  bool hung;              /* main thread only: seen not running for longer than the estimate lease */
  int64_t hung_last_ns;   /* main thread only: loop_ns when it was seen hung */
} worker;

typedef struct twin {
  dds_entity_t pp, state_rd, cmd_rd, guard;
  twt_http *http;
  int nworkers;
  worker *w[MAX_WORKERS];
  tw_shard shard;         /* the vehicles this twin serves */
  bool standby;           /* its role */
  twf_watch *watch;       /* the other twins of the fleet */
  pthread_mutex_t watch_lock;
  twf_watch_view watch_view; /* the watch's last view, under watch_lock (the main thread writes it) */
  int64_t checked_ns;     /* main thread: monotonic time it last looked at the workers, ns */
  bool all_alive;         /* main thread: every worker ran within the lease at that look */
} twin;

static atomic_int stop_flag;
static dds_entity_t stop_guard; /* a guard condition the signal handler triggers */
static uint32_t nparts = 1;     /* workers the vehicles are split over (the filters' modulus) */
static uint32_t nshards = 1;    /* shards of the fleet: a shard's ids are spaced by it */

static void on_signal(int sig)
{
  (void)sig;
  atomic_store(&stop_flag, 1);
  if (stop_guard > 0)
    (void)dds_set_guardcondition(stop_guard, true);
}

/* Query-condition filters (they take no argument): part_K_state(s) holds
 * when worker K serves the vehicle of sample s, likewise for commands. */
#define TWIN_PART_FILTERS(K)                                                              \
  static bool part_##K##_state(const void *s)                                            \
  {                                                                                       \
    return ((const tiltwin_ChassisState *)s)->vehicle_id / nshards % nparts == K;        \
  }                                                                                       \
  static bool part_##K##_cmd(const void *s)                                              \
  {                                                                                       \
    return ((const tiltwin_ActuatorCommand *)s)->vehicle_id / nshards % nparts == K;     \
  }
TWIN_PART_FILTERS(0)
TWIN_PART_FILTERS(1)
TWIN_PART_FILTERS(2)
TWIN_PART_FILTERS(3)
static const dds_querycondition_filter_fn state_filter[MAX_WORKERS] = {part_0_state, part_1_state, part_2_state,
                                                                       part_3_state};
static const dds_querycondition_filter_fn cmd_filter[MAX_WORKERS] = {part_0_cmd, part_1_cmd, part_2_cmd, part_3_cmd};

#define PROG "tiltwin-twin"

static void usage(FILE *f)
{
  fprintf(f,
          "usage: tiltwin-twin [--chassis FILE] [--horizon S] [--points N] [--fixed-step]\n"
          "                    [--predict-every S] [--threads N] [--evict-after S]\n"
          "                    [--shard K/N] [--standby] [--warmup S] [--no-write-batch]\n"
          "                    [--tyres-slide [--tyre-damping NS_PER_M]]\n"
          "                    [--duration S] [--stats-every S] [--http [ADDR:]PORT] %s\n"
          "       tiltwin-twin --help | --version\n"
          "Estimates contacts, tilt axis, margins and the tilt prediction of every vehicle\n"
          "publishing ChassisState, and publishes TwinEstimate. Counters go to stderr as JSON.\n"
          "--threads N: N worker threads (1..%d, default 1), vehicles split by id (/ shards) modulo N.\n"
          "--evict-after S: forget a vehicle with no sample or command for S s (default 60).\n"
          "--http [ADDR:]PORT: serve /metrics (Prometheus) there; off by default, ADDR 127.0.0.1\n"
          "  unless given (* for all), port 0: any free one.\n"
          "--shard K/N: serve the vehicles with vehicle_id %% %u %% N == K (default: all).\n"
          "--standby: the shard's hot standby (lower ownership strength; its estimates take over\n"
          "  when the primary's writer loses liveliness: dead or stopped, or the worker thread\n"
          "  serving them hung, for 0.2 s).\n"
          "--warmup S: for S s after the start, compute but publish nothing (default 0).\n"
          "--no-write-batch: send each estimate at once, not the estimates of each batch taken\n"
          "  together (Internal/WriteBatch, flushed after the batch; default): for comparisons.\n"
          "--tyres-slide: the machines' tyres make no lateral force from slip (the source paper's\n"
          "  ADAMS tyres: a sideways slide is no tilting momentum, the articulation turns no path,\n"
          "  and the prediction is the machine as a free body on its tyres).\n"
          "--tyre-damping NS_PER_M: each tyre's vertical damping in that prediction (N s/m; default\n"
          "  the chassis file's; the paper's ADAMS tyre has 0).\n",
          tw_dds_usage(), MAX_WORKERS, TW_SHARD_BUCKETS);
}

enum { OPT_CHASSIS = 'c', OPT_HORIZON = 'H', OPT_POINTS = 'p', OPT_FIXED_STEP = 'f', OPT_PREDICT_EVERY = 'e',
       OPT_DURATION = 'd', OPT_STATS_EVERY = 's', OPT_THREADS = 't', OPT_EVICT_AFTER = 'E', OPT_HTTP = 'P',
       OPT_SHARD = 'S', OPT_STANDBY = 'b', OPT_WARMUP = 'w', OPT_NO_WRITE_BATCH = 'n', OPT_TYRES_SLIDE = 'y',
       OPT_TYRE_DAMPING = 'D' };

static const struct option long_options[] = {
  {"chassis", required_argument, NULL, OPT_CHASSIS},
  {"horizon", required_argument, NULL, OPT_HORIZON},
  {"points", required_argument, NULL, OPT_POINTS},
  {"fixed-step", no_argument, NULL, OPT_FIXED_STEP},
  {"predict-every", required_argument, NULL, OPT_PREDICT_EVERY},
  {"duration", required_argument, NULL, OPT_DURATION},
  {"stats-every", required_argument, NULL, OPT_STATS_EVERY},
  {"threads", required_argument, NULL, OPT_THREADS},
  {"evict-after", required_argument, NULL, OPT_EVICT_AFTER},
  {"http", required_argument, NULL, OPT_HTTP},
  {"shard", required_argument, NULL, OPT_SHARD},
  {"standby", no_argument, NULL, OPT_STANDBY},
  {"warmup", required_argument, NULL, OPT_WARMUP},
  {"no-write-batch", no_argument, NULL, OPT_NO_WRITE_BATCH},
  {"tyres-slide", no_argument, NULL, OPT_TYRES_SLIDE},
  {"tyre-damping", required_argument, NULL, OPT_TYRE_DAMPING},
  TWB_CLI_LONG_OPTIONS,
  TW_DDS_LONG_OPTIONS,
  {NULL, 0, NULL, 0}};

/* A whole-number option's value into *out; 0, or -1 (reported). */
static int parse_int(const char *opt, long long lo, long long hi, int *out)
{
  long long v;
  if (twb_cli_whole(PROG, opt, optarg, lo, hi, &v) != 0)
    return -1;
  *out = (int)v;
  return 0;
}

/* --shard's value into *out; 0, or -1 (reported). */
static int parse_shard(tw_shard *out)
{
  char err[160];
  if (tw_shard_parse(optarg, out, err, sizeof err) == 0)
    return 0;
  fprintf(stderr, PROG ": %s\n", err);
  return -1;
}

/* twb_cli_option_fn: the option getopt_long returned as c; 0, or -1 (reported). */
static int apply_option(void *user, int c)
{
  options *o = user;
  switch (c) {
  case OPT_CHASSIS: o->chassis = optarg; return 0;
  case OPT_HTTP: o->http = optarg; return 0;
  case OPT_FIXED_STEP: o->cfg.method = TWM_TILT_FIXED; return 0;
  case OPT_HORIZON: return twb_cli_number(PROG, "--horizon", optarg, 0.01, 60.0, &o->cfg.horizon);
  case OPT_POINTS: return parse_int("--points", 2, tiltwin_MAX_PRED, &o->cfg.nout);
  case OPT_PREDICT_EVERY: return twb_cli_number(PROG, "--predict-every", optarg, 0.0, 60.0, &o->cfg.predict_every);
  case OPT_DURATION: return twb_cli_number(PROG, "--duration", optarg, 0.0, 1e9, &o->duration);
  case OPT_STATS_EVERY: return twb_cli_number(PROG, "--stats-every", optarg, 0.0, 1e9, &o->stats_every);
  case OPT_THREADS: return parse_int("--threads", 1, MAX_WORKERS, &o->threads);
  case OPT_EVICT_AFTER: return twb_cli_number(PROG, "--evict-after", optarg, 1.0, 1e6, &o->cfg.evict_after);
  case OPT_SHARD: return parse_shard(&o->fleet.shard);
  case OPT_STANDBY: o->fleet.standby = true; return 0;
  case OPT_NO_WRITE_BATCH: o->dds.write_batch = false; return 0;
  case OPT_TYRES_SLIDE: o->cfg.tyres_slide = 1; return 0;
  case OPT_TYRE_DAMPING: return twb_cli_number(PROG, "--tyre-damping", optarg, 0.0, 1e7, &o->cfg.tyre_damping);
  case OPT_WARMUP: return twb_cli_number(PROG, "--warmup", optarg, 0.0, 60.0, &o->fleet.warmup);
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
}

/* Returns 0 to run, 1 when --help or --version was answered, TWB_CLI_BAD
 * on a bad argument. */
static int parse_args(options *o, int argc, char **argv)
{
  tw_dds_opts_default(&o->dds);
  /* Each worker flushes its estimates after every batch it takes: under load
   * they leave in a few large messages instead of a sendmsg each (bench/system:
   * 23 instead of 29 us of CPU per sample at 1000 vehicles), and a batch of one
   * leaves at once. */
  o->dds.write_batch = true;
  o->chassis = NULL; /* the installation's chassis/ecolog570d.json (twb_data) */
  o->cfg = twt_default_config();
  o->cfg.log = stderr;
  o->duration = 0.0;
  o->stats_every = 0.0;
  o->threads = 1;
  o->http = NULL;
  o->fleet = twf_default_config();
  return twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, o, NULL);
}

static void handle_commands(worker *w)
{
  tiltwin_ActuatorCommand cmd;
  void *buf[1] = {&cmd};
  dds_sample_info_t info;
  while (dds_take(w->cmd_cond, buf, &info, 1, 1) > 0)
    if (info.valid_data && tw_shard_serves(&w->t->shard, cmd.vehicle_id) &&
        twt_engine_command(w->engine, &cmd) != 0)
      fprintf(stderr, "tiltwin-twin: out of memory recording a command\n");
}

static int64_t mono_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* One state taken at monotonic taken_ns: its estimate written, the latency counted. */
static void publish(worker *w, const tiltwin_ChassisState *s, int64_t taken_ns)
{
  int rc = twt_engine_process(w->engine, s, &w->est, NULL);
  if (rc != 0)
    return; /* rejected or unusable: counted by the engine */
  if (!twf_gate_pass(&w->gate, &w->est))
    return; /* warming up (the history grows, readers still have the standby), or a standby's new vehicle */
  dds_return_t r = dds_write_ts(w->wr, &w->est, s->t_ns);
  if (r == DDS_RETCODE_OK) {
    int64_t now = mono_ns();
    twh_hist_observe(&w->latency, (double)(now - taken_ns) * 1e-9);
    twf_alive_wrote(&w->alive, now);
  } else {
    if (w->write_failures++ == 0)
      fprintf(stderr, "tiltwin-twin: writing TwinEstimate failed: %s (counted from now on)\n", dds_strretcode(r));
  }
}

/* The vehicle's state instance is gone. Disposed (its run ended): the twin
 * disposes its estimate instance too, so readers see it leave rather than a
 * silent twin. Without writers (the plant died): the estimates just stop. */
static void vehicle_left(worker *w, uint32_t vehicle_id, dds_instance_state_t st)
{
  tiltwin_TwinEstimate key;
  twt_engine_forget(w->engine, vehicle_id);
  if (st != DDS_IST_NOT_ALIVE_DISPOSED)
    return;
  memset(&key, 0, sizeof key);
  key.vehicle_id = vehicle_id;
  dds_return_t rc = dds_dispose(w->wr, &key);
  if (rc != DDS_RETCODE_OK && rc != DDS_RETCODE_PRECONDITION_NOT_MET)
    fprintf(stderr, "tiltwin-twin: disposing the estimate of vehicle %u: %s\n", vehicle_id, dds_strretcode(rc));
}

/* twt_evicted_fn: a vehicle silent for --evict-after; the writer lets its
 * estimate instance go, so a spray of vehicle ids cannot grow its history. */
static void estimate_evicted(void *user, uint32_t vehicle_id)
{
  worker *w = user;
  tiltwin_TwinEstimate key;
  memset(&key, 0, sizeof key);
  key.vehicle_id = vehicle_id;
  dds_return_t rc = dds_unregister_instance(w->wr, &key);
  if (rc != DDS_RETCODE_OK && rc != DDS_RETCODE_PRECONDITION_NOT_MET && rc != DDS_RETCODE_BAD_PARAMETER)
    fprintf(stderr, "tiltwin-twin: releasing the estimate of vehicle %u: %s\n", vehicle_id, dds_strretcode(rc));
}

/* Takes one batch of what is waiting for this worker (one at a time, so
 * that commands are seen between batches under overload too); the reader
 * keeps the latest sample per vehicle, so under overload the twin works on
 * the newest state of each. */
static void handle_states(worker *w)
{
  void *ptrs[BATCH];
  dds_return_t n;
  for (int i = 0; i < BATCH; i++)
    ptrs[i] = &w->states[i];
  if ((n = dds_take(w->state_cond, ptrs, w->infos, BATCH, BATCH)) > 0) {
    int64_t taken = mono_ns();
    twh_hist_observe(&w->per_take, n);
    for (int i = 0; i < n; i++) {
      if (w->infos[i].valid_data)
        publish(w, &w->states[i], taken);
      /* the last sample may come already marked disposed (keep-last 1) */
      if (w->infos[i].instance_state != DDS_IST_ALIVE)
        vehicle_left(w, w->states[i].vehicle_id, w->infos[i].instance_state);
    }
    /* With Internal/WriteBatch in the configuration, the batch's estimates
     * leave in a few large messages here (far fewer syscalls under load);
     * without it, writes went out at once and this does nothing. */
    dds_write_flush(w->wr);
  }
}

/* The worker's conditions: every sample of the readers with one worker, the
 * samples of its vehicles (a query condition) with several. */
static dds_entity_t part_condition(const twin *t, dds_entity_t rd, const dds_querycondition_filter_fn *filter, int k)
{
  if (t->nworkers == 1)
    return dds_create_readcondition(rd, DDS_ANY_STATE);
  return dds_create_querycondition(rd, DDS_ANY_STATE, filter[k]);
}

/* Worker w's writer, conditions and waitset. 0, or -1 (reported). */
static int worker_setup(twin *t, worker *w, const twf_config *fleet)
{
  if ((w->wr = twf_estimate_writer_create(t->pp, fleet, w->index, stderr)) < 0) {
    fprintf(stderr, "tiltwin-twin: cannot create worker %d's TwinEstimate writer: %s\n", w->index,
            dds_strretcode(w->wr)); /* e.g. Not Allowed By Security */
    return -1;
  }
  twf_alive_init(&w->alive, w->wr, mono_ns());
  w->state_cond = part_condition(t, t->state_rd, state_filter, w->index);
  w->cmd_cond = part_condition(t, t->cmd_rd, cmd_filter, w->index);
  w->ws = dds_create_waitset(t->pp);
  if (w->state_cond < 0 || w->cmd_cond < 0 || w->ws < 0 || dds_waitset_attach(w->ws, w->state_cond, 0) < 0 ||
      dds_waitset_attach(w->ws, t->guard, 1) < 0) {
    fprintf(stderr, "tiltwin-twin: cannot set up worker %d's conditions and waitset\n", w->index);
    return -1;
  }
  return 0;
}

static int setup_dds(twin *t, const options *o)
{
  char err[256];
  if ((t->pp = tw_dds_participant_create(&o->dds, err, sizeof err)) < 0) {
    fprintf(stderr, "tiltwin-twin: %s\n", err);
    return t->pp == DDS_RETCODE_BAD_PARAMETER ? -2 : -1; /* -2: a bad setting, exit 2 */
  }
  t->state_rd = twf_state_reader_create(t->pp, &o->fleet);
  t->cmd_rd = tw_endpoint_create(t->pp, TW_TOPIC_COMMAND, TW_ROLE_READER, 0, NULL);
  t->guard = dds_create_guardcondition(t->pp);
  if (t->state_rd < 0 || t->cmd_rd < 0 || t->guard < 0) {
    fprintf(stderr, "tiltwin-twin: cannot create DDS readers: %s\n", /* e.g. Not Allowed By Security */
            dds_strretcode(t->state_rd < 0 ? t->state_rd : t->cmd_rd < 0 ? t->cmd_rd : t->guard));
    return -1;
  }
  if (twf_watch_create(t->pp, &o->fleet, stderr, &t->watch) != 0) {
    fprintf(stderr, "tiltwin-twin: cannot watch the other twins (DCPSPublication)\n");
    return -1;
  }
  for (int k = 0; k < t->nworkers; k++)
    if (worker_setup(t, t->w[k], &o->fleet) != 0)
      return -1;
  stop_guard = t->guard;
  return 0;
}

/* Copies the engine's counters where the main thread reads them (the lock
 * is held only for the copy, so a busy worker never starves the reader). */
static void snapshot_counters(worker *w)
{
  twt_counters c;
  uint64_t skipped;
  size_t active = twt_engine_active(w->engine);
  twt_engine_counters(w->engine, &c, &skipped);
  pthread_mutex_lock(&w->lock);
  w->snap = c;
  w->snap_skipped = skipped;
  w->snap_active = active;
  w->snap_latency = w->latency;
  w->snap_per_take = w->per_take;
  w->snap_write_failures = w->write_failures;
  w->snap_warming = !twf_gate_open(&w->gate);
  pthread_mutex_unlock(&w->lock);
}

/* Names the calling worker's thread "tw-workerK" (seen in /proc/PID/task/TID/comm). */
static void name_thread(const worker *w)
{
  char name[16]; /* the kernel's limit, with the NUL */
  int rc;
  snprintf(name, sizeof name, "tw-worker%d", w->index);
  if ((rc = pthread_setname_np(pthread_self(), name)) != 0)
    fprintf(stderr, "tiltwin-twin: cannot name worker thread %d: %s\n", w->index, strerror(rc));
}

static void *worker_run(void *arg)
{
  worker *w = arg;
  name_thread(w);
  while (!atomic_load(&stop_flag)) {
    /* round at least every TWF_ALIVE_EVERY_NS: an idle worker asserts its writer's liveliness */
    (void)dds_waitset_wait(w->ws, NULL, 0, TWF_ALIVE_EVERY_NS);
    int64_t now = mono_ns();
    atomic_store(&w->loop_ns, now);
    twf_gate_tick(&w->gate, now, stderr, w->index);
    twf_alive_tick(&w->alive, now, stderr, w->index);
    /* the receive time of what is taken next, and the silent vehicles forgotten */
    (void)twt_engine_evict(w->engine, mono_ns(), estimate_evicted, w);
    handle_commands(w);
    handle_states(w);
    snapshot_counters(w);
  }
  return NULL;
}

/* The sum of the workers' latest snapshots, as one JSON line on stderr. */
static void print_counters(twin *t)
{
  twt_counters sum;
  uint64_t skipped = 0;
  size_t active = 0;
  memset(&sum, 0, sizeof sum);
  for (int k = 0; k < t->nworkers; k++) {
    worker *w = t->w[k];
    pthread_mutex_lock(&w->lock);
    twt_counters_add(&sum, &w->snap);
    skipped += w->snap_skipped;
    active += w->snap_active;
    pthread_mutex_unlock(&w->lock);
  }
  twt_counters_print(&sum, skipped, active, 1, stderr);
}

/* Whether worker w's loop last came round (its monotonic time into *last)
 * longer than the estimate lease before now: its writer has lost liveliness
 * and readers have its vehicles from the standby. Any thread. */
static bool loop_late(worker *w, int64_t now, int64_t *last)
{
  *last = atomic_load(&w->loop_ns);
  return now - *last > TW_QOS_ESTIMATE_LEASE_NS;
}

/* twt_gather_fn: the workers' snapshots added up, for /metrics (an HTTP thread). */
static void gather(void *ud, twt_http_view *v)
{
  twin *t = ud;
  int64_t now = mono_ns();
  twt_latency_init(&v->latency);
  twt_per_take_init(&v->per_take);
  v->workers = t->nworkers;
  for (int k = 0; k < t->nworkers; k++) {
    worker *w = t->w[k];
    int64_t last;
    v->workers_hung += loop_late(w, now, &last);
    pthread_mutex_lock(&w->lock);
    twt_counters_add(&v->c, &w->snap);
    v->skipped += w->snap_skipped;
    v->active += w->snap_active;
    v->write_failures += w->snap_write_failures;
    v->workers_warming += w->snap_warming;
    twh_hist_add(&v->latency, &w->snap_latency);
    twh_hist_add(&v->per_take, &w->snap_per_take);
    pthread_mutex_unlock(&w->lock);
  }
  v->shard = t->shard;
  v->standby = t->standby;
  pthread_mutex_lock(&t->watch_lock);
  v->conflicting = t->watch_view.conflicting;
  v->conflicts = t->watch_view.conflicts;
  v->without_primary = t->watch_view.without_primary;
  pthread_mutex_unlock(&t->watch_lock);
}

/* --http: serves /metrics on c's address (the workers exist). 0, or -1 (reported). */
static int http_setup(twin *t, const twh_config *c)
{
  char err[512], url[64];
  if (twt_http_start(c, gather, t, &t->http, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-twin: %s\n", err);
    return -1;
  }
  twh_server_url(twt_http_server(t->http), url, sizeof url);
  fprintf(stderr, "tiltwin-twin: metrics %s/metrics\n", url);
  return 0;
}

/* The main thread's look at worker w at monotonic now: false when its loop
 * is late (loop_late); said on stderr once when seen, once when it runs
 * again. */
static bool worker_runs(worker *w, int64_t now)
{
  int64_t last;
  bool hung = loop_late(w, now, &last);
  if (hung && !w->hung) {
    w->hung_last_ns = last;
    fprintf(stderr, "tiltwin-twin: worker %d has not run for %.3f s (hung)\n", w->index, (double)(now - last) * 1e-9);
  } else if (!hung && w->hung) {
    fprintf(stderr, "tiltwin-twin: worker %d runs again (hung for %.3f s)\n", w->index,
            (double)(last - w->hung_last_ns) * 1e-9);
  }
  w->hung = hung;
  return !hung;
}

/* True while every worker ran its loop within the estimate lease: what
 * systemd's watchdog is fed on. A look that comes over half a lease after
 * the last one (the main thread itself was stopped or starved, so the
 * workers' times say nothing yet) keeps the last verdict. */
static bool workers_run(twin *t, int64_t now)
{
  bool all = true;
  int64_t gap = now - t->checked_ns;
  t->checked_ns = now;
  if (gap > TW_QOS_ESTIMATE_LEASE_NS / 2)
    return t->all_alive;
  for (int k = 0; k < t->nworkers; k++)
    all = worker_runs(t->w[k], now) && all;
  t->all_alive = all;
  return all;
}

/* Takes what discovery learnt of the other twins; their view for /metrics. */
static void watch_fleet(twin *t, int64_t settle_ns)
{
  twf_watch_view v;
  twf_watch_poll(t->watch, mono_ns(), settle_ns);
  twf_watch_view_get(t->watch, &v);
  pthread_mutex_lock(&t->watch_lock);
  t->watch_view = v;
  pthread_mutex_unlock(&t->watch_lock);
}

/* Starts the workers, prints the counters every stats_every s, stops them
 * at a signal or after the duration. Returns 0, or -1 when a thread could
 * not be started. */
static int run(twin *t, const options *o)
{
  dds_time_t start = dds_time(), next_stats = start + (dds_duration_t)(o->stats_every * 1e9);
  dds_time_t end = o->duration > 0 ? start + (dds_duration_t)(o->duration * 1e9) : DDS_NEVER;
  int64_t settle = mono_ns() + 2 * TW_QOS_LIVELINESS_LEASE_NS; /* the others have been discovered */
  twb_service svc;
  int rc = 0;
  t->checked_ns = mono_ns();
  t->all_alive = true;
  for (int k = 0; k < t->nworkers && rc == 0; k++) {
    twf_gate_init(&t->w[k]->gate, &o->fleet, mono_ns());
    atomic_store(&t->w[k]->loop_ns, mono_ns());
    if ((rc = pthread_create(&t->w[k]->thread, NULL, worker_run, t->w[k])) != 0)
      fprintf(stderr, "tiltwin-twin: cannot start worker thread %d: %s\n", k, strerror(rc));
    t->w[k]->started = rc == 0;
  }
  twb_service_init(&svc);
  if (rc == 0 && twb_service_ready(&svc) != 0)
    fprintf(stderr, "tiltwin-twin: systemd's notification socket refused READY=1\n");
  while (rc == 0 && !atomic_load(&stop_flag) && dds_time() < end) {
    dds_sleepfor(DDS_MSECS(20));
    watch_fleet(t, settle);
    if (workers_run(t, mono_ns()))
      twb_service_alive(&svc); /* not while a worker hangs: systemd restarts the twin */
    if (o->stats_every > 0 && dds_time() >= next_stats) {
      print_counters(t);
      next_stats += (dds_duration_t)(o->stats_every * 1e9);
    }
  }
  twb_service_stopping(&svc);
  atomic_store(&stop_flag, 1);
  (void)dds_set_guardcondition(t->guard, true);
  for (int k = 0; k < t->nworkers; k++) {
    if (t->w[k]->started)
      pthread_join(t->w[k]->thread, NULL);
    snapshot_counters(t->w[k]); /* the final counters (the thread is gone) */
    twf_gate_print(&t->w[k]->gate, k, stderr);
    if (t->w[k]->alive.failures > 0)
      fprintf(stderr, "tiltwin-twin: worker %d: %llu liveliness assertions failed\n", k,
              (unsigned long long)t->w[k]->alive.failures);
  }
  return rc == 0 ? 0 : -1;
}

static void workers_destroy(twin *t)
{
  for (int k = 0; k < t->nworkers; k++) {
    twt_engine_destroy(t->w[k]->engine);
    pthread_mutex_destroy(&t->w[k]->lock);
    free(t->w[k]);
  }
  t->nworkers = 0;
}

/* One engine and buffers per worker. Returns 0, or -1 (reported). */
static int workers_create(twin *t, const options *o, const twm_chassis *chassis)
{
  nparts = (uint32_t)o->threads;
  nshards = o->fleet.shard.count > 0 ? o->fleet.shard.count : 1;
  t->shard = o->fleet.shard;
  t->standby = o->fleet.standby;
  for (int k = 0; k < o->threads; k++) {
    worker *w = calloc(1, sizeof *w);
    int rc = w == NULL ? TWB_ENOMEM : twt_engine_create(chassis, &o->cfg, &w->engine);
    if (rc != 0) {
      free(w);
      fprintf(stderr, "tiltwin-twin: cannot create the model engine: %s\n", twb_strerror(rc));
      return -1;
    }
    pthread_mutex_init(&w->lock, NULL);
    w->t = t;
    w->index = k;
    tw_traj_attach(&w->est, &w->traj);
    twt_latency_init(&w->latency);
    w->snap_latency = w->latency;
    twt_per_take_init(&w->per_take);
    w->snap_per_take = w->per_take;
    atomic_store(&w->loop_ns, mono_ns()); /* not late before it starts (/metrics may ask) */
    t->w[t->nworkers++] = w;
  }
  return 0;
}

int main(int argc, char **argv)
{
  options o;
  twm_chassis chassis;
  char err[TWB_DATA_PATH_MAX + 256], default_chassis[TWB_DATA_PATH_MAX];
  int rc, status = 1;
  static twin t;
  struct sigaction sa;
  twh_config http = twh_default_config();
  if ((rc = parse_args(&o, argc, argv)) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if (o.http != NULL && twh_parse_addr(o.http, &http, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-twin: --http %s\n", err);
    return TWB_CLI_BAD;
  }
  if (o.chassis == NULL && twb_data_find("chassis/ecolog570d.json", default_chassis, sizeof default_chassis, err,
                                          sizeof err) == 0)
    o.chassis = default_chassis;
  if (o.chassis == NULL || twm_chassis_load(o.chassis, &chassis, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-twin: %s\n", err);
    return 2;
  }
  pthread_mutex_init(&t.watch_lock, NULL);
  t.watch_view.without_primary = -1; /* unknown until the watch has settled */
  if (workers_create(&t, &o, &chassis) != 0)
    goto free_workers;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if ((rc = setup_dds(&t, &o)) != 0) {
    status = rc == -2 ? 2 : 1;
    goto delete_dds;
  }
  if (o.http != NULL && http_setup(&t, &http) != 0)
    goto delete_dds;
  status = run(&t, &o) == 0 ? 0 : 1;
delete_dds:
  twt_http_stop(t.http);
  stop_guard = 0;
  print_counters(&t);
  twf_watch_destroy(t.watch);
  dds_delete(DDS_CYCLONEDDS_HANDLE);
free_workers:
  workers_destroy(&t);
  pthread_mutex_destroy(&t.watch_lock);
  return status;
}
