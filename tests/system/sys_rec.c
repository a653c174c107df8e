/* sys_rec: a recorder for the system tests: subscribes to TwinEstimate and
 * Alert and writes every sample as one JSON line (flushed) with the wall-clock
 * time it arrived, so the shell drivers can wait on it and sys_check can
 * compare it with the plant's log. --state-max-id ID records the states of
 * vehicles up to ID only (a flood of another vehicle's states stays out of
 * the file).
 * usage: sys_rec --out FILE [--duration S] [--state-max-id ID] [DDS options] */
#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>
#include <dds/dds.h>

#include "tiltwin.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"
#include "twmon_alert.h"

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig)
{
  (void)sig;
  stop_flag = 1;
}

/* Wall-clock time, ns since the epoch (comparable with `date +%s%N`). */
static long long wall_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* Prints root as one line on f, flushes, frees root. 0, or -1 when it failed. */
static int emit(FILE *f, cJSON *root)
{
  char *text = root ? cJSON_PrintUnformatted(root) : NULL;
  int rc = (text != NULL && fprintf(f, "%s\n", text) > 0 && fflush(f) == 0) ? 0 : -1;
  free(text);
  cJSON_Delete(root);
  return rc;
}

static cJSON *estimate_json(const tiltwin_TwinEstimate *e, long long recv, const char *writer)
{
  cJSON *o = cJSON_CreateObject();
  int poly[4], inc[4];
  if (o == NULL)
    return NULL;
  for (int k = 0; k < 4; k++) {
    inc[k] = e->in_contact[k];
    poly[k] = e->polygon[k];
  }
  cJSON_AddStringToObject(o, "topic", "estimate");
  cJSON_AddNumberToObject(o, "recv_ns", (double)recv);
  cJSON_AddNumberToObject(o, "vehicle", e->vehicle_id);
  cJSON_AddStringToObject(o, "writer", writer); /* the GUID of the twin's writer */
  cJSON_AddNumberToObject(o, "seq", (double)e->seq);
  cJSON_AddNumberToObject(o, "state_seq", (double)e->state_seq);
  cJSON_AddNumberToObject(o, "t_ns", (double)e->t_ns);
  cJSON_AddItemToObject(o, "in_contact", cJSON_CreateIntArray(inc, 4));
  cJSON_AddItemToObject(o, "polygon", cJSON_CreateIntArray(poly, e->polygon_n <= 4 ? e->polygon_n : 4));
  cJSON_AddNumberToObject(o, "critical_edge", e->critical_edge);
  cJSON_AddItemToObject(o, "axis_point", cJSON_CreateDoubleArray(e->axis_point, 3));
  cJSON_AddItemToObject(o, "axis_dir", cJSON_CreateDoubleArray(e->axis_dir, 3));
  cJSON_AddItemToObject(o, "axis_wheels", cJSON_CreateIntArray((const int[]){e->axis_wheels[0], e->axis_wheels[1]}, 2));
  cJSON_AddItemToObject(o, "com", cJSON_CreateDoubleArray(e->com, 3));
  cJSON_AddNumberToObject(o, "static_margin", e->static_margin);
  cJSON_AddNumberToObject(o, "nesm", e->nesm);
  cJSON_AddNumberToObject(o, "dyn_energy_margin", e->dyn_energy_margin);
  cJSON_AddNumberToObject(o, "fa_measure", e->fa_measure);
  cJSON_AddNumberToObject(o, "tilt_angle", e->tilt_angle);
  cJSON_AddNumberToObject(o, "tilt_rate", e->tilt_rate);
  cJSON_AddBoolToObject(o, "tips_over", e->tips_over);
  cJSON_AddNumberToObject(o, "time_to_tip", e->time_to_tip);
  return o;
}

/* Arrival of a ChassisState: only what the staleness checks need. */
static cJSON *state_json(const tiltwin_ChassisState *st, long long recv)
{
  cJSON *o = cJSON_CreateObject();
  if (o == NULL)
    return NULL;
  cJSON_AddStringToObject(o, "topic", "state");
  cJSON_AddNumberToObject(o, "recv_ns", (double)recv);
  cJSON_AddNumberToObject(o, "vehicle", st->vehicle_id);
  cJSON_AddNumberToObject(o, "seq", (double)st->seq);
  cJSON_AddNumberToObject(o, "t_ns", (double)st->t_ns);
  return o;
}

