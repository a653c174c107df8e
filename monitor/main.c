/* tiltwin-monitor: the DDS glue around twmon_core. Reads ChassisState,
 * TwinEstimate (and PlantTruth with --validate), feeds the core, records
 * every alert in the log (twmon_recorder) and on the Alert topic, takes
 * cleared alerts beyond the window off the topic, shows the console view. */
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <dds/dds.h>

#include "tiltwin.h"
#include "twb_service.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "twb_data.h"
#include "tw_qos.h"
#include "tw_traj.h"
#include "twh_server.h"
#include "twmon_core.h"
#include "twmon_http.h"
#include "twmon_opts.h"
#include "twmon_recorder.h"

#define BATCH 256
#define VIEW_PERIOD_NS 500000000LL  /* 2 Hz */
#define SWEEP_PERIOD_NS 50000000LL  /* staleness safety net */
#define VIEW_MAX_LINES 40
#define WRITE_RETRIES 3

static volatile sig_atomic_t stop_flag, summary_flag;

static void on_stop(int sig)
{
  (void)sig;
  stop_flag = 1;
}

static void on_usr1(int sig)
{
  (void)sig;
  summary_flag = 1;
}

/* The readers (app.own is indexed by them). */
typedef enum rd_kind { RD_STATE, RD_EST, RD_TRUTH } rd_kind;
#define RD_KINDS 3

/* A reader's own samples, which every take refills: a loan would be
 * handed out, zeroed and its estimates' sequences freed and allocated again
 * each take (9 % of the monitor's CPU at 250 vehicles: perf,
 * bench/system/README.md). */
typedef struct own_samples {
  void *p[BATCH];
} own_samples;

typedef struct app {
  twmon_opts o;
  own_samples own[RD_KINDS];
  dds_entity_t pp, rd_state, rd_est, rd_truth, wr_alert, ws;
  twmon_recorder *rec;
  twmon *mon;
  bool view;
  FILE *view_out;
  uint64_t publish_failures;
  uint64_t forget_failures; /* cleared alerts beyond the window not taken off the topic */
  bool sync_failing;        /* the last fsync failed (reported once until it works) */
  twmon_http *http;         /* --http: metrics, API, live view; NULL: off */
  int64_t taken_ns;         /* ns, monotonic take of the samples being processed; 0 outside a take */
  int64_t no_twin_ns;       /* ns, monotonic: since when states come but no twin writes estimates; 0: one does */
  bool no_twin_said;        /* ... and that was said */
} app;

static int64_t mono_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* A write or an unregister of an alert on the topic; a reliable writer may
 * time out when a reader lags: retry a few times, then count it. */
static void on_topic(app *a, const tiltwin_Alert *al, bool unregister)
{
  dds_return_t rc = DDS_RETCODE_TIMEOUT;
  for (int k = 0; k < WRITE_RETRIES && rc == DDS_RETCODE_TIMEOUT; k++)
    rc = unregister ? dds_unregister_instance(a->wr_alert, al) : dds_write(a->wr_alert, al);
  if (rc != DDS_RETCODE_OK) {
    if (unregister)
      a->forget_failures++;
    else
      a->publish_failures++;
    fprintf(stderr, "tiltwin-monitor: alert %llu not %s the topic: %s\n", (unsigned long long)al->alert_id,
            unregister ? "taken off" : "published on", dds_strretcode(rc));
  }
}

/* twmon_retain_fn: a kept record (restored at start) on the topic. */
static int publish(void *ud, const tiltwin_Alert *al)
{
  app *a = ud;
  on_topic(a, al, false);
  if (a->http != NULL)
    twmon_http_published(a->http, al, mono_ns());
  return 0;
}

/* twmon_retain_fn: a new durable event on the topic and --json. */
static int publish_new(void *ud, const tiltwin_Alert *al)
{
  app *a = ud;
  char line[2048];
  on_topic(a, al, false);
  if (a->http != NULL)
    twmon_http_published(a->http, al, mono_ns());
  if (a->o.json && twmon_alert_to_json(al, line, sizeof line) >= 0) {
    fputs(line, stdout);
    fputc('\n', stdout);
  }
  return 0;
}

