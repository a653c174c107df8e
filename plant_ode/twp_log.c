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
  if (log == NULL)
    return TWB_ENOMEM;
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

/* Writes root as one line and frees it. */
static int emit(twp_log *log, cJSON *root)
{
  char *text;
  if (root == NULL) {
    log->failed = 1;
    return TWB_ENOMEM;
  }
  text = cJSON_PrintUnformatted(root);
  cJSON_Delete(root);
  if (text == NULL || fputs(text, log->f) < 0 || fputc('\n', log->f) == EOF)
    log->failed = 1;
  free(text);
  return log->failed ? TWB_EIO : 0;
}

static cJSON *head(const char *type, uint32_t id, int64_t t_ns)
{
  cJSON *o = cJSON_CreateObject();
  if (o == NULL)
    return NULL;
  cJSON_AddStringToObject(o, "type", type);
  cJSON_AddNumberToObject(o, "vehicle", id);
  cJSON_AddNumberToObject(o, "t_ns", (double)t_ns);
  return o;
}

static void add_vec(cJSON *o, const char *key, const double *v, int n)
{
  cJSON_AddItemToObject(o, key, cJSON_CreateDoubleArray(v, n));
}

int twp_log_state(twp_log *log, const tiltwin_ChassisState *st, double delay_s)
{
  cJSON *o = head("state", st->vehicle_id, st->t_ns);
  if (o == NULL)
    return emit(log, NULL);
  cJSON_AddNumberToObject(o, "seq", (double)st->seq);
  add_vec(o, "att_q", st->att_q, 4);
  add_vec(o, "gyro", st->gyro, 3);
  add_vec(o, "vel", st->vel, 3);
  add_vec(o, "accel", st->accel, 3);
  cJSON_AddNumberToObject(o, "artic_angle", st->artic_angle);
  cJSON_AddNumberToObject(o, "artic_rate", st->artic_rate);
  add_vec(o, "leg_angle", st->leg_angle, 4);
  add_vec(o, "leg_rate", st->leg_rate, 4);
  add_vec(o, "leg_length", st->leg_length, 4);
  add_vec(o, "wheel_speed", st->wheel_speed, 4);
  add_vec(o, "drive_torque", st->drive_torque, 4);
  add_vec(o, "leg_cyl_force", st->leg_cyl_force, 4);
  cJSON_AddNumberToObject(o, "steer_torque", st->steer_torque);
  cJSON_AddNumberToObject(o, "status", st->status);
  if (delay_s > 0.0)
    cJSON_AddNumberToObject(o, "delayed_s", delay_s);
  return emit(log, o);
}

int twp_log_truth(twp_log *log, const tiltwin_PlantTruth *tr, double table_tilt)
{
  cJSON *o = head("truth", tr->vehicle_id, tr->t_ns), *c;
  int poly[4], inc[4];
  if (o == NULL)
    return emit(log, NULL);
  cJSON_AddNumberToObject(o, "seq", (double)tr->seq);
  c = cJSON_AddArrayToObject(o, "contact");
  for (int k = 0; k < 4; k++) {
    cJSON_AddItemToArray(c, cJSON_CreateDoubleArray(tr->contact[k], 3));
    inc[k] = tr->in_contact[k];
    poly[k] = k < tr->polygon_n ? tr->polygon[k] : -1;
  }
  add_vec(o, "normal_force", tr->normal_force, 4);
  cJSON_AddItemToObject(o, "in_contact", cJSON_CreateIntArray(inc, 4));
  cJSON_AddItemToObject(o, "polygon", cJSON_CreateIntArray(poly, tr->polygon_n));
  add_vec(o, "axis_point", tr->axis_point, 3);
  add_vec(o, "axis_dir", tr->axis_dir, 3);
  cJSON_AddItemToObject(o, "axis_wheels", cJSON_CreateIntArray((const int[]){tr->axis_wheels[0], tr->axis_wheels[1]}, 2));
  add_vec(o, "com", tr->com, 3);
  cJSON_AddNumberToObject(o, "tilt_angle", tr->tilt_angle);
  cJSON_AddNumberToObject(o, "tilt_rate", tr->tilt_rate);
  cJSON_AddNumberToObject(o, "static_margin", tr->static_margin);
  cJSON_AddNumberToObject(o, "active_faults", tr->active_faults);
  cJSON_AddNumberToObject(o, "table_tilt", table_tilt);
  return emit(log, o);
}

static void fault_params(cJSON *o, const twp_fault *ft)
{
  cJSON_AddNumberToObject(o, "onset_s", ft->t);
  if (ft->sensor >= 0)
    cJSON_AddStringToObject(o, "sensor", twp_sensor_name(ft->sensor));
  cJSON_AddNumberToObject(o, "index", ft->index);
  cJSON_AddNumberToObject(o, "value", ft->value);
  if (ft->kind == TWP_FAULT_PAYLOAD_SHIFT)
    add_vec(o, "pos", ft->pos, 3);
}

int twp_log_fault(twp_log *log, uint32_t id, int64_t t_ns, const twp_fault *ft, int index, int start)
{
  cJSON *o = head("fault", id, t_ns);
  if (o == NULL)
    return emit(log, NULL);
  cJSON_AddStringToObject(o, "event", start ? "start" : "end");
  cJSON_AddStringToObject(o, "kind", twp_fault_name(ft->kind));
  cJSON_AddNumberToObject(o, "bit", (double)(1u << ft->kind));
  cJSON_AddNumberToObject(o, "fault", index);
  fault_params(o, ft);
  return emit(log, o);
}

int twp_log_event(twp_log *log, uint32_t id, int64_t t_ns, const char *what)
{
  cJSON *o = head("event", id, t_ns);
  if (o == NULL)
    return emit(log, NULL);
  cJSON_AddStringToObject(o, "event", what);
  return emit(log, o);
}
