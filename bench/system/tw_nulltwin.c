/* tw_nulltwin: tiltwin-twin's DDS path without its engine (issue 17), to
 * measure what DDS and the loop cost per sample directly instead of by
 * subtraction. It is one worker of the twin (twin/main.c) as far as DDS
 * goes: the participant of tw_dds, the twin's ChassisState reader
 * (twf_state_reader_create) and ActuatorCommand reader, a waitset on the
 * states' read condition woken at least every TWF_ALIVE_EVERY_NS, a dds_take of up
 * to BATCH states, then of the waiting commands, per round, each state
 * answered with dds_write_ts, the batch's estimates flushed
 * (dds_write_flush: one message with Internal/WriteBatch), the primary's
 * TwinEstimate writer (twf_estimate_writer_create, its MANUAL_BY_TOPIC
 * liveliness kept by twf_alive), the estimate of a disposed vehicle
 * disposed. In place of the engine every state taken gets an estimate
 * carrying its vehicle, seq and time, a unit tilt axis and a flat
 * trajectory of as many points as the twin publishes (the same serialized
 * size); commands are taken and dropped. What the twin does besides
 * (validation, eviction, the warm-up gate, the latency histogram, the
 * fleet watch, the counter snapshot under a mutex, the main thread beside
 * the worker: here the one thread is the worker) is not
 * here (the largest, validation, is 0.2-1.2 us per sample, wall clock, in the twin's
 * own counters, bench/system/README.md). Counters go to stderr as the twin's
 * (twt_counters_print: samples, estimates, skipped; the stage times 0), so
 * bench_system.sh and tw_benchreport read both alike.
 * Exit 0, 1 (DDS failure) or 2 (bad argument). */
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "tw_dds.h"
#include "tw_qos.h"
#include "twb_cli.h"
#include "twb_error.h"
#include "twf_fleet.h"
#include "tw_traj.h"
#include "twt_engine.h"

#define PROG "tw_nulltwin"
#define BATCH 256 /* samples per dds_take: tiltwin-twin's */

typedef struct options {
  tw_dds_opts dds;
  int points;         /* trajectory points per estimate (the twin's --points) */
  double horizon;     /* s, the trajectory's span (the twin's --horizon) */
  double duration;    /* s of wall time, 0: until signalled */
  double stats_every; /* s between counter lines on stderr, 0: only at exit */
} options;

/* What it remembers of one vehicle: enough to count the skipped samples
 * as the engine does (gaps in seq) and number its estimates. */
typedef struct vehicle {
  uint32_t id;
  bool used;
  uint64_t last_seq; /* seq of the last state answered, 0: none (new, or left) */
  uint64_t est_seq;  /* estimates made for it: the seq of the last one */
} vehicle;

typedef struct nulltwin {
  dds_entity_t pp, state_rd, cmd_rd, wr, ws, state_cond, cmd_cond, guard;
  twf_alive alive;
  vehicle *tab; /* open addressing, capacity a power of two */
  size_t cap, count;
  twt_counters c; /* samples taken, estimates written, vehicles; the stage times stay 0 */
  uint64_t skipped, write_failures;
  size_t active;
  tiltwin_ChassisState states[BATCH];
  dds_sample_info_t infos[BATCH];
  tiltwin_TwinEstimate est;
  tw_traj_store traj;
} nulltwin;

static atomic_int stop_flag;
static dds_entity_t stop_guard; /* the guard condition the signal handler triggers */

static void on_signal(int sig)
{
  (void)sig;
  atomic_store(&stop_flag, 1);
  if (stop_guard > 0)
    (void)dds_set_guardcondition(stop_guard, true);
}

static void usage(FILE *f)
{
  fprintf(f,
          "usage: tw_nulltwin [--points N] [--horizon S] [--duration S] [--stats-every S] [--no-write-batch] %s\n"
          "       tw_nulltwin --help | --version\n"
          "tiltwin-twin's DDS path without the model: answers every ChassisState taken with a\n"
          "TwinEstimate of its vehicle, seq and time (N trajectory points over S s, default 31\n"
          "over 3 s as the twin). Counters go to stderr as JSON, as the twin's.\n",
          tw_dds_usage());
}