/* twmon_retain_fn: a cleared alert left the window: its instance is
 * unregistered (and so disposed), which frees it in the writer's history. */
static int forget(void *ud, const tiltwin_Alert *al)
{
  on_topic(ud, al, true);
  return 0;
}

/* twmon_emit_fn: the event goes into the log (written, not yet synced);
 * commit() makes the pass's events durable, then visible. */
static int emit(void *ud, const tiltwin_Alert *al)
{
  app *a = ud;
  char err[256];
  int rc = twmon_recorder_write(a->rec, al, err, sizeof err);
  if (rc != 0)
    fprintf(stderr, "tiltwin-monitor: %s (alert not raised yet, retried)\n", err);
  else if (a->http != NULL)
    twmon_http_emitted(a->http, al, a->taken_ns);
  return rc;
}

/* Group commit: one fsync for the pass's events, then the topic and --json;
 * then the window (cleared alerts beyond it off the topic) and, when due, the
 * log's compaction. Nothing is visible before it is on stable storage; a
 * failed fsync keeps the events pending and is retried on the next pass. */
static void commit(app *a)
{
  char err[512];
  const twmon_recorder_sink sink = {publish_new, forget, a};
  size_t n = twmon_recorder_pending(a->rec);
  int rc = twmon_recorder_commit(a->rec, mono_ns(), &sink, err, sizeof err);
  if (rc == TWB_EIO) {
    if (!a->sync_failing)
      fprintf(stderr, "tiltwin-monitor: %s (%zu alert events held back, retrying)\n", err, n);
    a->sync_failing = true;
    return;
  }
  a->sync_failing = false;
  if (rc != 0)
    fprintf(stderr, "tiltwin-monitor: %s\n", err);
  if (a->o.json && n > 0)
    fflush(stdout);
  if (twmon_recorder_compact(a->rec, err, sizeof err) < 0)
    fprintf(stderr, "tiltwin-monitor: %s (log not compacted; it stays valid)\n", err);
}

/* twmon_log_record_fn: each logged alert back into the core. */
static int restore(void *ud, const tiltwin_Alert *al)
{
  app *a = ud;
  return twmon_restore(a->mon, al);
}

/* ------------------------------------------------------------ readers */

/* A sample that is no data: the instance was disposed or lost its writers. */
static void instance_change(app *a, uint32_t vid, const dds_sample_info_t *si, twmon_source src)
{
  /* The plant disposes a vehicle whose run ended; the twin disposes its
   * estimates of it when it sees that (after its last estimate), which also
   * tells a monitor that missed the plant's best-effort dispose. Nothing else
   * disposes: a writer lost (stalled, stopped, cut off) leaves its instances
   * without writers (tw_qos: no writer autodisposes). */
  if (si->instance_state == DDS_IST_NOT_ALIVE_DISPOSED)
    twmon_vehicle_left(a->mon, vid);
  else if (si->instance_state != DDS_IST_ALIVE)
    twmon_source_lost(a->mon, vid, src, mono_ns());
}

static void on_state(app *a, const tiltwin_ChassisState *s, dds_instance_handle_t writer)
{
  char why[200];
  int first = 0;
  int rc = twmon_on_state(a->mon, s, mono_ns(), &first, why, sizeof why);
  if (rc == TWB_OK)
    twmon_note_writer(a->mon, s->vehicle_id, TWMON_SRC_PLANT, writer);
  else if (first)
    fprintf(stderr, "tiltwin-monitor: vehicle %u: state seq %llu rejected: %s (counted; reported once per kind)\n",
            s->vehicle_id, (unsigned long long)s->seq, why);
}

