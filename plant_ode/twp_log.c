/* twp_log: JSON-lines records built and printed with cJSON. */
#include "twp_log.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "twm_types.h"

struct twp_log {
  FILE *f;
  int failed; /* a write or an allocation failed */
};

int twp_log_open(const char *path, twp_log **out, char *err, size_t errlen)
{
  twp_log *log = calloc(1, sizeof *log);
  if (log == NULL) {
    snprintf(err, errlen, "%s: out of memory opening the log", path);
    return TWB_ENOMEM;
  }
  if ((log->f = fopen(path, "w")) == NULL) {
    snprintf(err, errlen, "%s: cannot open the log for writing: %s", path, strerror(errno));
    free(log);
    return TWB_EIO;
  }
  *out = log;
  return 0;
}

int twp_log_close(twp_log *log)
{
  int failed;
  if (log == NULL)
    return 0;
  failed = log->failed | (fclose(log->f) != 0);
  free(log);
  return failed ? TWB_EIO : 0;
}

/* A record being built: o, and whether every part of it went in. */
typedef struct rec {
  cJSON *o;
  int ok;
} rec;

/* Adds item (NULL: cJSON could not make it) to r under key; it is r's or freed. */
static void add_item(rec *r, const char *key, cJSON *item)
{
  if (item == NULL || !cJSON_AddItemToObject(r->o, key, item)) {
    cJSON_Delete(item);
    r->ok = 0;
  }
}

static void add_num(rec *r, const char *key, double x)
{
  r->ok &= cJSON_AddNumberToObject(r->o, key, x) != NULL;
}

static void add_str(rec *r, const char *key, const char *text)
{
  r->ok &= cJSON_AddStringToObject(r->o, key, text) != NULL;
}

static void add_vec(rec *r, const char *key, const double *v, int n)
{
  add_item(r, key, cJSON_CreateDoubleArray(v, n));
}

static void add_ints(rec *r, const char *key, const int *v, int n)
{
  add_item(r, key, cJSON_CreateIntArray(v, n));
}

/* A record of type for vehicle id at t_ns. */
static rec head(const char *type, uint32_t id, int64_t t_ns)
{
  rec r = {cJSON_CreateObject(), 1};
  r.ok = r.o != NULL;
  add_str(&r, "type", type);
  add_num(&r, "vehicle", id);
  add_num(&r, "t_ns", (double)t_ns);
  return r;
}

/* Writes r as one line and frees it. Returns 0, or TWB_ENOMEM (r could not
 * be built or printed) / TWB_EIO, also remembered for twp_log_close. */
static int emit(twp_log *log, rec *r)
{
  char *text = r->ok ? cJSON_PrintUnformatted(r->o) : NULL;
  int rc = 0;
  cJSON_Delete(r->o);
  if (text == NULL)
    rc = TWB_ENOMEM;
  else if (fputs(text, log->f) < 0 || fputc('\n', log->f) == EOF)
    rc = TWB_EIO;
  free(text);
  if (rc != 0)
    log->failed = 1;
  return rc;
}

int twp_log_state(twp_log *log, const tiltwin_ChassisState *st, double delay_s)
{
  rec r = head("state", st->vehicle_id, st->t_ns);
  add_num(&r, "seq", (double)st->seq);
  add_vec(&r, "att_q", st->att_q, 4);
  add_vec(&r, "gyro", st->gyro, 3);
  add_vec(&r, "vel", st->vel, 3);
  add_vec(&r, "accel", st->accel, 3);
  add_num(&r, "artic_angle", st->artic_angle);
  add_num(&r, "artic_rate", st->artic_rate);
  add_vec(&r, "leg_angle", st->leg_angle, 4);
  add_vec(&r, "leg_rate", st->leg_rate, 4);
  add_vec(&r, "leg_length", st->leg_length, 4);
  add_vec(&r, "wheel_speed", st->wheel_speed, 4);
  add_vec(&r, "drive_torque", st->drive_torque, 4);
  add_vec(&r, "leg_cyl_force", st->leg_cyl_force, 4);
  add_num(&r, "steer_torque", st->steer_torque);
  add_num(&r, "status", st->status);
  if (delay_s > 0.0)
    add_num(&r, "delayed_s", delay_s);
  return emit(log, &r);
}