/* The alert as the monitor's log line, wrapped with the topic and arrival time. */
static cJSON *alert_json(const tiltwin_Alert *a, long long recv)
{
  char line[2048];
  cJSON *o, *al;
  if (twmon_alert_to_json(a, line, sizeof line) < 0 || (al = cJSON_Parse(line)) == NULL)
    return NULL;
  if ((o = cJSON_CreateObject()) == NULL) {
    cJSON_Delete(al);
    return NULL;
  }
  cJSON_AddStringToObject(o, "topic", "alert");
  cJSON_AddNumberToObject(o, "recv_ns", (double)recv);
  cJSON_AddItemToObject(o, "alert", al);
  return o;
}

/* Takes every waiting sample of rd and writes it. 0, or -1 on a failure. */
typedef enum rec_kind { REC_ESTIMATE, REC_ALERT, REC_STATE } rec_kind;

static cJSON *to_json(rec_kind k, const void *sample, long long recv, const char *writer)
{
  switch (k) {
  case REC_ESTIMATE: return estimate_json(sample, recv, writer);
  case REC_ALERT: return alert_json(sample, recv);
  case REC_STATE: return state_json(sample, recv);
  }
  return NULL;
}

/* Whether sample of kind k is recorded: every estimate and alert, the states up to max_state_id. */
static int wanted(rec_kind k, const void *sample, long long max_state_id)
{
  return k != REC_STATE || (long long)((const tiltwin_ChassisState *)sample)->vehicle_id <= max_state_id;
}

/* The GUID (32 hex digits) of the writer rd knows as handle, into out[33]
 * ("?" when it is not known); the last few looked up are kept. */
static void writer_guid(dds_entity_t rd, dds_instance_handle_t handle, char out[33])
{
  static struct { dds_instance_handle_t h; char g[33]; } cache[8];
  static unsigned next;
  dds_builtintopic_endpoint_t *ep;
  for (unsigned i = 0; i < 8; i++)
    if (cache[i].h == handle && handle != 0) {
      memcpy(out, cache[i].g, 33);
      return;
    }
  if ((ep = dds_get_matched_publication_data(rd, handle)) == NULL) {
    strcpy(out, "?");
    return;
  }
  for (int k = 0; k < 16; k++)
    snprintf(out + 2 * k, 3, "%02x", ep->key.v[k]);
  dds_builtintopic_free_endpoint(ep);
  cache[next % 8].h = handle;
  memcpy(cache[next++ % 8].g, out, 33);
}

static int drain(dds_entity_t rd, rec_kind kind, long long max_state_id, FILE *out)
{
  void *buf[64] = {NULL};
  dds_sample_info_t si[64];
  dds_return_t n;
  while ((n = dds_take(rd, buf, si, 64, 64)) > 0) { /* buf[0] NULL: loaned samples */
    long long now = wall_ns();
    int rc = 0;
    for (int i = 0; i < n && rc == 0; i++)
      if (si[i].valid_data && wanted(kind, buf[i], max_state_id))
      {
        char guid[33] = "";
        if (kind == REC_ESTIMATE)
          writer_guid(rd, si[i].publication_handle, guid);
        rc = emit(out, to_json(kind, buf[i], now, guid));
      }
    (void)dds_return_loan(rd, buf, n);
    buf[0] = NULL;
    if (rc != 0)
      return -1;
  }
  return n < 0 ? -1 : 0;
}

#define PROG "sys_rec"

static void usage(FILE *f)
{
  fprintf(f, "usage: sys_rec --out FILE [--duration S] [--state-max-id ID] %s\n", tw_dds_usage());
}

typedef struct rec_opts {
  tw_dds_opts *dds;
  const char **out;
  double *duration; /* s */
  long long *max_state_id;
} rec_opts;

