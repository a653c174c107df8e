/* twc_spec: reads a campaign spec (cJSON); every bad field is one line naming
 * the file and the field, found before anything runs. */
#define _POSIX_C_SOURCE 200809L
#include "twc_spec.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "twb_error.h"
#include "twb_quantity.h"

#define MAX_SPEC_BYTES (1 << 20)

typedef struct pctx {
  const char *path;
  char *err;
  size_t errlen;
  int rc;
} pctx;

/* The first failure wins: one line, "PATH: field 'F': problem". */
__attribute__((format(printf, 4, 5))) static int fail(pctx *c, int rc, const char *field, const char *fmt, ...)
{
  char msg[256];
  va_list ap;
  if (c->rc != 0)
    return c->rc;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  snprintf(c->err, c->errlen, "%s: field '%s': %s", c->path, field, msg);
  c->rc = rc;
  return rc;
}

/* A twb_quantity reader's rc and message, given the file's name. */
static int qty(pctx *c, int rc, const char *msg)
{
  if (rc != 0 && c->rc == 0) {
    snprintf(c->err, c->errlen, "%s: %s", c->path, msg);
    c->rc = rc;
  }
  return rc == 0;
}

static int known_keys(pctx *c, const cJSON *obj, const char *prefix, const char *const *allowed)
{
  char f[128], msg[256];
  const cJSON *m;
  cJSON_ArrayForEach(m, obj)
  {
    int ok = 0;
    for (int i = 0; allowed[i] != NULL && !ok; i++)
      ok = strcmp(m->string, allowed[i]) == 0;
    if (ok)
      continue;
    snprintf(f, sizeof f, "%s%s%s", prefix, *prefix ? "." : "", m->string);
    if (twb_quantity_old_form(obj, m, prefix, allowed, msg, sizeof msg) != 0)
      return qty(c, TWB_EPARSE, msg);
    fail(c, TWB_EPARSE, f, "unknown key");
    return 0;
  }
  return 1;
}

/* ------------------------------------------------------------ values */

/* A [lo, hi] range written [[lo, hi], "unit"] or one value [v, "unit"]; a
 * plain kind (kind < 0) is [lo, hi] or v. Missing: def. */
static void range(pctx *c, const cJSON *o, const char *prefix, const char *key, int kind, double lo, double hi,
                  twc_range def, twc_range *out)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  char f[128], msg[256];
  double v[2];
  int rc;
  *out = def;
  if (it == NULL || c->rc != 0)
    return;
  snprintf(f, sizeof f, "%s.%s", prefix, key);
  if (kind < 0 && cJSON_IsArray(it) && cJSON_GetArraySize(it) == 2) {
    rc = twb_quantity_number(cJSON_GetArrayItem(it, 0), f, lo, hi, &v[0], msg, sizeof msg);
    if (rc == 0)
      rc = twb_quantity_number(cJSON_GetArrayItem(it, 1), f, lo, hi, &v[1], msg, sizeof msg);
  } else if (kind < 0) {
    rc = twb_quantity_number(it, f, lo, hi, &v[0], msg, sizeof msg);
    v[1] = v[0];
  } else if (cJSON_IsArray(cJSON_GetArrayItem(it, 0))) {
    rc = twb_quantity_array(it, f, (twb_kind)kind, 2, lo, hi, v, msg, sizeof msg);
  } else {
    rc = twb_quantity_scalar(it, f, (twb_kind)kind, lo, hi, &v[0], msg, sizeof msg);
    v[1] = v[0];
  }
  if (!qty(c, rc, msg))
    return;
  if (v[1] < v[0]) {
    fail(c, TWB_EPHYS, f, "range [lo, hi] with hi < lo");
    return;
  }
  out->lo = v[0];
  out->hi = v[1];
}

/* A list of values [[a, b, ...], "unit"] (kind >= 0) or plain [a, b, ...] into
 * out (at most TWC_MAX_VALUES), each in [lo, hi]. Returns the count, 0 on error. */
static int values(pctx *c, const cJSON *it, const char *f, int kind, double lo, double hi, double *out)
{
  const cJSON *list = kind >= 0 && cJSON_IsArray(it) ? cJSON_GetArrayItem(it, 0) : it;
  char msg[256];
  int n = cJSON_IsArray(list) ? cJSON_GetArraySize(list) : 0, rc = 0;
  if (n < 1 || n > TWC_MAX_VALUES) {
    fail(c, TWB_EPARSE, f, kind >= 0 ? "must be [[v, ...], \"unit\"] with 1 to %d values"
                                     : "must be a list of 1 to %d plain numbers",
         TWC_MAX_VALUES);
    return 0;
  }
  if (kind >= 0)
    rc = twb_quantity_array(it, f, (twb_kind)kind, n, lo, hi, out, msg, sizeof msg);
  for (int i = 0; kind < 0 && i < n && rc == 0; i++)
    rc = twb_quantity_number(cJSON_GetArrayItem(list, i), f, lo, hi, &out[i], msg, sizeof msg);
  return qty(c, rc, msg) ? n : 0;
}