/* The four contact points as an array of 3-vectors, or NULL (out of memory). */
static cJSON *contacts(const tiltwin_PlantTruth *tr)
{
  cJSON *c = cJSON_CreateArray();
  for (int k = 0; k < 4 && c != NULL; k++) {
    cJSON *p = cJSON_CreateDoubleArray(tr->contact[k], 3);
    if (p == NULL || !cJSON_AddItemToArray(c, p)) {
      cJSON_Delete(p);
      cJSON_Delete(c);
      c = NULL;
    }
  }
  return c;
}

int twp_log_truth(twp_log *log, const tiltwin_PlantTruth *tr, double table_tilt)
{
  rec r = head("truth", tr->vehicle_id, tr->t_ns);
  int poly[4], inc[4], axis[2] = {tr->axis_wheels[0], tr->axis_wheels[1]};
  for (int k = 0; k < 4; k++) {
    inc[k] = tr->in_contact[k];
    poly[k] = k < tr->polygon_n ? tr->polygon[k] : -1;
  }
  add_num(&r, "seq", (double)tr->seq);
  add_item(&r, "contact", contacts(tr));
  add_vec(&r, "normal_force", tr->normal_force, 4);
  add_ints(&r, "in_contact", inc, 4);
  add_ints(&r, "polygon", poly, tr->polygon_n);
  add_vec(&r, "axis_point", tr->axis_point, 3);
  add_vec(&r, "axis_dir", tr->axis_dir, 3);
  add_ints(&r, "axis_wheels", axis, 2);
  add_vec(&r, "com", tr->com, 3);
  add_num(&r, "tilt_angle", tr->tilt_angle);
  add_num(&r, "tilt_rate", tr->tilt_rate);
  add_num(&r, "static_margin", tr->static_margin);
  add_num(&r, "dyn_energy_margin", tr->dyn_energy_margin);
  add_num(&r, "active_faults", tr->active_faults);
  add_num(&r, "table_tilt", table_tilt);
  return emit(log, &r);
}

static void fault_params(rec *r, const twp_fault *ft)
{
  add_num(r, "onset_s", ft->t);
  if (ft->sensor >= 0)
    add_str(r, "sensor", twp_sensor_name(ft->sensor));
  add_num(r, "index", ft->index);
  add_num(r, "value", ft->value);
  if (ft->kind == TWP_FAULT_PAYLOAD_SHIFT)
    add_vec(r, "pos", ft->pos, 3);
}

int twp_log_fault(twp_log *log, uint32_t id, int64_t t_ns, const twp_fault *ft, int index, int start)
{
  rec r = head("fault", id, t_ns);
  add_str(&r, "event", start ? "start" : "end");
  add_str(&r, "kind", twp_fault_name(ft->kind));
  add_num(&r, "bit", (double)(1u << ft->kind));
  add_num(&r, "fault", index);
  fault_params(&r, ft);
  return emit(log, &r);
}

int twp_log_event(twp_log *log, uint32_t id, int64_t t_ns, const char *what)
{
  rec r = head("event", id, t_ns);
  add_str(&r, "event", what);
  return emit(log, &r);
}

int twp_log_episode(twp_log *log, uint32_t id, int64_t t_ns, const twp_vehicle_event *ev)
{
  rec r = head("event", id, t_ns);
  add_str(&r, "event", twp_event_name(ev->kind));
  add_str(&r, "phase", ev->start ? "start" : "end");
  if (ev->wheel >= 0)
    add_num(&r, "wheel", ev->wheel);
  if (!ev->start)
    add_num(&r, "peak", ev->peak);
  return emit(log, &r);
}