static void on_estimate(app *a, const tiltwin_TwinEstimate *e, dds_instance_handle_t writer)
{
  char why[200];
  int rc = twmon_on_estimate_from(a->mon, e, writer, mono_ns(), why, sizeof why);
  if (rc == 0)
    twmon_note_writer(a->mon, e->vehicle_id, TWMON_SRC_TWIN, writer);
  else if (rc == TWB_EREJECTED && why[0] != '\0')
    fprintf(stderr, "tiltwin-monitor: vehicle %u: estimate %llu rejected: %s (counted; reported once per kind)\n",
            e->vehicle_id, (unsigned long long)e->seq, why);
}

static uint32_t vehicle_of(rd_kind k, const void *p)
{
  switch (k) {
  case RD_STATE: return ((const tiltwin_ChassisState *)p)->vehicle_id;
  case RD_EST: return ((const tiltwin_TwinEstimate *)p)->vehicle_id;
  case RD_TRUTH: return ((const tiltwin_PlantTruth *)p)->vehicle_id;
  }
  return 0;
}

/* A sample, then what its instance state says: with keep-last 1 the last
 * sample of a vehicle can arrive already marked disposed, with no separate
 * invalid sample, so the state is looked at on valid samples too. */
static void dispatch(app *a, rd_kind k, const void *p, const dds_sample_info_t *si)
{
  if (si->valid_data) {
    switch (k) {
    case RD_STATE: on_state(a, p, si->publication_handle); break;
    case RD_EST: on_estimate(a, p, si->publication_handle); break;
    case RD_TRUTH: twmon_on_truth(a->mon, p); break;
    }
  }
  if (k != RD_TRUTH && si->instance_state != DDS_IST_ALIVE)
    instance_change(a, vehicle_of(k, p), si, k == RD_STATE ? TWMON_SRC_PLANT : TWMON_SRC_TWIN);
}

static const dds_topic_descriptor_t *desc_of(rd_kind k)
{
  static const dds_topic_descriptor_t *const d[RD_KINDS] = {&tiltwin_ChassisState_desc, &tiltwin_TwinEstimate_desc,
                                                            &tiltwin_PlantTruth_desc};
  return d[k];
}

/* Every reader's own samples, zeroed, the estimates' trajectories reserved
 * (tw_traj_reserve). 0, or -1 out of memory (reported; own_free frees what
 * was made). */
static int own_make(app *a)
{
  for (int k = 0; k < RD_KINDS; k++)
    for (int i = 0; i < BATCH; i++)
      if ((a->own[k].p[i] = dds_alloc(desc_of(k)->m_size)) == NULL ||
          (k == RD_EST && tw_traj_reserve(a->own[k].p[i]) != TWB_OK)) {
        fprintf(stderr, "tiltwin-monitor: out of memory for the readers' samples\n");
        return -1;
      }
  return 0;
}

static void own_free(app *a)
{
  for (int k = 0; k < RD_KINDS; k++)
    for (int i = 0; i < BATCH; i++)
      if (a->own[k].p[i] != NULL)
        dds_sample_free(a->own[k].p[i], desc_of(k), DDS_FREE_ALL);
}

/* Takes everything waiting on reader rd into its own samples. 0, or -1 on
 * error. */
static int drain(app *a, dds_entity_t rd, rd_kind k)
{
  void **buf = a->own[k].p;
  dds_sample_info_t si[BATCH];
  for (;;) {
    dds_return_t n = dds_take(rd, buf, si, BATCH, BATCH);
    if (n < 0) {
      fprintf(stderr, "tiltwin-monitor: dds_take: %s\n", dds_strretcode(n));
      return -1;
    }
    a->taken_ns = mono_ns(); /* the state-to-alert latency counts from here */
    for (int i = 0; i < n; i++)
      dispatch(a, k, buf[i], &si[i]);
    a->taken_ns = 0;
    if (n < BATCH)
      return 0;
  }
}