static int whole(pctx *c, const cJSON *o, const char *prefix, const char *key, double lo, double hi, int def)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  char f[128], msg[256];
  double v;
  if (it == NULL)
    return def;
  snprintf(f, sizeof f, "%s%s%s", prefix, *prefix ? "." : "", key);
  if (!qty(c, twb_quantity_number(it, f, lo, hi, &v, msg, sizeof msg), msg))
    return def;
  if (v != floor(v))
    fail(c, TWB_EPARSE, f, "must be a whole number");
  return (int)v;
}

/* ------------------------------------------------------------ scenarios */

static void resolve(const char *spec_path, const char *rel, char *out, size_t n)
{
  const char *slash = strrchr(spec_path, '/');
  if (rel[0] == '/' || slash == NULL)
    snprintf(out, n, "%s", rel);
  else
    snprintf(out, n, "%.*s/%s", (int)(slash - spec_path), spec_path, rel);
}

static void label_of(const char *path, char *out, size_t n)
{
  const char *b = strrchr(path, '/');
  size_t len;
  b = b ? b + 1 : path;
  len = strlen(b);
  if (len > 5 && strcmp(b + len - 5, ".json") == 0)
    len -= 5;
  snprintf(out, n, "%.*s", (int)len, b);
}

static int parse_gen(pctx *c, const cJSON *g, const char *f, twc_gen *gen)
{
  static const char *const KEYS[] = {"count", "rough_rms", "wavelength", "slope", "speed",
                                     "bumps", "bump_height", "bump_radius", NULL};
  twc_range bumps;
  if (!cJSON_IsObject(g)) {
    fail(c, TWB_EPARSE, f, "must be an object");
    return c->rc;
  }
  if (!known_keys(c, g, f, KEYS))
    return c->rc;
  gen->count = whole(c, g, f, "count", 1, 100000, 0);
  if (gen->count == 0 && c->rc == 0)
    fail(c, TWB_EPARSE, f, "needs \"count\" (instances to draw, >= 1)");
  range(c, g, f, "rough_rms", TWB_LENGTH, 0.0, 0.5, (twc_range){0, 0}, &gen->rough_rms);
  range(c, g, f, "wavelength", TWB_LENGTH, 0.5, 50.0, (twc_range){3, 3}, &gen->wavelength);
  range(c, g, f, "slope", TWB_ANGLE, 0.0, 0.8, (twc_range){0, 0}, &gen->slope);
  range(c, g, f, "speed", TWB_SPEED, 0.0, 10.0, (twc_range){2, 2}, &gen->speed);
  range(c, g, f, "bumps", -1, 0, 8, (twc_range){0, 0}, &bumps);
  range(c, g, f, "bump_height", TWB_LENGTH, -1.0, 1.0, (twc_range){0.2, 0.2}, &gen->bump_height);
  range(c, g, f, "bump_radius", TWB_LENGTH, 0.1, 3.0, (twc_range){0.6, 0.6}, &gen->bump_radius);
  gen->bumps_lo = (int)bumps.lo;
  gen->bumps_hi = (int)bumps.hi;
  if (bumps.lo != floor(bumps.lo) || bumps.hi != floor(bumps.hi))
    fail(c, TWB_EPARSE, f, "bumps must be whole numbers");
  return c->rc;
}

static int parse_scen(pctx *c, const cJSON *o, int i, twc_scen *sc)
{
  static const char *const KEYS[] = {"file", "generate", "comment", NULL};
  const cJSON *file = cJSON_GetObjectItemCaseSensitive(o, "file"), *gen;
  char f[64], sub[80], msg[512];
  twp_scenario *tmp;
  snprintf(f, sizeof f, "scenarios[%d]", i);
  if (!cJSON_IsObject(o) || !known_keys(c, o, f, KEYS))
    return fail(c, TWB_EPARSE, f, "must be an object {\"file\": ..., \"generate\": {...}}");
  if (!cJSON_IsString(file)) {
    snprintf(sub, sizeof sub, "%s.file", f);
    return fail(c, TWB_EPARSE, sub, "missing (a scenario file path)");
  }
  resolve(c->path, file->valuestring, sc->path, sizeof sc->path);
  label_of(sc->path, sc->label, sizeof sc->label);
  if ((gen = cJSON_GetObjectItemCaseSensitive(o, "generate")) != NULL) {
    snprintf(sub, sizeof sub, "%s.generate", f);
    parse_gen(c, gen, sub, &sc->gen);
  }
  if (c->rc != 0 || (tmp = malloc(sizeof *tmp)) == NULL)
    return c->rc ? c->rc : fail(c, TWB_ENOMEM, f, "out of memory");
  if (twp_scenario_load(sc->path, NULL, tmp, msg, sizeof msg) != 0) {
    snprintf(sub, sizeof sub, "%s.file", f);
    fail(c, TWB_EPARSE, sub, "%s", msg);
  } else {
    sc->tyres_slide = twp_tyre_slides(&tmp->tyre);
    sc->tyre_damping = tmp->tyre.damping;
  }
  free(tmp);
  return c->rc;
}