enum { OPT_POINTS = 'p', OPT_HORIZON = 'H', OPT_DURATION = 'd', OPT_STATS_EVERY = 's', OPT_NO_WRITE_BATCH = 'n' };

static const struct option long_options[] = {
  {"points", required_argument, NULL, OPT_POINTS},
  {"horizon", required_argument, NULL, OPT_HORIZON},
  {"duration", required_argument, NULL, OPT_DURATION},
  {"stats-every", required_argument, NULL, OPT_STATS_EVERY},
  {"no-write-batch", no_argument, NULL, OPT_NO_WRITE_BATCH},
  TWB_CLI_LONG_OPTIONS,
  TW_DDS_LONG_OPTIONS,
  {NULL, 0, NULL, 0}};

/* twb_cli_option_fn: the option getopt_long returned as c; 0, or -1 (reported). */
static int apply_option(void *user, int c)
{
  options *o = user;
  long long v;
  switch (c) {
  case OPT_POINTS:
    if (twb_cli_whole(PROG, "--points", optarg, 2, tiltwin_MAX_PRED, &v) != 0)
      return -1;
    o->points = (int)v;
    return 0;
  case OPT_HORIZON: return twb_cli_number(PROG, "--horizon", optarg, 0.01, 60.0, &o->horizon);
  case OPT_DURATION: return twb_cli_number(PROG, "--duration", optarg, 0.0, 1e9, &o->duration);
  case OPT_STATS_EVERY: return twb_cli_number(PROG, "--stats-every", optarg, 0.0, 1e9, &o->stats_every);
  case OPT_NO_WRITE_BATCH: o->dds.write_batch = false; return 0;
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
}

/* Returns 0 to run, 1 when --help or --version was answered, TWB_CLI_BAD
 * on a bad argument (reported). */
static int parse_args(options *o, int argc, char **argv)
{
  twt_config twin = twt_default_config(); /* the twin's trajectory, for the same estimate size */
  tw_dds_opts_default(&o->dds);
  o->dds.write_batch = true; /* as the twin: flushed after every batch taken */
  o->points = twin.nout;
  o->horizon = twin.horizon;
  o->duration = 0.0;
  o->stats_every = 0.0;
  return twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, o, NULL);
}

static int64_t mono_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* ------------------------------------------------------------ vehicles */

static size_t slot_of(uint32_t id, size_t cap)
{
  return (size_t)((id * 2654435761u) & (uint32_t)(cap - 1));
}

static vehicle *slot_for(vehicle *tab, size_t cap, uint32_t id)
{
  size_t i = slot_of(id, cap);
  while (tab[i].used && tab[i].id != id)
    i = (i + 1) & (cap - 1);
  return &tab[i];
}

/* Doubles the table (at least 64 slots). TWB_OK or TWB_ENOMEM. */
static int table_grow(nulltwin *n)
{
  size_t ncap = n->cap ? 2 * n->cap : 64;
  vehicle *nt = calloc(ncap, sizeof *nt);
  if (nt == NULL)
    return TWB_ENOMEM;
  for (size_t i = 0; i < n->cap; i++)
    if (n->tab[i].used)
      *slot_for(nt, ncap, n->tab[i].id) = n->tab[i];
  free(n->tab);
  n->tab = nt;
  n->cap = ncap;
  return TWB_OK;
}

/* The vehicle's record, made when new (vehicles are never removed: one
 * that left only starts over); NULL when out of memory. */
static vehicle *vehicle_get(nulltwin *n, uint32_t id)
{
  vehicle *v;
  if (n->cap > 0 && (v = slot_for(n->tab, n->cap, id))->used)
    return v;
  if (2 * (n->count + 1) > n->cap && table_grow(n) != TWB_OK)
    return NULL;
  v = slot_for(n->tab, n->cap, id);
  *v = (vehicle){.id = id, .used = true};
  n->count++;
  n->c.vehicles++;
  return v;
}

/* A state of v with sequence number seq is answered: a gap since its last
 * one counts as skipped, as in the engine (overwritten in the reader's
 * keep-last cache while the loop was busy, or lost on the way). */