/* Vehicle id of an instance handle of reader rd; 0 when unknown (-1 return). */
static int instance_vehicle(dds_entity_t rd, rd_kind k, dds_instance_handle_t ih, uint32_t *vid)
{
  union {
    tiltwin_ChassisState s;
    tiltwin_TwinEstimate e;
  } key;
  memset(&key, 0, sizeof key);
  if (dds_instance_get_key(rd, ih, &key) != DDS_RETCODE_OK)
    return -1;
  *vid = k == RD_STATE ? key.s.vehicle_id : key.e.vehicle_id;
  if (k == RD_EST) /* its sequences, should the key have come with any */
    dds_sample_free(&key.e, &tiltwin_TwinEstimate_desc, DDS_FREE_CONTENTS);
  return 0;
}

/* Deadline and liveliness statuses of rd: the named instance, or the vehicles
 * last served by the named writer, go stale now. Returns true on any event. */
static bool check_status(app *a, dds_entity_t rd, rd_kind k)
{
  dds_requested_deadline_missed_status_t dl;
  dds_liveliness_changed_status_t lv;
  twmon_source src = k == RD_STATE ? TWMON_SRC_PLANT : TWMON_SRC_TWIN;
  bool event = false;
  uint32_t vid;
  if (dds_get_requested_deadline_missed_status(rd, &dl) == DDS_RETCODE_OK && dl.total_count_change > 0) {
    event = true;
    if (instance_vehicle(rd, k, dl.last_instance_handle, &vid) == 0)
      twmon_source_lost(a->mon, vid, src, mono_ns());
  }
  if (dds_get_liveliness_changed_status(rd, &lv) == DDS_RETCODE_OK && lv.not_alive_count_change > 0) {
    event = true; /* the status names the last writer only: the sweep after it catches the others */
    twmon_writer_lost(a->mon, src, lv.last_publication_handle, mono_ns());
  }
  return event;
}

/* ------------------------------------------------------------ view */

static void print_view(app *a)
{
  FILE *f = a->view_out;
  size_t n = twmon_vehicle_count(a->mon), shown = 0;
  char line[256];
  if (isatty(fileno(f)))
    fputs("\033[H\033[2J", f);
  fprintf(f, "tiltwin-monitor %u: %zu vehicles\n", a->o.cfg.monitor_id, n);
  for (int pass = 0; pass < 2; pass++) { /* vehicles with alerts first */
    for (size_t i = 0; i < n && shown < VIEW_MAX_LINES; i++) {
      int alert = 0;
      if (twmon_view_line(a->mon, i, line, sizeof line, &alert) == 0 && alert == (pass == 0)) {
        fprintf(f, "%s\n", line);
        shown++;
      }
    }
  }
  if (shown < n)
    fprintf(f, "(%zu more vehicles without alerts)\n", n - shown);
  fputc('\n', f);
  fflush(f);
}

/* ------------------------------------------------------------ setup */

/* A reader of topic t; of states and estimates, only in the partitions of
 * the monitored shard's buckets (--shard: the twins of the same shard write
 * their estimates there). The truth has no partitions: the core keeps only
 * the truths of vehicles it knows. */
static int make_reader(app *a, tw_topic_id t, dds_entity_t *rd)
{
  if (t == TW_TOPIC_TRUTH)
    *rd = tw_endpoint_create(a->pp, t, TW_ROLE_READER, 0, NULL);
  else
    *rd = tw_shard_endpoint_create(a->pp, t, TW_ROLE_READER, &a->o.cfg.shard, NULL, NULL);
  if (*rd < 0) {
    fprintf(stderr, "tiltwin-monitor: reader on %s: %s\n", tw_topic_name(t), dds_strretcode(*rd));
    return -1;
  }
  uint32_t mask = DDS_DATA_AVAILABLE_STATUS;
  if (t != TW_TOPIC_TRUTH)
    mask |= DDS_REQUESTED_DEADLINE_MISSED_STATUS | DDS_LIVELINESS_CHANGED_STATUS;
  dds_return_t rc = dds_set_status_mask(*rd, mask);
  if (rc == DDS_RETCODE_OK)
    rc = dds_waitset_attach(a->ws, *rd, *rd);
  if (rc != DDS_RETCODE_OK) {
    fprintf(stderr, "tiltwin-monitor: waitset on %s: %s\n", tw_topic_name(t), dds_strretcode(rc));
    return -1;
  }
  return 0;
}

