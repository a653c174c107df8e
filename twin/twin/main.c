/* tiltwin-twin: runs the analytic model on every vehicle's ChassisState as it
 * arrives and publishes a TwinEstimate for each (DDS glue around twt_engine). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dds/dds.h>

#include "tw_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"
#include "twm_chassis.h"
#include "twm_error.h"
#include "twm_tilt.h"
#include "twt_engine.h"

#define BATCH 256 /* samples taken per dds_take */

typedef struct options {
  tw_dds_opts dds;
  const char *chassis;   /* chassis parameter file */
  twt_config cfg;
  double duration;       /* s of wall time, 0: until signalled */
  double stats_every;    /* s between counter lines on stderr, 0: only at exit */
} options;

typedef struct twin {
  dds_entity_t pp, state_rd, cmd_rd, est_wr, ws, guard;
  twt_engine *engine;
  tiltwin_ChassisState states[BATCH];
  dds_sample_info_t infos[BATCH];
  tiltwin_TwinEstimate est;
  tiltwin_TiltPoint traj[tiltwin_MAX_PRED];
  uint64_t write_failures;
} twin;

static volatile sig_atomic_t stop_flag;
static dds_entity_t stop_guard; /* a guard condition the signal handler triggers */

static void on_signal(int sig)
{
  (void)sig;
  stop_flag = 1;
  if (stop_guard > 0)
    (void)dds_set_guardcondition(stop_guard, true);
}

static void usage(FILE *f)
{
  fprintf(f,
          "usage: tiltwin-twin [--chassis FILE] [--horizon S] [--points N] [--fixed-step]\n"
          "                    [--predict-every S]\n"
          "                    [--duration S] [--stats-every S] %s\n"
          "Estimates contacts, tilt axis, margins and the tilt prediction of every vehicle\n"
          "publishing ChassisState, and publishes TwinEstimate. Counters go to stderr as JSON.\n",
          tw_dds_usage());
}

static int parse_double(const char *opt, const char *s, double lo, double hi, double *out)
{
  return tw_cli_number("tiltwin-twin", opt, s, lo, hi, out);
}

/* Parses one non-DDS option at argv[*i]; returns 0, or -1 on error. */
static int parse_one(options *o, int argc, char **argv, int *i)
{
  const char *a = argv[*i];
  double v;
  if (strcmp(a, "--fixed-step") == 0) {
    o->cfg.method = TWM_TILT_FIXED;
    return 0;
  }
  if (*i + 1 >= argc) {
    fprintf(stderr, "tiltwin-twin: unknown option or missing value: '%s' (see --help)\n", a);
    return -1;
  }
  const char *val = argv[++*i];
  if (strcmp(a, "--chassis") == 0)
    o->chassis = val;
  else if (strcmp(a, "--horizon") == 0)
    return parse_double(a, val, 0.01, 60.0, &o->cfg.horizon);
  else if (strcmp(a, "--points") == 0) {
    if (parse_double(a, val, 2, tiltwin_MAX_PRED, &v) != 0)
      return -1;
    o->cfg.nout = (int)v;
  } else if (strcmp(a, "--duration") == 0)
    return parse_double(a, val, 0.0, 1e9, &o->duration);
  else if (strcmp(a, "--stats-every") == 0)
    return parse_double(a, val, 0.0, 1e9, &o->stats_every);
  else {
    fprintf(stderr, "tiltwin-twin: unknown option '%s' (see --help)\n", a);
    return -1;
  }
  return 0;
}

/* Returns 0 to run, 1 when help was printed, -1 on a bad argument. */
static int parse_args(options *o, int argc, char **argv)
{
  char err[256];
  tw_dds_opts_default(&o->dds);
  o->chassis = TILTWIN_SOURCE_CONFIG "/chassis/ecolog570d.json";
  o->cfg = twt_default_config();
  o->cfg.log = stderr;
  o->duration = 0.0;
  o->stats_every = 0.0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 1;
    }
    int r = tw_dds_parse_arg(&o->dds, argc, argv, &i, err, sizeof err);
    if (r < 0) {
      fprintf(stderr, "tiltwin-twin: %s\n", err);
      return -1;
    }
    if (r == 0 && parse_one(o, argc, argv, &i) != 0)
      return -1;
  }
  return 0;
}

static void handle_commands(twin *t)
{
  tiltwin_ActuatorCommand cmd;
  void *buf[1] = {&cmd};
  dds_sample_info_t info;
  while (dds_take(t->cmd_rd, buf, &info, 1, 1) > 0)
    if (info.valid_data && twt_engine_command(t->engine, &cmd) != 0)
      fprintf(stderr, "tiltwin-twin: out of memory recording a command\n");
}

static void publish(twin *t, const tiltwin_ChassisState *s)
{
  int rc = twt_engine_process(t->engine, s, &t->est);
  if (rc != 0)
    return; /* rejected or unusable: counted by the engine */
  dds_return_t w = dds_write_ts(t->est_wr, &t->est, s->t_ns);
  if (w != DDS_RETCODE_OK) {
    if (t->write_failures++ == 0)
      fprintf(stderr, "tiltwin-twin: writing TwinEstimate failed: %s (counted from now on)\n", dds_strretcode(w));
  }
}