/* ------------------------------------------------------------ faults */

static int kind_of(const char *name)
{
  if (strcmp(name, "none") == 0)
    return TWC_NOFAULT;
  for (int k = 0; k < TWP_FAULT_KINDS; k++)
    if (strcmp(name, twp_fault_name(k)) == 0)
      return k;
  return -2;
}

static int is_sensor(int kind)
{
  return kind == TWP_FAULT_SENSOR_BIAS || kind == TWP_FAULT_SENSOR_NOISE || kind == TWP_FAULT_SENSOR_FREEZE;
}

/* The quantity kind of a magnitude (-1 plain), or -2 when the kind has none. */
static int mag_kind(const twc_fault *ft)
{
  static const int SENS[TWP_SENS_KINDS] = {TWB_ANGULAR_RATE, TWB_ACCEL, TWB_ANGLE, TWB_ANGLE, TWB_ANGLE};
  switch (ft->kind) {
  case TWP_FAULT_SENSOR_BIAS:
  case TWP_FAULT_SENSOR_NOISE: return SENS[ft->sensor];
  case TWP_FAULT_LEG_WEAKEN:
  case TWP_FAULT_TYRE_LOSS:
  case TWP_FAULT_DROP_SAMPLES: return -1;
  case TWP_FAULT_PAYLOAD_SHIFT: return TWB_MASS;
  case TWP_FAULT_DELAY_SAMPLES: return TWB_TIME;
  default: return -2;
  }
}

static int parse_sensor(pctx *c, const cJSON *o, const char *f, twc_fault *ft)
{
  const cJSON *s = cJSON_GetObjectItemCaseSensitive(o, "sensor");
  char sub[96];
  snprintf(sub, sizeof sub, "%s.sensor", f);
  ft->sensor = -1;
  for (int k = 0; cJSON_IsString(s) && k < TWP_SENS_KINDS; k++)
    if (strcmp(s->valuestring, twp_sensor_name(k)) == 0)
      ft->sensor = k;
  if (ft->sensor < 0)
    fail(c, TWB_EPARSE, sub, "missing or unknown (gyro, accel, attitude, leg_angle, artic_angle)");
  ft->index = whole(c, o, f, "index", -1, 3, -1);
  return c->rc;
}

/* What the fault acts on: the sensor and its index, the leg or wheel, the payload's place. */
static int parse_target(pctx *c, const cJSON *o, const char *f, twc_fault *ft)
{
  char msg[256], sub[96];
  int leg = ft->kind == TWP_FAULT_LEG_STALL || ft->kind == TWP_FAULT_LEG_WEAKEN || ft->kind == TWP_FAULT_LEG_COLLAPSE;
  ft->sensor = ft->index = -1;
  if (is_sensor(ft->kind))
    parse_sensor(c, o, f, ft);
  else if (leg || ft->kind == TWP_FAULT_TYRE_LOSS) {
    const char *key = leg ? "leg" : "wheel";
    if (cJSON_GetObjectItemCaseSensitive(o, key) == NULL) {
      snprintf(sub, sizeof sub, "%s.%s", f, key);
      return fail(c, TWB_EPARSE, sub, "missing (0..3)");
    }
    ft->index = whole(c, o, f, key, 0, 3, 0);
  } else if (ft->kind == TWP_FAULT_PAYLOAD_SHIFT) {
    snprintf(sub, sizeof sub, "%s.pos", f);
    qty(c, twb_quantity_vec3(cJSON_GetObjectItemCaseSensitive(o, "pos"), sub, TWB_LENGTH, -20, 20, ft->pos, msg,
                             sizeof msg),
        msg);
  }
  return c->rc;
}