/* Participant, alert writer, waitset, readers. 0, or -1 (reported). */
static int dds_setup(app *a)
{
  char err[256];
  if ((a->pp = tw_dds_participant_create(&a->o.dds, err, sizeof err)) < 0) {
    fprintf(stderr, "tiltwin-monitor: %s\n", err);
    return -1;
  }
  a->wr_alert = tw_endpoint_create(a->pp, TW_TOPIC_ALERT, TW_ROLE_WRITER, 0, NULL);
  if (a->wr_alert < 0) {
    fprintf(stderr, "tiltwin-monitor: alert writer: %s\n", dds_strretcode(a->wr_alert));
    return -1;
  }
  if ((a->ws = dds_create_waitset(a->pp)) < 0) {
    fprintf(stderr, "tiltwin-monitor: waitset: %s\n", dds_strretcode(a->ws));
    return -1;
  }
  if (make_reader(a, TW_TOPIC_STATE, &a->rd_state) != 0 || make_reader(a, TW_TOPIC_ESTIMATE, &a->rd_est) != 0)
    return -1;
  if (a->o.validate && make_reader(a, TW_TOPIC_TRUTH, &a->rd_truth) != 0)
    return -1;
  if (a->o.cfg.shard.count > 0)
    fprintf(stderr, "tiltwin-monitor %u: shard %u/%u: the vehicles with vehicle_id %% %u %% %u == %u\n",
            a->o.cfg.monitor_id, a->o.cfg.shard.index, a->o.cfg.shard.count, TW_SHARD_BUCKETS,
            a->o.cfg.shard.count, a->o.cfg.shard.index);
  return 0;
}

/* Opens the log: its alerts go back into the core, the kept ones (active,
 * and the window of cleared ones) onto the topic. */
static int log_setup(app *a)
{
  char err[512];
  twmon_log_info info;
  twmon_recorder_stats st;
  int compacted = 0;
  int rc = twmon_recorder_open(a->o.log, &a->o.cfg, restore, a, mono_ns(), &info, &compacted, &a->rec, err,
                               sizeof err);
  if (rc != 0) {
    fprintf(stderr, "tiltwin-monitor: %s\n", err);
    return rc;
  }
  if (info.torn_bytes > 0)
    fprintf(stderr, "tiltwin-monitor: %s: cut %zu bytes of a torn last line (crash mid-append); %zu alerts kept\n",
            a->o.log, info.torn_bytes, info.records);
  if (compacted < 0)
    fprintf(stderr, "tiltwin-monitor: %s (log not compacted; it stays valid)\n", err);
  twmon_recorder_get_stats(a->rec, &st);
  fprintf(stderr, "tiltwin-monitor %u: log %s: %zu records, alert ids continue after %llu\n", a->o.cfg.monitor_id,
          a->o.log, info.records, (unsigned long long)info.last_id);
  fprintf(stderr, "tiltwin-monitor %u: keeps %zu active and %zu cleared alerts%s\n", a->o.cfg.monitor_id,
          st.active, st.cleared, compacted > 0 ? "; log compacted to them" : "");
  return twmon_recorder_each(a->rec, publish, a);
}

/* The alert log's part of the summary. */
static void log_summary(const app *a)
{
  twmon_recorder_stats st;
  twmon_recorder_get_stats(a->rec, &st);
  fprintf(stderr, "  alert log: %zu records, %llu bytes, %llu compactions; kept: %zu active, %zu cleared alerts"
                  " (%llu left the window)\n",
          st.log_records, (unsigned long long)st.log_bytes, (unsigned long long)st.compactions, st.active, st.cleared,
          (unsigned long long)st.forgotten);
  if (a->publish_failures > 0)
    fprintf(stderr, "  alerts not published on the topic: %llu\n", (unsigned long long)a->publish_failures);
  if (a->forget_failures > 0)
    fprintf(stderr, "  cleared alerts not taken off the topic: %llu\n", (unsigned long long)a->forget_failures);
}

