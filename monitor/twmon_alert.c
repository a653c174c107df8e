/* twmon_alert: alert names and the JSON line encoding (cJSON). */
#include "twmon_alert.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

static const char *const kind_names[TWMON_NKINDS] = {"TIP_WARNING", "TIP_IMMINENT", "DIVERGENCE", "STALE_PLANT",
                                                     "STALE_TWIN"};
static const char *const sev_names[] = {"INFO", "WARNING", "CRITICAL"};
static const char *const state_names[] = {"RAISED", "CLEARED"};

#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

static const char *name_of(const char *const *names, int n, int v)
{
  return (v >= 0 && v < n) ? names[v] : "?";
}

/* Index of s in names, or -1 when it is none of them. */
static int index_of(const char *const *names, int n, const char *s)
{
  for (int i = 0; i < n; i++)
    if (strcmp(names[i], s) == 0)
      return i;
  return -1;
}

const char *twmon_kind_name(int kind)
{
  return name_of(kind_names, COUNT(kind_names), kind);
}

const char *twmon_severity_name(int sev)
{
  return name_of(sev_names, COUNT(sev_names), sev);
}

const char *twmon_state_name(int state)
{
  return name_of(state_names, COUNT(state_names), state);
}

/* The add_* helpers return 0, or TWB_ENOMEM when cJSON could not add the item. */
static int added(const cJSON *item)
{
  return item != NULL ? 0 : TWB_ENOMEM;
}

/* Adds an exact integer (cJSON numbers are doubles; raw text keeps all digits). */
static int add_int(cJSON *o, const char *key, long long v, unsigned long long uv, int is_unsigned)
{
  char txt[32];
  if (is_unsigned)
    snprintf(txt, sizeof txt, "%llu", uv);
  else
    snprintf(txt, sizeof txt, "%lld", v);
  return added(cJSON_AddRawToObject(o, key, txt));
}

/* Adds a finite double, or null for NaN/inf (JSON has no such numbers). */
static int add_real(cJSON *o, const char *key, double v)
{
  if (!isfinite(v))
    return added(cJSON_AddNullToObject(o, key));
  char txt[40];
  snprintf(txt, sizeof txt, "%.17g", v);
  return added(cJSON_AddRawToObject(o, key, txt));
}

static int add_str(cJSON *o, const char *key, const char *v)
{
  return added(cJSON_AddStringToObject(o, key, v));
}

static cJSON *alert_object(const tiltwin_Alert *a)
{
  cJSON *o = cJSON_CreateObject();
  if (o == NULL)
    return NULL;
  int bad = 0;
  bad |= add_int(o, "alert_id", 0, a->alert_id, 1);
  bad |= add_int(o, "vehicle_id", 0, a->vehicle_id, 1);
  bad |= add_int(o, "monitor_id", 0, a->monitor_id, 1);
  bad |= add_str(o, "kind", twmon_kind_name((int)a->kind));
  bad |= add_str(o, "severity", twmon_severity_name((int)a->severity));
  bad |= add_str(o, "state", twmon_state_name((int)a->state));
  bad |= add_int(o, "raise_t_ns", a->raise_t_ns, 0, 0);
  bad |= add_int(o, "clear_t_ns", a->clear_t_ns, 0, 0);
  bad |= add_real(o, "value", a->value);
  bad |= add_real(o, "threshold", a->threshold);
  bad |= add_str(o, "reason", a->reason);
  if (bad) {
    cJSON_Delete(o);
    return NULL;
  }
  return o;
}

int twmon_alert_to_json(const tiltwin_Alert *a, char *buf, size_t buflen)
{
  cJSON *o = alert_object(a);
  if (o == NULL)
    return TWB_ENOMEM;
  char *txt = cJSON_PrintUnformatted(o);
  cJSON_Delete(o);
  if (txt == NULL)
    return TWB_ENOMEM;
  size_t n = strlen(txt);
  int rc = (int)n;
  if (n + 1 > buflen)
    rc = TWB_EINVAL;
  else
    memcpy(buf, txt, n + 1);
  free(txt);
  return rc;
}