static int parse_magnitudes(pctx *c, const cJSON *o, const char *f, twc_fault *ft)
{
  const cJSON *m = cJSON_GetObjectItemCaseSensitive(o, "magnitudes");
  int kind = mag_kind(ft);
  double hi = kind == -1 ? 1.0 : INFINITY;
  char sub[96];
  snprintf(sub, sizeof sub, "%s.magnitudes", f);
  ft->n_mag = 1;
  ft->mag[0] = NAN;
  if (kind == -2 || ft->kind == TWC_NOFAULT) {
    if (m != NULL)
      fail(c, TWB_EPARSE, sub, "the kind %s has no magnitude", twc_fault_name(ft->kind));
    return c->rc;
  }
  if (m == NULL)
    return fail(c, TWB_EPARSE, sub, "missing");
  ft->n_mag = values(c, m, sub, kind, 0.0, hi, ft->mag);
  return c->rc;
}

static int parse_timing(pctx *c, const cJSON *o, const char *f, twc_fault *ft)
{
  const cJSON *on = cJSON_GetObjectItemCaseSensitive(o, "onsets"), *d = cJSON_GetObjectItemCaseSensitive(o, "duration");
  char sub[96], msg[256];
  ft->n_onset = 1;
  ft->onset[0] = NAN;
  ft->duration = INFINITY;
  if (ft->kind == TWC_NOFAULT)
    return c->rc;
  snprintf(sub, sizeof sub, "%s.onsets", f);
  if (on == NULL)
    return fail(c, TWB_EPARSE, sub, "missing ([[t, ...], \"s\"])");
  ft->n_onset = values(c, on, sub, TWB_TIME, 0.0, 1e6, ft->onset);
  snprintf(sub, sizeof sub, "%s.duration", f);
  if (d != NULL)
    qty(c, twb_quantity_scalar(d, sub, TWB_TIME, 1e-3, 1e6, &ft->duration, msg, sizeof msg), msg);
  return c->rc;
}

static int parse_fault(pctx *c, const cJSON *o, int i, twc_fault *ft)
{
  static const char *const KEYS[] = {"kind", "sensor", "index", "leg", "wheel", "pos", "magnitudes",
                                     "onsets", "duration", "comment", NULL};
  const cJSON *k = cJSON_GetObjectItemCaseSensitive(o, "kind");
  char f[64], sub[80];
  snprintf(f, sizeof f, "faults[%d]", i);
  snprintf(sub, sizeof sub, "%s.kind", f);
  if (!cJSON_IsObject(o))
    return fail(c, TWB_EPARSE, f, "must be an object");
  if (!known_keys(c, o, f, KEYS))
    return c->rc;
  if (!cJSON_IsString(k))
    return fail(c, TWB_EPARSE, sub, "missing (none or a fault kind of docs/faults.md)");
  if ((ft->kind = kind_of(k->valuestring)) == -2)
    return fail(c, TWB_EPARSE, sub, "unknown fault kind \"%s\" (none or one of docs/faults.md)", k->valuestring);
  parse_target(c, o, f, ft);
  if (c->rc == 0)
    parse_magnitudes(c, o, f, ft);
  if (c->rc == 0)
    parse_timing(c, o, f, ft);
  return c->rc;
}

/* ------------------------------------------------------------ sweep */

typedef struct sweep_param {
  const char *name;
  int kind;      /* twb_kind, -1 plain (J) */
  size_t offset; /* into twmon_config */
} sweep_param;

static const sweep_param SWEEP[] = {
  {"div_angle", TWB_ANGLE, offsetof(twmon_config, div_angle)},
  {"div_rate", TWB_ANGULAR_RATE, offsetof(twmon_config, div_rate)},
  {"div_time", TWB_TIME, offsetof(twmon_config, div_time)},
  {"div_tau", TWB_TIME, offsetof(twmon_config, div_tau)},
  {"div_impact", -1, offsetof(twmon_config, div_impact)}, /* m/s^3 */
  {"dem_warn", -1, offsetof(twmon_config, dem_warn)},
  {"tip_horizon", TWB_TIME, offsetof(twmon_config, tip_horizon)},
  {"stale_plant", TWB_TIME, offsetof(twmon_config, stale_plant)},
};
#define N_SWEEP (int)(sizeof SWEEP / sizeof SWEEP[0])

const char *twc_sweep_name(int i)
{
  return i >= 0 && i < N_SWEEP ? SWEEP[i].name : NULL;
}

void twc_sweep_apply(const twc_sweep *sw, double v, twmon_config *cfg)
{
  if (sw->param >= 0 && sw->param < N_SWEEP)
    *(double *)(void *)((char *)cfg + SWEEP[sw->param].offset) = v;
}

