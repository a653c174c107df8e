/* lg_record: plant log (JSON lines) -> ChassisState samples, parsed with cJSON. */
#include "lg_record.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "lg_stats.h"

/* The double fields of a state line: name, offset, element count. */
typedef struct field {
  const char *name;
  size_t off;
  int n;
} field;

#define F(name, n) {#name, offsetof(tiltwin_ChassisState, name), n}
static const field FIELDS[] = {
  F(att_q, 4),      F(gyro, 3),        F(vel, 3),           F(accel, 3),         F(artic_angle, 1),
  F(artic_rate, 1), F(leg_angle, 4),   F(leg_rate, 4),      F(leg_length, 4),    F(wheel_speed, 4),
  F(leg_cyl_force, 4), F(steer_torque, 1),
};
#undef F

typedef struct loader {
  const char *path;
  long line;
  char *err;
  size_t errlen;
} loader;

static int fail(const loader *l, const char *key, const char *problem)
{
  snprintf(l->err, l->errlen, "%s:%ld: field '%s': %s", l->path, l->line, key, problem);
  return -1;
}

/* A problem of the whole line, not of one field. */
static int fail_line(const loader *l, const char *problem)
{
  snprintf(l->err, l->errlen, "%s:%ld: %s", l->path, l->line, problem);
  return -1;
}

/* One finite number, or an array of exactly n finite numbers, into out. */
static int get_doubles(const loader *l, const cJSON *o, const field *f, double *out)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, f->name), *x;
  int i = 0;
  if (f->n == 1) {
    if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble))
      return fail(l, f->name, "missing or not a finite number");
    *out = v->valuedouble;
    return 0;
  }
  if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != f->n)
    return fail(l, f->name, f->n == 3 ? "expected an array of 3 numbers" : "expected an array of 4 numbers");
  cJSON_ArrayForEach(x, v) {
    if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble))
      return fail(l, f->name, "an element is not a finite number");
    out[i++] = x->valuedouble;
  }
  return 0;
}

/* An integer in [lo, hi]. */
static int get_int(const loader *l, const cJSON *o, const char *key, double lo, double hi, double *out)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsNumber(v) || !(v->valuedouble >= lo && v->valuedouble <= hi) || floor(v->valuedouble) != v->valuedouble)
    return fail(l, key, "missing or not an integer in range");
  *out = v->valuedouble;
  return 0;
}

static int parse_state(const loader *l, const cJSON *o, tiltwin_ChassisState *s)
{
  double v;
  memset(s, 0, sizeof *s);
  if (get_int(l, o, "vehicle", 0, 4294967295.0, &v) != 0)
    return -1;
  s->vehicle_id = (uint32_t)v;
  if (get_int(l, o, "t_ns", -9.2e18, 9.2e18, &v) != 0)
    return -1;
  s->t_ns = (int64_t)v;
  if (get_int(l, o, "seq", 0, 9.0e15, &v) != 0)
    return -1;
  s->seq = (uint64_t)v;
  if (get_int(l, o, "status", 0, 4294967295.0, &v) != 0)
    return -1;
  s->status = (uint32_t)v;
  for (size_t k = 0; k < sizeof FIELDS / sizeof FIELDS[0]; k++)
    if (get_doubles(l, o, &FIELDS[k], (double *)((char *)s + FIELDS[k].off)) != 0)
      return -1;
  return 0;
}

static int append(lg_record *r, size_t *cap, const tiltwin_ChassisState *s)
{
  if (r->n == *cap) {
    size_t ncap = *cap ? 2 * *cap : 256;
    tiltwin_ChassisState *p = realloc(r->state, ncap * sizeof *p);
    if (p == NULL)
      return -1;
    r->state = p;
    *cap = ncap;
  }
  r->state[r->n++] = *s;
  return 0;
}

/* Handles one line: appends it when it is a state of the wanted vehicle. */
static int take_line(const loader *l, const char *text, uint32_t *want, lg_record *r, size_t *cap)
{
  cJSON *o = cJSON_Parse(text);
  const cJSON *type;
  tiltwin_ChassisState s;
  int rc = 0;
  if (o == NULL || !cJSON_IsObject(o)) {
    cJSON_Delete(o);
    return fail_line(l, "not a JSON object");
  }
  type = cJSON_GetObjectItemCaseSensitive(o, "type");
  if (!cJSON_IsString(type))
    rc = fail(l, "type", "missing or not a string");
  else if (strcmp(type->valuestring, "state") == 0 && (rc = parse_state(l, o, &s)) == 0) {
    if (*want == UINT32_MAX)
      *want = s.vehicle_id;
    if (s.vehicle_id == *want && append(r, cap, &s) != 0)
      rc = fail_line(l, "out of memory");
  }
  cJSON_Delete(o);
  return rc;
}

/* Median spacing of the samples' times; -1 when they do not advance. */
static int64_t median_period(const lg_record *r)
{
  double *d = malloc((r->n - 1) * sizeof *d), med;
  if (d == NULL)
    return -1;
  for (size_t k = 1; k < r->n; k++)
    d[k - 1] = (double)(r->state[k].t_ns - r->state[k - 1].t_ns);
  med = lg_quantile(d, r->n - 1, 0.5);
  free(d);
  return med > 0.0 ? (int64_t)med : -1;
}

static int read_all(loader *l, FILE *f, uint32_t want, lg_record *out)
{
  char *buf = NULL;
  size_t bufcap = 0, cap = 0;
  ssize_t len;
  int rc = 0;
  while (rc == 0 && (len = getline(&buf, &bufcap, f)) >= 0) {
    l->line++;
    if (len > 0 && strspn(buf, " \t\r\n") != (size_t)len)
      rc = take_line(l, buf, &want, out, &cap);
  }
  free(buf);
  if (rc == 0 && ferror(f)) {
    snprintf(l->err, l->errlen, "%s: read error: %s", l->path, strerror(errno));
    rc = -1;
  }
  out->vehicle_id = want;
  return rc;
}

int lg_record_load(const char *path, uint32_t vehicle_id, lg_record *out, char *err, size_t errlen)
{
  loader l = {path, 0, err, errlen};
  FILE *f;
  memset(out, 0, sizeof *out);
  if ((f = fopen(path, "r")) == NULL) {
    snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
    return -1;
  }
  int rc = read_all(&l, f, vehicle_id, out);
  fclose(f);
  if (rc == 0 && out->n == 0) {
    snprintf(err, errlen, "%s: no \"state\" lines (expected a tiltwin-plant --log file)", path);
    rc = -1;
  } else if (rc == 0 && out->n < 2) {
    snprintf(err, errlen, "%s: fewer than 2 state samples of vehicle %u", path, (unsigned)out->vehicle_id);
    rc = -1;
  }
  if (rc == 0 && (out->period_ns = median_period(out)) <= 0) {
    snprintf(err, errlen, "%s: the state times of vehicle %u do not advance", path, (unsigned)out->vehicle_id);
    rc = -1;
  }
  if (rc != 0)
    lg_record_free(out);
  return rc;
}

void lg_record_free(lg_record *r)
{
  free(r->state);
  r->state = NULL;
  r->n = 0;
}