typedef struct parse_ctx {
  const cJSON *obj;
  char *err;
  size_t errlen;
} parse_ctx;

static int fail(parse_ctx *c, const char *field, const char *problem)
{
  if (c->err != NULL)
    snprintf(c->err, c->errlen, "field \"%s\": %s", field, problem);
  return TWB_EPARSE;
}

/* An integral number in [lo, hi]. */
static int get_int(parse_ctx *c, const char *key, double lo, double hi, double *out)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(c->obj, key);
  if (!cJSON_IsNumber(it))
    return fail(c, key, "missing or not a number");
  double v = it->valuedouble;
  if (v != floor(v) || v < lo || v > hi)
    return fail(c, key, "not an integer in range");
  *out = v;
  return 0;
}

/* A number, or null (written for NaN). */
static int get_real(parse_ctx *c, const char *key, double *out)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(c->obj, key);
  if (cJSON_IsNull(it)) {
    *out = NAN;
    return 0;
  }
  if (!cJSON_IsNumber(it))
    return fail(c, key, "missing or not a number");
  *out = it->valuedouble;
  return 0;
}

static int get_name(parse_ctx *c, const char *key, const char *const *names, int n, int *out)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(c->obj, key);
  if (!cJSON_IsString(it))
    return fail(c, key, "missing or not a string");
  if ((*out = index_of(names, n, it->valuestring)) < 0)
    return fail(c, key, "unknown name");
  return 0;
}

static int parse_fields(parse_ctx *c, tiltwin_Alert *a)
{
  double id, vid, mid, rt, ct;
  int kind, sev, state;
  const cJSON *reason;
  if (get_int(c, "alert_id", 1, 9007199254740992.0, &id) || get_int(c, "vehicle_id", 0, 4294967295.0, &vid) ||
      get_int(c, "monitor_id", 0, 4294967295.0, &mid) || get_int(c, "raise_t_ns", -9.3e18, 9.3e18, &rt) ||
      get_int(c, "clear_t_ns", -9.3e18, 9.3e18, &ct) || get_real(c, "value", &a->value) ||
      get_real(c, "threshold", &a->threshold) || get_name(c, "kind", kind_names, COUNT(kind_names), &kind) ||
      get_name(c, "severity", sev_names, COUNT(sev_names), &sev) ||
      get_name(c, "state", state_names, COUNT(state_names), &state))
    return TWB_EPARSE;
  reason = cJSON_GetObjectItemCaseSensitive(c->obj, "reason");
  if (!cJSON_IsString(reason))
    return fail(c, "reason", "missing or not a string");
  a->alert_id = (uint64_t)id;
  a->vehicle_id = (uint32_t)vid;
  a->monitor_id = (uint32_t)mid;
  a->raise_t_ns = (int64_t)rt;
  a->clear_t_ns = (int64_t)ct;
  a->kind = (tiltwin_AlertKind)kind;
  a->severity = (tiltwin_AlertSeverity)sev;
  a->state = (tiltwin_AlertState)state;
  snprintf(a->reason, sizeof a->reason, "%s", reason->valuestring);
  return 0;
}

/* True when [p, e) holds only JSON whitespace. */
static int only_space(const char *p, const char *e)
{
  if (p == NULL)
    return 0;
  for (; p < e; p++)
    if (*p != ' ' && *p != '\t' && *p != '\r' && *p != '\n')
      return 0;
  return 1;
}

int twmon_alert_from_json(const char *text, size_t len, tiltwin_Alert *a, char *err, size_t errlen)
{
  parse_ctx c = {NULL, err, errlen};
  const char *end = NULL;
  cJSON *o = cJSON_ParseWithLengthOpts(text, len, &end, 0);
  if (!cJSON_IsObject(o) || !only_space(end, text + len)) {
    cJSON_Delete(o);
    if (err != NULL)
      snprintf(err, errlen, "not a JSON object");
    return TWB_EPARSE;
  }
  c.obj = o;
  memset(a, 0, sizeof *a);
  int rc = parse_fields(&c, a);
  cJSON_Delete(o);
  return rc;
}