static int parse_sweep(pctx *c, const cJSON *o, twc_sweep *sw)
{
  static const char *const KEYS[] = {"param", "values", "comment", NULL};
  const cJSON *p = cJSON_GetObjectItemCaseSensitive(o, "param");
  char msg[256];
  sw->param = -1;
  if (!cJSON_IsObject(o) || !known_keys(c, o, "sweep", KEYS))
    return fail(c, TWB_EPARSE, "sweep", "must be an object {\"param\": ..., \"values\": ...}");
  for (int i = 0; cJSON_IsString(p) && i < N_SWEEP; i++)
    if (strcmp(p->valuestring, SWEEP[i].name) == 0)
      sw->param = i;
  if (sw->param < 0)
    return fail(c, TWB_EPARSE, "sweep.param", "missing or unknown (div_angle, div_rate, div_time, div_tau, "
                                              "div_impact, dem_warn, tip_horizon, stale_plant)");
  sw->n = values(c, cJSON_GetObjectItemCaseSensitive(o, "values"), "sweep.values", SWEEP[sw->param].kind, 0.0,
                 INFINITY, sw->value);
  for (int i = 0; i < sw->n && c->rc == 0; i++) {
    twmon_config cfg = twmon_config_default();
    twc_sweep_apply(sw, sw->value[i], &cfg);
    if (twmon_config_check(&cfg, msg, sizeof msg) != 0)
      fail(c, TWB_EPHYS, "sweep.values", "%g: %s", sw->value[i], msg);
  }
  return c->rc;
}

/* ------------------------------------------------------------ dds mode: hosts, network, process */

static int host_name_ok(const char *n)
{
  size_t len = strlen(n);
  if (len < 1 || len >= TWC_HOST_NAME_MAX)
    return 0;
  for (const char *p = n; *p; p++)
    if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || *p == '_' ||
          *p == '-'))
      return 0;
  return 1;
}

static int host_index(const twc_spec *s, const char *name)
{
  for (int i = 0; i < s->n_host; i++)
    if (strcmp(s->host[i].name, name) == 0)
      return i;
  return -1;
}

static int parse_host(pctx *c, const cJSON *o, int i, twc_spec *s)
{
  static const char *const KEYS[] = {"name", "role", "vehicles", "comment", NULL};
  static const char *const ROLE[] = {"plant", "twin", "monitor"};
  const cJSON *name = cJSON_GetObjectItemCaseSensitive(o, "name"), *role = cJSON_GetObjectItemCaseSensitive(o, "role");
  twc_host *h = &s->host[i];
  char f[32], sub[48];
  snprintf(f, sizeof f, "hosts[%d]", i);
  if (!cJSON_IsObject(o))
    return fail(c, TWB_EPARSE, f, "must be an object {\"name\": ..., \"role\": ...}");
  if (!known_keys(c, o, f, KEYS))
    return c->rc;
  snprintf(sub, sizeof sub, "%s.name", f);
  if (!cJSON_IsString(name) || !host_name_ok(name->valuestring))
    return fail(c, TWB_EPARSE, sub, "missing or not a host name (1 to %d of A-Z a-z 0-9 _ -)", TWC_HOST_NAME_MAX - 1);
  if (host_index(s, name->valuestring) >= 0)
    return fail(c, TWB_EPARSE, sub, "host '%s' named twice", name->valuestring);
  snprintf(h->name, sizeof h->name, "%s", name->valuestring);
  h->role = -1;
  for (int k = 0; k < 3 && cJSON_IsString(role); k++)
    if (strcmp(role->valuestring, ROLE[k]) == 0)
      h->role = k;
  snprintf(sub, sizeof sub, "%s.role", f);
  if (h->role < 0)
    return fail(c, TWB_EPARSE, sub, "missing or unknown (plant, twin or monitor)");
  h->vehicles = whole(c, o, f, "vehicles", 1, TWC_MAX_VEHICLES, 0);
  snprintf(sub, sizeof sub, "%s.vehicles", f);
  if (c->rc == 0 && (h->role == TWC_ROLE_PLANT) != (h->vehicles > 0))
    return fail(c, TWB_EPARSE, sub, h->role == TWC_ROLE_PLANT ? "missing (the plant host's fleet, 1 to %d)"
                                                              : "only a plant host has vehicles",
                TWC_MAX_VEHICLES);
  return c->rc;
}