static void vehicle_note(nulltwin *n, vehicle *v, uint64_t seq)
{
  if (v->last_seq == 0)
    n->active++;
  else if (seq > v->last_seq + 1)
    n->skipped += seq - v->last_seq - 1;
  v->last_seq = seq;
}

/* ------------------------------------------------------------ the loop */

/* The estimate of state s (taken at monotonic taken_ns) for vehicle v: the
 * fields that tie it to its state; the axis, horizon and trajectory times
 * set once (estimate_init), everything else 0. */
static void answer(nulltwin *n, vehicle *v, const tiltwin_ChassisState *s, int64_t taken_ns)
{
  n->est.vehicle_id = s->vehicle_id;
  n->est.seq = ++v->est_seq;
  n->est.state_seq = s->seq;
  n->est.t_ns = s->t_ns;
  n->est.compute_ns = mono_ns() - taken_ns;
}

static void publish(nulltwin *n, const tiltwin_ChassisState *s, int64_t taken_ns)
{
  vehicle *v = vehicle_get(n, s->vehicle_id);
  dds_return_t rc;
  n->c.samples++;
  if (v == NULL) {
    fprintf(stderr, PROG ": out of memory recording vehicle %u\n", s->vehicle_id);
    return;
  }
  vehicle_note(n, v, s->seq);
  answer(n, v, s, taken_ns);
  if ((rc = dds_write_ts(n->wr, &n->est, s->t_ns)) == DDS_RETCODE_OK) {
    n->c.estimates++; /* written (the twin counts those its engine made) */
    twf_alive_wrote(&n->alive, mono_ns());
  } else if (n->write_failures++ == 0) {
    fprintf(stderr, PROG ": writing TwinEstimate failed: %s (counted from now on)\n", dds_strretcode(rc));
  }
}

/* The vehicle's state instance is gone: it starts over when it comes back;
 * disposed (its run ended), its estimate is disposed too, as the twin does. */
static void vehicle_left(nulltwin *n, uint32_t vehicle_id, dds_instance_state_t st)
{
  tiltwin_TwinEstimate key;
  vehicle *v = n->cap > 0 ? slot_for(n->tab, n->cap, vehicle_id) : NULL;
  dds_return_t rc;
  if (v != NULL && v->used && v->last_seq != 0) {
    v->last_seq = 0;
    n->active--;
  }
  if (st != DDS_IST_NOT_ALIVE_DISPOSED)
    return;
  memset(&key, 0, sizeof key);
  key.vehicle_id = vehicle_id;
  rc = dds_dispose(n->wr, &key);
  if (rc != DDS_RETCODE_OK && rc != DDS_RETCODE_PRECONDITION_NOT_MET)
    fprintf(stderr, PROG ": disposing the estimate of vehicle %u: %s\n", vehicle_id, dds_strretcode(rc));
}

/* One batch of the waiting states answered and flushed (twin/main.c
 * handle_states), then the waiting commands taken (dropped: no engine). */
static void handle_round(nulltwin *n)
{
  void *ptrs[BATCH];
  tiltwin_ActuatorCommand cmd;
  void *cbuf[1] = {&cmd};
  dds_sample_info_t cinfo;
  dds_return_t k;
  for (int i = 0; i < BATCH; i++)
    ptrs[i] = &n->states[i];
  if ((k = dds_take(n->state_cond, ptrs, n->infos, BATCH, BATCH)) > 0) {
    int64_t taken = mono_ns();
    for (int i = 0; i < k; i++) {
      if (n->infos[i].valid_data)
        publish(n, &n->states[i], taken);
      if (n->infos[i].instance_state != DDS_IST_ALIVE)
        vehicle_left(n, n->states[i].vehicle_id, n->infos[i].instance_state);
    }
    dds_write_flush(n->wr);
  }
  while (dds_take(n->cmd_cond, cbuf, &cinfo, 1, 1) > 0)
    ;
}

static void print_counters(const nulltwin *n)
{
  twt_counters_print(&n->c, n->skipped, n->active, 1, stderr);
}

