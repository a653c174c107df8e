/* sys_garbage: publishes bad ChassisState samples for the system tests. It
 * takes a real sample from a plant log as its template and, for three vehicle
 * ids the plant does not use, alternates good samples (the template at
 * advancing times) with bad ones: vehicle BASE gets NaN fields, BASE+1 wild
 * values (gyro 100 rad/s, then speed 300 m/s, alternately), BASE+2 a sample
 * 5 ms older than the one before. Prints how many of each it sent.
 * Waits until it has matched --readers readers (default 1) first, so that no
 * sample is lost to discovery.
 * usage: sys_garbage --template PLANT_LOG --base ID --count N [--period-ms P] [--readers R] [DDS options] */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <dds/dds.h>

#include "tiltwin.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"

#define LINE_MAX_CHARS 65536
#define GARBAGE_KINDS 3

typedef struct options {
  tw_dds_opts dds;
  const char *template_path;
  long base;      /* first vehicle id */
  long count;     /* bad samples per vehicle */
  long period_ms; /* between samples of one vehicle, ms */
  long readers;   /* readers to match before publishing */
} options;

/* Copies the JSON array `key` of n numbers into v. 0, or -1 naming the field. */
static int get_vec(const cJSON *o, const char *key, double *v, int n, const char *path)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
  if (n == 1 && cJSON_IsNumber(a)) {
    v[0] = a->valuedouble;
    return 0;
  }
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != n) {
    fprintf(stderr, "sys_garbage: %s: state field \"%s\": expected %d numbers\n", path, key, n);
    return -1;
  }
  for (int i = 0; i < n; i++) {
    const cJSON *e = cJSON_GetArrayItem(a, i);
    if (!cJSON_IsNumber(e)) {
      fprintf(stderr, "sys_garbage: %s: state field \"%s\"[%d]: not a number\n", path, key, i);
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
    fprintf(stderr, "sys_garbage: %s: cannot open: %s\n", path, strerror(errno));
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
    fprintf(stderr, "sys_garbage: %s: no \"state\" record\n", path);
    rc = -1;
  }
  return rc;
}

#define PROG "sys_garbage"

static void usage(FILE *f)
{
  fprintf(f, "usage: sys_garbage --template PLANT_LOG [--base ID] [--count N] [--period-ms P] [--readers R]\n"
             "                   %s\n",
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
  case 'p': return long_arg("--period-ms", 1, 10000, &o->period_ms);
  case 'r': return long_arg("--readers", 0, 1000, &o->readers);
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
}

/* Defaults, then argv. Returns 0 to run, 1 after --help or --version,
 * TWB_CLI_BAD on a bad argument (reported). */
static int parse_args(int argc, char **argv, options *o)
{
  static const struct option long_options[] = {
    {"template", required_argument, NULL, 't'}, {"base", required_argument, NULL, 'b'},
    {"count", required_argument, NULL, 'n'},    {"period-ms", required_argument, NULL, 'p'},
    {"readers", required_argument, NULL, 'r'},  TWB_CLI_LONG_OPTIONS,
    TW_DDS_LONG_OPTIONS,                        {NULL, 0, NULL, 0}};
  int rc;
  tw_dds_opts_default(&o->dds);
  o->template_path = NULL;
  o->base = 900;
  o->count = 10;
  o->period_ms = 20;
  o->readers = 1;
  if ((rc = twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, o, NULL)) != 0)
    return rc;
  if (o->template_path == NULL) {
    fprintf(stderr, PROG ": --template PLANT_LOG is required (see --help)\n");
    return TWB_CLI_BAD;
  }
  return 0;
}

/* Spoils sample s of garbage kind k (0 NaN, 1 wild, 2 backwards), j-th time. */
static void spoil(tiltwin_ChassisState *s, int k, long j, long long prev_t)
{
  switch (k) {
  case 0:
    if (j % 2 == 0)
      s->att_q[0] = NAN;
    else
      s->leg_angle[2] = NAN;
    break;
  case 1:
    if (j % 2 == 0)
      s->gyro[2] = 100.0; /* rad/s: beyond a 2000 deg/s (34.9 rad/s) IMU */
    else
      s->vel[0] = 300.0; /* m/s: no forestry machine */
    break;
  default:
    s->t_ns = prev_t - 5000000; /* 5 ms before the previous sample */
    break;
  }
}

/* Waits up to 5 s until wr has matched n readers, then 300 ms for the
 * readers' side of discovery. 0, or -1 (reported). */
static int wait_readers(dds_entity_t wr, long n)
{
  dds_publication_matched_status_t st;
  for (int i = 0; i < 100; i++) {
    dds_return_t rc = dds_get_publication_matched_status(wr, &st);
    if (rc != DDS_RETCODE_OK) {
      fprintf(stderr, "sys_garbage: matched status: %s\n", dds_strretcode(rc));
      return -1;
    }
    if ((long)st.current_count >= n) {
      dds_sleepfor(DDS_MSECS(300));
      return 0;
    }
    dds_sleepfor(DDS_MSECS(50));
  }
  fprintf(stderr, "sys_garbage: matched %u of %ld readers after 5 s\n", st.current_count, n);
  return -1;
}

static int publish_all(dds_entity_t wr, const options *o, const tiltwin_ChassisState *tmpl)
{
  long long t = 0;
  unsigned long long seq = 0;
  for (long j = 0; j < 2 * o->count; j++) {
    int bad = j % 2 == 1;
    if (!bad)
      t += o->period_ms * 1000000LL;
    seq++;
    for (int k = 0; k < GARBAGE_KINDS; k++) {
      tiltwin_ChassisState s = *tmpl;
      s.vehicle_id = (uint32_t)(o->base + k);
      s.seq = seq;
      s.t_ns = bad ? t + 1000000 : t; /* a bad sample 1 ms after the good one (unless going back) */
      if (bad)
        spoil(&s, k, j / 2, t);
      dds_return_t rc = dds_write(wr, &s);
      if (rc != DDS_RETCODE_OK) {
        fprintf(stderr, "sys_garbage: dds_write: %s\n", dds_strretcode(rc));
        return -1;
      }
    }
    dds_sleepfor(DDS_MSECS(o->period_ms));
  }
  return 0;
}

int main(int argc, char **argv)
{
  options o;
  tiltwin_ChassisState tmpl;
  char err[256];
  int status = 1, rc;
  memset(&tmpl, 0, sizeof tmpl);
  if ((rc = parse_args(argc, argv, &o)) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if (load_template(o.template_path, &tmpl) != 0)
    return TWB_CLI_BAD;
  dds_entity_t pp = tw_dds_participant_create(&o.dds, err, sizeof err);
  if (pp < 0) {
    fprintf(stderr, "sys_garbage: %s\n", err);
    return 1;
  }
  dds_entity_t wr = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_WRITER, 0, NULL);
  if (wr < 0) {
    fprintf(stderr, "sys_garbage: writer: %s\n", dds_strretcode(wr));
    goto delete_pp;
  }
  if (wait_readers(wr, o.readers) != 0 || publish_all(wr, &o, &tmpl) != 0)
    goto delete_pp;
  printf("sent per vehicle: %ld good, %ld bad (ids %ld nonfinite, %ld wild: %ld gyro + %ld velocity, %ld "
         "time-backwards)\n",
         o.count, o.count, o.base, o.base + 1, (o.count + 1) / 2, o.count / 2, o.base + 2);
  status = 0;
delete_pp:
  dds_delete(pp);
  return status;
}