/* Hosts: one twin, one monitor, at least one plant; vehicle ids in host order from 1. */
static int parse_hosts(pctx *c, const cJSON *hs, twc_spec *s)
{
  int count[3] = {0, 0, 0};
  uint32_t next = 1;
  if (!cJSON_IsArray(hs) || cJSON_GetArraySize(hs) < 3 || cJSON_GetArraySize(hs) > TWC_MAX_HOSTS)
    return fail(c, TWB_EPARSE, "hosts", "must be a list of 3 to %d hosts", TWC_MAX_HOSTS);
  for (int i = 0; c->rc == 0 && i < cJSON_GetArraySize(hs); i++, s->n_host++)
    if (parse_host(c, cJSON_GetArrayItem(hs, i), i, s) == 0) {
      twc_host *h = &s->host[i];
      count[h->role]++;
      h->first_id = h->role == TWC_ROLE_PLANT ? next : 0;
      next += (uint32_t)h->vehicles;
    }
  if (c->rc == 0 && (count[TWC_ROLE_PLANT] < 1 || count[TWC_ROLE_TWIN] != 1 || count[TWC_ROLE_MONITOR] != 1))
    return fail(c, TWB_EPARSE, "hosts", "needs one or more plant hosts, one twin host and one monitor host");
  if (c->rc == 0 && next - 1 > TWC_MAX_VEHICLES)
    return fail(c, TWB_EPARSE, "hosts", "%u vehicles in all, more than %d", (unsigned)(next - 1), TWC_MAX_VEHICLES);
  return c->rc;
}

/* "at" (>= 0) and "duration" (> 0, default INFINITY) of a disturbance. */
static void parse_when(pctx *c, const cJSON *o, const char *f, twc_dist *d)
{
  const cJSON *at = cJSON_GetObjectItemCaseSensitive(o, "at"), *du = cJSON_GetObjectItemCaseSensitive(o, "duration");
  char sub[48], msg[256];
  snprintf(sub, sizeof sub, "%s.at", f);
  if (at == NULL) {
    fail(c, TWB_EPARSE, sub, "missing ([t, \"s\"] after the plants' start)");
    return;
  }
  qty(c, twb_quantity_scalar(at, sub, TWB_TIME, 0.0, 1e6, &d->at, msg, sizeof msg), msg);
  d->duration = INFINITY;
  snprintf(sub, sizeof sub, "%s.duration", f);
  if (du != NULL)
    qty(c, twb_quantity_scalar(du, sub, TWB_TIME, 1e-3, 1e6, &d->duration, msg, sizeof msg), msg);
}

static int parse_net(pctx *c, const cJSON *o, int i, twc_spec *s, twc_dist *d)
{
  static const char *const KEYS[] = {"host", "loss_percent", "at", "duration", "comment", NULL};
  const cJSON *h = cJSON_GetObjectItemCaseSensitive(o, "host");
  char f[32], sub[48], msg[256];
  snprintf(f, sizeof f, "network[%d]", i);
  if (!cJSON_IsObject(o))
    return fail(c, TWB_EPARSE, f, "must be an object {\"host\": ..., \"loss_percent\": ..., \"at\": ...}");
  if (!known_keys(c, o, f, KEYS))
    return c->rc;
  d->kind = TWC_DIST_NET;
  d->target = -1;
  snprintf(sub, sizeof sub, "%s.host", f);
  if (s->n_host == 0)
    return fail(c, TWB_EPARSE, sub, "a network fault needs \"hosts\" (network namespaces)");
  if (!cJSON_IsString(h) || (d->host = host_index(s, h->valuestring)) < 0)
    return fail(c, TWB_EPARSE, sub, "missing or not one of hosts[].name%s%s%s", cJSON_IsString(h) ? " ('" : "",
                cJSON_IsString(h) ? h->valuestring : "", cJSON_IsString(h) ? "')" : "");
  snprintf(sub, sizeof sub, "%s.loss_percent", f);
  if (!qty(c, twb_quantity_number(cJSON_GetObjectItemCaseSensitive(o, "loss_percent"), sub, 0.0, 100.0, &d->loss,
                                  msg, sizeof msg),
           msg))
    return c->rc;
  parse_when(c, o, f, d);
  return c->rc;
}