/* Answers until signalled or the duration is over; counters every stats_every s. */
static void run(nulltwin *n, const options *o)
{
  int64_t start = mono_ns(), next_stats = start + (int64_t)(o->stats_every * 1e9);
  int64_t end = o->duration > 0 ? start + (int64_t)(o->duration * 1e9) : INT64_MAX;
  twf_alive_init(&n->alive, n->wr, start);
  while (!atomic_load(&stop_flag)) {
    (void)dds_waitset_wait(n->ws, NULL, 0, TWF_ALIVE_EVERY_NS);
    int64_t now = mono_ns();
    if (now >= end)
      break;
    twf_alive_tick(&n->alive, now, stderr, 0);
    handle_round(n);
    if (o->stats_every > 0 && now >= next_stats) {
      print_counters(n);
      next_stats += (int64_t)(o->stats_every * 1e9);
    }
  }
}

/* The fields of every estimate that do not change (the rest stay 0). */
static void estimate_init(nulltwin *n, const options *o)
{
  memset(&n->est, 0, sizeof n->est);
  n->est.axis_dir[0] = 1.0;
  n->est.horizon = o->horizon;
  n->est.time_to_tip = -1.0; /* does not tip */
  tw_traj_attach(&n->est, &n->traj);
  tw_traj_set_length(&n->est, (uint32_t)o->points);
  for (int k = 0; k < o->points; k++)
    tw_traj_set(&n->est, (uint32_t)k, (float)(o->horizon * k / (o->points - 1)), 0.0f, 0.0f);
}

/* The entities of one twin worker. 0, or -1 (reported); -2: a bad setting. */
static int setup_dds(nulltwin *n, const options *o)
{
  char err[256];
  twf_config fleet = twf_default_config(); /* every vehicle, primary, no warm-up */
  if ((n->pp = tw_dds_participant_create(&o->dds, err, sizeof err)) < 0) {
    fprintf(stderr, PROG ": %s\n", err);
    return n->pp == DDS_RETCODE_BAD_PARAMETER ? -2 : -1;
  }
  n->state_rd = twf_state_reader_create(n->pp, &fleet);
  n->cmd_rd = tw_endpoint_create(n->pp, TW_TOPIC_COMMAND, TW_ROLE_READER, 0, NULL);
  n->wr = twf_estimate_writer_create(n->pp, &fleet, 0, NULL);
  if (n->state_rd < 0 || n->cmd_rd < 0 || n->wr < 0) {
    fprintf(stderr, PROG ": cannot create the readers and the estimate writer: %s\n",
            dds_strretcode(n->state_rd < 0 ? n->state_rd : n->cmd_rd < 0 ? n->cmd_rd : n->wr));
    return -1;
  }
  n->state_cond = dds_create_readcondition(n->state_rd, DDS_ANY_STATE);
  n->cmd_cond = dds_create_readcondition(n->cmd_rd, DDS_ANY_STATE);
  n->guard = dds_create_guardcondition(n->pp);
  n->ws = dds_create_waitset(n->pp);
  if (n->state_cond < 0 || n->cmd_cond < 0 || n->guard < 0 || n->ws < 0 ||
      dds_waitset_attach(n->ws, n->state_cond, 0) < 0 || dds_waitset_attach(n->ws, n->guard, 1) < 0) {
    fprintf(stderr, PROG ": cannot set up the conditions and the waitset\n");
    return -1;
  }
  stop_guard = n->guard;
  return 0;
}

int main(int argc, char **argv)
{
  static nulltwin n;
  options o;
  struct sigaction sa;
  int rc;
  if ((rc = parse_args(&o, argc, argv)) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  estimate_init(&n, &o);
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if ((rc = setup_dds(&n, &o)) == 0)
    run(&n, &o);
  stop_guard = 0;
  if (rc == 0)
    print_counters(&n);
  if (n.write_failures > 0)
    fprintf(stderr, PROG ": %llu estimate writes failed\n", (unsigned long long)n.write_failures);
  if (n.alive.failures > 0)
    fprintf(stderr, PROG ": %llu liveliness assertions failed\n", (unsigned long long)n.alive.failures);
  if (n.pp > 0)
    (void)tw_dds_participant_delete(n.pp);
  free(n.tab);
  return rc == 0 ? 0 : rc == -2 ? TWB_CLI_BAD : 1;
}