/* twb_cli_option_fn: --out, --duration, --state-max-id or a DDS option. */
static int apply_option(void *user, int c)
{
  rec_opts *o = user;
  switch (c) {
  case 'o': *o->out = optarg; return 0;
  case 'd': return twb_cli_number(PROG, "--duration", optarg, 1e-3, 1e6, o->duration);
  case 'm': return twb_cli_whole(PROG, "--state-max-id", optarg, 0, 4294967295LL, o->max_state_id);
  default: return tw_dds_cli_option(PROG, o->dds, c, optarg);
  }
}

/* The command line into r. Returns 0 to run, 1 after --help or --version,
 * TWB_CLI_BAD on a bad argument (reported). */
static int parse_args(int argc, char **argv, rec_opts r)
{
  static const struct option long_options[] = {
    {"out", required_argument, NULL, 'o'},          {"duration", required_argument, NULL, 'd'},
    {"state-max-id", required_argument, NULL, 'm'}, TWB_CLI_LONG_OPTIONS,
    TW_DDS_LONG_OPTIONS,                            {NULL, 0, NULL, 0}};
  int rc = twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, &r, NULL);
  if (rc != 0)
    return rc;
  if (*r.out == NULL) {
    fprintf(stderr, PROG ": --out FILE is required (see --help)\n");
    return TWB_CLI_BAD;
  }
  return 0;
}

/* Readers on the three topics (indexed by rec_kind), attached to a waitset. 0, or -1 (reported). */
static int setup(dds_entity_t pp, dds_entity_t rd[3], dds_entity_t *ws)
{
  static const tw_topic_id topic[3] = {TW_TOPIC_ESTIMATE, TW_TOPIC_ALERT, TW_TOPIC_STATE};
  if ((*ws = dds_create_waitset(pp)) < 0) {
    fprintf(stderr, "sys_rec: waitset: %s\n", dds_strretcode(*ws));
    return -1;
  }
  for (int k = 0; k < 3; k++) {
    dds_entity_t c;
    rd[k] = tw_endpoint_create(pp, topic[k], TW_ROLE_READER, 0, NULL);
    if (rd[k] < 0 || (c = dds_create_readcondition(rd[k], DDS_ANY_STATE)) < 0 || dds_waitset_attach(*ws, c, k) < 0) {
      fprintf(stderr, "sys_rec: cannot set up the reader on %s\n", tw_topic_name(topic[k]));
      return -1;
    }
  }
  return 0;
}

int main(int argc, char **argv)
{
  tw_dds_opts o;
  const char *path = NULL;
  double duration = 600.0;
  long long max_state_id = 4294967295LL;
  char err[256];
  dds_entity_t pp, rd[3], ws;
  FILE *out;
  int status = 1, rc;
  struct sigaction sa;
  tw_dds_opts_default(&o);
  if ((rc = parse_args(argc, argv, (rec_opts){&o, &path, &duration, &max_state_id})) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if ((out = fopen(path, "w")) == NULL) {
    fprintf(stderr, "sys_rec: %s: cannot open for writing: %s\n", path, strerror(errno));
    return 2;
  }
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if ((pp = tw_dds_participant_create(&o, err, sizeof err)) < 0) {
    fprintf(stderr, "sys_rec: %s\n", err);
    goto close_out;
  }
  if (setup(pp, rd, &ws) != 0)
    goto delete_pp;
  long long end = wall_ns() + (long long)(duration * 1e9);
  while (!stop_flag && wall_ns() < end) {
    (void)dds_waitset_wait(ws, NULL, 0, DDS_MSECS(50));
    if (drain(rd[REC_ESTIMATE], REC_ESTIMATE, max_state_id, out) != 0 ||
        drain(rd[REC_ALERT], REC_ALERT, max_state_id, out) != 0 ||
        drain(rd[REC_STATE], REC_STATE, max_state_id, out) != 0) {
      fprintf(stderr, "sys_rec: reading or writing %s failed\n", path);
      goto delete_pp;
    }
  }
  status = 0;
delete_pp:
  tw_dds_participant_delete(pp);
close_out:
  if (fclose(out) != 0)
    status = 1;
  return status;
}