static int parse_proc(pctx *c, const cJSON *o, int i, twc_dist *d)
{
  static const char *const KEYS[] = {"target", "signal", "at", "duration", "comment", NULL};
  const cJSON *t = cJSON_GetObjectItemCaseSensitive(o, "target"), *sg = cJSON_GetObjectItemCaseSensitive(o, "signal");
  char f[32], sub[48];
  snprintf(f, sizeof f, "process[%d]", i);
  if (!cJSON_IsObject(o))
    return fail(c, TWB_EPARSE, f, "must be an object {\"target\": ..., \"signal\": ..., \"at\": ...}");
  if (!known_keys(c, o, f, KEYS))
    return c->rc;
  d->host = -1;
  d->target = !cJSON_IsString(t) ? -1 : strcmp(t->valuestring, "twin") == 0 ? TWC_ROLE_TWIN
                                   : strcmp(t->valuestring, "monitor") == 0 ? TWC_ROLE_MONITOR : -1;
  snprintf(sub, sizeof sub, "%s.target", f);
  if (d->target < 0)
    return fail(c, TWB_EPARSE, sub, "missing or unknown (twin or monitor)");
  d->kind = !cJSON_IsString(sg) ? -1 : strcmp(sg->valuestring, "KILL") == 0 ? TWC_DIST_KILL
                                     : strcmp(sg->valuestring, "STOP") == 0 ? TWC_DIST_STOP : -1;
  snprintf(sub, sizeof sub, "%s.signal", f);
  if (d->kind < 0)
    return fail(c, TWB_EPARSE, sub, "missing or unknown (KILL or STOP)");
  parse_when(c, o, f, d);
  return c->rc;
}

static int parse_dds(pctx *c, const cJSON *doc, twc_spec *s)
{
  const cJSON *hs = cJSON_GetObjectItemCaseSensitive(doc, "hosts"),
              *net = cJSON_GetObjectItemCaseSensitive(doc, "network"),
              *pr = cJSON_GetObjectItemCaseSensitive(doc, "process"),
              *base = cJSON_GetObjectItemCaseSensitive(doc, "baseline");
  int nn = cJSON_GetArraySize(net), np = cJSON_GetArraySize(pr);
  s->dds_only = hs != NULL || net != NULL || pr != NULL;
  if (hs != NULL && parse_hosts(c, hs, s) != 0)
    return c->rc;
  if (net != NULL && (!cJSON_IsArray(net) || nn < 1))
    return fail(c, TWB_EPARSE, "network", "must be a list of network faults");
  if (pr != NULL && (!cJSON_IsArray(pr) || np < 1))
    return fail(c, TWB_EPARSE, "process", "must be a list of process faults");
  if (nn + np > TWC_MAX_DIST)
    return fail(c, TWB_EPARSE, "network", "%d network and process faults, more than %d", nn + np, TWC_MAX_DIST);
  for (int i = 0; c->rc == 0 && i < nn; i++, s->n_dist++)
    parse_net(c, cJSON_GetArrayItem(net, i), i, s, &s->dist[s->n_dist]);
  for (int i = 0; c->rc == 0 && i < np; i++, s->n_dist++)
    parse_proc(c, cJSON_GetArrayItem(pr, i), i, &s->dist[s->n_dist]);
  if (c->rc == 0 && base != NULL && !cJSON_IsBool(base))
    return fail(c, TWB_EPARSE, "baseline", "must be true or false");
  s->baseline = cJSON_IsTrue(base);
  return c->rc;
}

int twc_dist_first(const twc_spec *s)
{
  return s->n_dist == 0 || s->baseline ? -1 : 0;
}

int twc_spec_check_mode(const twc_spec *s, int dds, char *err, size_t errlen)
{
  if (!dds && s->dds_only) {
    snprintf(err, errlen, "%s: field '%s': a dds-mode field (run it with --mode dds)", s->path,
             s->n_host > 0 ? "hosts" : s->n_dist > 0 && s->dist[0].kind == TWC_DIST_NET ? "network" : "process");
    return TWB_EINVAL;
  }
  return 0;
}

void twc_dist_label(const twc_spec *s, int d, char *buf, size_t len)
{
  const twc_dist *x = d >= 0 && d < s->n_dist ? &s->dist[d] : NULL;
  if (x == NULL)
    snprintf(buf, len, "none");
  else if (x->kind == TWC_DIST_NET && x->loss >= 100.0)
    snprintf(buf, len, "partition %s", s->host[x->host].name);
  else if (x->kind == TWC_DIST_NET)
    snprintf(buf, len, "loss %g%% %s", x->loss, s->host[x->host].name);
  else
    snprintf(buf, len, "%s %s", x->kind == TWC_DIST_KILL ? "KILL" : "STOP",
             x->target == TWC_ROLE_TWIN ? "twin" : "monitor");
}

/* ------------------------------------------------------------ file */