/* The vehicle's state instance is gone. Disposed (its run ended): the twin
 * disposes its estimate instance too, so readers see it leave rather than a
 * silent twin. Without writers (the plant died): the estimates just stop. */
static void vehicle_left(twin *t, uint32_t vehicle_id, dds_instance_state_t st)
{
  tiltwin_TwinEstimate key;
  twt_engine_forget(t->engine, vehicle_id);
  if (st != DDS_IST_NOT_ALIVE_DISPOSED)
    return;
  memset(&key, 0, sizeof key);
  key.vehicle_id = vehicle_id;
  dds_return_t rc = dds_dispose(t->est_wr, &key);
  if (rc != DDS_RETCODE_OK && rc != DDS_RETCODE_PRECONDITION_NOT_MET)
    fprintf(stderr, "tiltwin-twin: disposing the estimate of vehicle %u: %s\n", vehicle_id, dds_strretcode(rc));
}

/* Takes what is waiting; the reader keeps the latest sample per vehicle, so
 * under overload the twin works on the newest state of each vehicle. */
static void handle_states(twin *t)
{
  void *ptrs[BATCH];
  dds_return_t n;
  for (int i = 0; i < BATCH; i++)
    ptrs[i] = &t->states[i];
  while ((n = dds_take(t->state_rd, ptrs, t->infos, BATCH, BATCH)) > 0) {
    for (int i = 0; i < n; i++) {
      if (t->infos[i].valid_data)
        publish(t, &t->states[i]);
      /* the last sample may come already marked disposed (keep-last 1) */
      if (t->infos[i].instance_state != DDS_IST_ALIVE)
        vehicle_left(t, t->states[i].vehicle_id, t->infos[i].instance_state);
    }
    /* With Internal/WriteBatch in the configuration, the batch's estimates
     * leave in a few large messages here (far fewer syscalls under load);
     * without it, writes went out at once and this does nothing. */
    dds_write_flush(t->est_wr);
  }
}

static int setup_dds(twin *t, const options *o)
{
  char err[256];
  dds_entity_t rdcond;
  if ((t->pp = tw_dds_participant_create(&o->dds, err, sizeof err)) < 0) {
    fprintf(stderr, "tiltwin-twin: %s\n", err);
    return t->pp == DDS_RETCODE_BAD_PARAMETER ? -2 : -1; /* -2: a bad setting, exit 2 */
  }
  t->state_rd = tw_endpoint_create(t->pp, TW_TOPIC_STATE, TW_ROLE_READER, 0, NULL);
  t->cmd_rd = tw_endpoint_create(t->pp, TW_TOPIC_COMMAND, TW_ROLE_READER, 0, NULL);
  t->est_wr = tw_endpoint_create(t->pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, 0, NULL);
  t->ws = dds_create_waitset(t->pp);
  t->guard = dds_create_guardcondition(t->pp);
  if (t->state_rd < 0 || t->cmd_rd < 0 || t->est_wr < 0 || t->ws < 0 || t->guard < 0) {
    fprintf(stderr, "tiltwin-twin: cannot create DDS readers/writers\n");
    return -1;
  }
  rdcond = dds_create_readcondition(t->state_rd, DDS_ANY_STATE);
  if (rdcond < 0 || dds_waitset_attach(t->ws, rdcond, 0) < 0 || dds_waitset_attach(t->ws, t->guard, 1) < 0) {
    fprintf(stderr, "tiltwin-twin: cannot set up the waitset\n");
    return -1;
  }
  stop_guard = t->guard;
  return 0;
}

static void run(twin *t, const options *o)
{
  dds_time_t start = dds_time(), next_stats = start + (dds_duration_t)(o->stats_every * 1e9);
  dds_time_t end = o->duration > 0 ? start + (dds_duration_t)(o->duration * 1e9) : DDS_NEVER;
  while (!stop_flag && dds_time() < end) {
    (void)dds_waitset_wait(t->ws, NULL, 0, DDS_MSECS(100));
    handle_commands(t);
    handle_states(t);
    if (o->stats_every > 0 && dds_time() >= next_stats) {
      twt_engine_print_counters(t->engine, stderr);
      next_stats += (dds_duration_t)(o->stats_every * 1e9);
    }
  }
}

int main(int argc, char **argv)
{
  options o;
  twm_chassis chassis;
  char err[512];
  int rc, status = 1;
  static twin t;
  struct sigaction sa;
  if ((rc = parse_args(&o, argc, argv)) != 0)
    return rc > 0 ? 0 : 2;
  if (twm_chassis_load(o.chassis, &chassis, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-twin: %s\n", err);
    return 2;
  }
  if ((rc = twt_engine_create(&chassis, &o.cfg, &t.engine)) != 0) {
    fprintf(stderr, "tiltwin-twin: cannot create the model engine: %s\n", twm_strerror(rc));
    return 1;
  }
  t.est.trajectory._buffer = t.traj;
  t.est.trajectory._maximum = tiltwin_MAX_PRED;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if ((rc = setup_dds(&t, &o)) != 0) {
    status = rc == -2 ? 2 : 1;
    goto delete_dds;
  }
  run(&t, &o);
  status = 0;
delete_dds:
  stop_guard = 0;
  twt_engine_print_counters(t.engine, stderr);
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  twt_engine_destroy(t.engine);
  return status;
}