static void install_signals(void)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sigemptyset(&sa.sa_mask);
  sa.sa_handler = on_stop;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sa.sa_handler = on_usr1;
  sigaction(SIGUSR1, &sa, NULL);
}

/* ------------------------------------------------------------ http */

/* The live view's files: --web-dir; else the shipped ones in the data
 * folder (twb_data: the installation's share/tiltwin/web, the source's
 * config/web in a build tree). buf holds the path; NULL with the places
 * looked at in err. */
static const char *web_dir(const app *a, char *buf, size_t n, char *err, size_t errlen)
{
  if (a->o.web_dir != NULL)
    return a->o.web_dir;
  if (twb_data_find("web/index.html", buf, n, err, errlen) != 0)
    return NULL;
  buf[strlen(buf) - strlen("/index.html")] = '\0';
  return buf;
}

/* --http: starts serving. 0, or the exit status (2: a bad address, 1: cannot serve). */
static int http_setup(app *a)
{
  char err[TWB_DATA_PATH_MAX + 256], dir[TWB_DATA_PATH_MAX];
  const char *web;
  twh_config c = twh_default_config();
  if (twh_parse_addr(a->o.http, &c, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-monitor: --http %s\n", err);
    return 2;
  }
  if ((web = web_dir(a, dir, sizeof dir, err, sizeof err)) == NULL) {
    fprintf(stderr, "tiltwin-monitor: the live view's files: %s\n", err);
    return 2;
  }
  if (twmon_http_start(&c, web, &a->http, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-monitor: %s\n", err);
    return 1;
  }
  char url[64];
  twh_server_url(twmon_http_server(a->http), url, sizeof url);
  fprintf(stderr, "tiltwin-monitor %u: live view %s/ metrics %s/metrics\n", a->o.cfg.monitor_id, url, url);
  return 0;
}

static void http_tick(app *a)
{
  twmon_recorder_stats st;
  twmon_recorder_get_stats(a->rec, &st);
  if (twmon_http_tick(a->http, a->mon, &st, mono_ns()) != 0)
    fprintf(stderr, "tiltwin-monitor: out of memory for the HTTP snapshot (the last one stays)\n");
}

/* ------------------------------------------------------------ loop */

/* Says once when plants write states this monitor reads but no twin writes
 * the estimates it reads, for two liveliness leases (discovery had its
 * time), and once when one does again. With --shard: no twin of that shard
 * runs, or only twins of another N or none sharded (they write elsewhere). */
static void check_twins(app *a, int64_t now)
{
  dds_subscription_matched_status_t st, se;
  const tw_shard *sh = &a->o.cfg.shard;
  if (dds_get_subscription_matched_status(a->rd_state, &st) != DDS_RETCODE_OK ||
      dds_get_subscription_matched_status(a->rd_est, &se) != DDS_RETCODE_OK)
    return;
  if (st.current_count == 0 || se.current_count > 0) {
    if (a->no_twin_said && se.current_count > 0)
      fprintf(stderr, "tiltwin-monitor %u: a twin writes the estimates again\n", a->o.cfg.monitor_id);
    a->no_twin_ns = 0;
    a->no_twin_said = false;
    return;
  }
  if (a->no_twin_ns == 0)
    a->no_twin_ns = now;
  if (a->no_twin_said || now - a->no_twin_ns < 2 * TW_QOS_LIVELINESS_LEASE_NS)
    return;
  a->no_twin_said = true;
  if (sh->count > 0)
    fprintf(stderr, "tiltwin-monitor %u: plants write the states of shard %u/%u but no twin writes its estimates: "
                    "start tiltwin-twin --shard %u/%u (the same N) for its vehicles\n",
            a->o.cfg.monitor_id, sh->index, sh->count, sh->index, sh->count);
  else
    fprintf(stderr, "tiltwin-monitor %u: plants write states but no twin writes estimates\n", a->o.cfg.monitor_id);
}

static int run(app *a)
{
  int64_t start = mono_ns(), next_view = start, next_sweep = start;
  int64_t end = a->o.duration > 0 ? start + (int64_t)(a->o.duration * 1e9) : INT64_MAX;
  twb_service svc;
  twb_service_init(&svc);
  if (twb_service_ready(&svc) != 0)
    fprintf(stderr, "tiltwin-monitor: systemd's notification socket refused READY=1\n");
  while (!stop_flag) {
    dds_return_t rc = dds_waitset_wait(a->ws, NULL, 0, DDS_MSECS(100));
    twb_service_alive(&svc);
    if (rc < 0) {
      fprintf(stderr, "tiltwin-monitor: waitset: %s\n", dds_strretcode(rc));
      return -1;
    }
    if (drain(a, a->rd_state, RD_STATE) != 0 || drain(a, a->rd_est, RD_EST) != 0 ||
        (a->o.validate && drain(a, a->rd_truth, RD_TRUTH) != 0))
      return -1;
    bool ev = check_status(a, a->rd_state, RD_STATE);
    ev = check_status(a, a->rd_est, RD_EST) || ev;
    int64_t now = mono_ns();
    if (ev || now >= next_sweep) {
      twmon_sweep_stale(a->mon, now);
      (void)twmon_evict(a->mon, now);
      check_twins(a, now);
      next_sweep = now + SWEEP_PERIOD_NS;
    }
    commit(a);
    if (a->http != NULL)
      http_tick(a);
    if (a->view && now >= next_view) {
      print_view(a);
      next_view = now + VIEW_PERIOD_NS;
    }
    if (summary_flag) {
      summary_flag = 0;
      twmon_summary_print(a->mon, stderr);
    }
    if (now >= end)
      break;
  }
  twb_service_stopping(&svc);
  return 0;
}

int main(int argc, char **argv)
{
  app a;
  char err[512];
  int status = 1;
  memset(&a, 0, sizeof a);
  if (twmon_opts_parse(&a.o, argc, argv, err, sizeof err) != 0) {
    fprintf(stderr, "tiltwin-monitor: %s\n", err);
    return TWB_CLI_BAD;
  }
  if (a.o.help) {
    printf("%s  %s\n", twmon_usage(), tw_dds_usage());
    return 0;
  }
  if (a.o.version) {
    twb_cli_version("tiltwin-monitor");
    return 0;
  }
  a.view = a.o.view || (!a.o.no_view && !a.o.json && isatty(STDOUT_FILENO));
  a.view_out = a.o.json ? stderr : stdout;
  install_signals();
  if ((a.mon = twmon_create(&a.o.cfg, emit, &a)) == NULL) {
    fprintf(stderr, "tiltwin-monitor: out of memory\n");
    return 1;
  }
  if (a.o.http != NULL && (status = http_setup(&a)) != 0)
    goto delete_dds;
  status = 1;
  if (own_make(&a) != 0 || dds_setup(&a) != 0)
    goto delete_dds;
  if (log_setup(&a) != 0) {
    status = 2;
    goto delete_dds;
  }
  if (run(&a) == 0)
    status = 0;
  commit(&a);
  if (twmon_recorder_pending(a.rec) > 0) {
    fprintf(stderr, "tiltwin-monitor: %zu alert events could not be synced to %s\n", twmon_recorder_pending(a.rec),
            a.o.log);
    status = 1;
  }
  twmon_summary_print(a.mon, stderr);
  log_summary(&a);
  (void)dds_wait_for_acks(a.wr_alert, DDS_SECS(1));
delete_dds:
  twmon_http_stop(a.http);
  twmon_recorder_close(a.rec);
  if (a.pp > 0)
    tw_dds_participant_delete(a.pp);
  own_free(&a);
  twmon_destroy(a.mon);
  fflush(stdout);
  return status;
}