static int parse_top(pctx *c, const cJSON *doc, twc_spec *s)
{
  static const char *const KEYS[] = {"name", "comment", "seed", "repeat", "duration", "scenarios", "faults",
                                     "sweep", "hosts", "network", "process", "baseline", NULL};
  const cJSON *name = cJSON_GetObjectItemCaseSensitive(doc, "name"), *it, *sc, *fl;
  char msg[256];
  double seed = 1;
  if (!known_keys(c, doc, "", KEYS))
    return c->rc;
  label_of(c->path, s->name, sizeof s->name);
  if (cJSON_IsString(name))
    snprintf(s->name, sizeof s->name, "%s", name->valuestring);
  if ((it = cJSON_GetObjectItemCaseSensitive(doc, "seed")) != NULL)
    qty(c, twb_quantity_number(it, "seed", 0, 9007199254740991.0, &seed, msg, sizeof msg), msg);
  s->seed = (uint64_t)seed;
  s->repeat = whole(c, doc, "", "repeat", 1, 10000, 1);
  if ((it = cJSON_GetObjectItemCaseSensitive(doc, "duration")) != NULL)
    qty(c, twb_quantity_scalar(it, "duration", TWB_TIME, 0.01, 1e6, &s->duration, msg, sizeof msg), msg);
  sc = cJSON_GetObjectItemCaseSensitive(doc, "scenarios");
  fl = cJSON_GetObjectItemCaseSensitive(doc, "faults");
  if (c->rc == 0 && (!cJSON_IsArray(sc) || cJSON_GetArraySize(sc) < 1 || cJSON_GetArraySize(sc) > TWC_MAX_SCEN))
    return fail(c, TWB_EPARSE, "scenarios", "missing (a list of 1 to %d scenarios)", TWC_MAX_SCEN);
  if (c->rc == 0 && (!cJSON_IsArray(fl) || cJSON_GetArraySize(fl) < 1 || cJSON_GetArraySize(fl) > TWC_MAX_FAULTS))
    return fail(c, TWB_EPARSE, "faults", "missing (a list of 1 to %d faults; {\"kind\": \"none\"} for none)",
                TWC_MAX_FAULTS);
  for (int i = 0; c->rc == 0 && i < cJSON_GetArraySize(sc); i++, s->n_scen++)
    parse_scen(c, cJSON_GetArrayItem(sc, i), i, &s->scen[i]);
  for (int i = 0; c->rc == 0 && i < cJSON_GetArraySize(fl); i++, s->n_fault++)
    parse_fault(c, cJSON_GetArrayItem(fl, i), i, &s->fault[i]);
  s->sweep.param = -1;
  if (c->rc == 0 && (it = cJSON_GetObjectItemCaseSensitive(doc, "sweep")) != NULL)
    parse_sweep(c, it, &s->sweep);
  if (c->rc == 0)
    parse_dds(c, doc, s);
  return c->rc;
}

static char *slurp(pctx *c, size_t *n)
{
  FILE *f = fopen(c->path, "rb");
  char *buf;
  if (f == NULL) {
    snprintf(c->err, c->errlen, "%s: %s", c->path, strerror(errno));
    c->rc = TWB_EIO;
    return NULL;
  }
  if ((buf = malloc(MAX_SPEC_BYTES + 1)) != NULL)
    *n = fread(buf, 1, MAX_SPEC_BYTES + 1, f);
  fclose(f);
  if (buf == NULL || *n > MAX_SPEC_BYTES) {
    snprintf(c->err, c->errlen, "%s: %s", c->path, buf ? "larger than 1 MiB" : "out of memory");
    c->rc = buf ? TWB_EPARSE : TWB_ENOMEM;
    free(buf);
    return NULL;
  }
  return buf;
}

int twc_spec_load(const char *path, twc_spec *s, char *err, size_t errlen)
{
  pctx c = {path, err, errlen, 0};
  size_t n = 0;
  char *buf;
  int rc;
  memset(s, 0, sizeof *s);
  snprintf(s->path, sizeof s->path, "%s", path);
  if ((buf = slurp(&c, &n)) == NULL)
    return c.rc;
  rc = twc_spec_parse(buf, n, path, s, err, errlen);
  free(buf);
  return rc;
}

int twc_spec_parse(const char *text, size_t len, const char *path, twc_spec *s, char *err, size_t errlen)
{
  pctx c = {path, err, errlen, 0};
  cJSON *doc;
  memset(s, 0, sizeof *s);
  snprintf(s->path, sizeof s->path, "%s", path);
  doc = cJSON_ParseWithLength(text, len);
  if (!cJSON_IsObject(doc)) {
    snprintf(err, errlen, "%s: not a JSON object (a syntax error?)", path);
    cJSON_Delete(doc);
    return TWB_EPARSE;
  }
  parse_top(&c, doc, s);
  cJSON_Delete(doc);
  return c.rc;
}

const char *twc_fault_name(int kind)
{
  return kind == TWC_NOFAULT ? "none" : twp_fault_name(kind);
}
