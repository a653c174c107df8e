/* twp_scenario_events: the "schedule" (actuator actions) and "faults"
 * sections of a scenario file, and the names of fault kinds and sensors. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twp_scenario_internal.h"

static const char *const fault_names[TWP_FAULT_KINDS] = {
  "sensor_bias", "sensor_noise", "sensor_freeze", "leg_stall", "leg_weaken",
  "leg_collapse", "tyre_loss", "payload_shift", "drop_samples", "delay_samples"};
static const char *const sensor_names[TWP_SENS_KINDS] = {"gyro", "accel", "attitude", "leg_angle", "artic_angle"};

/* Largest magnitude of an action's or a sensor fault's value (SI). */
#define MAX_VALUE 1e9

const char *twp_fault_name(int kind)
{
  return (kind >= 0 && kind < TWP_FAULT_KINDS) ? fault_names[kind] : "(unknown fault)";
}

const char *twp_sensor_name(int sensor)
{
  return (sensor >= 0 && sensor < TWP_SENS_KINDS) ? sensor_names[sensor] : "(none)";
}

/* When an action or fault starts and how long it lasts (INFINITY: on). */
static void parse_timing(twp__sctx *c, const cJSON *o, const char *p, double *t, double *duration)
{
  twp__sc_qty(c, o, p, "t", TWB_TIME, 0.0, 1e5, 1, 0, t);
  twp__sc_qty(c, o, p, "duration", TWB_TIME, 1e-6, 1e5, 0, INFINITY, duration);
}

/* "which" of a leg action: a side name or an array of leg indices. */
static unsigned parse_which(twp__sctx *c, const cJSON *o, const char *p, int tilting_side)
{
  static const char *const names[] = {"all", "left", "right", "front", "rear", "tilting", "other", NULL};
  static const unsigned masks[] = {0xF, 0x5, 0xA, 0x3, 0xC};
  const cJSON *w = cJSON_GetObjectItemCaseSensitive(o, "which");
  char f[96];
  unsigned m = 0;
  twp__sc_join(f, sizeof f, p, "which");
  if (cJSON_IsString(w)) {
    int i = twp__sc_pick(c, f, w->valuestring, names, 7);
    if (i < 0)
      return 0;
    if (i < 5)
      return masks[i];
    return ((i == 5) == (tilting_side > 0)) ? 0x5 : 0xA;
  }
  if (!cJSON_IsArray(w) || cJSON_GetArraySize(w) < 1) {
    twp__sc_fail(c, TWB_EPARSE, f, "must be a side (all, left, right, front, rear, tilting, other) or leg indices");
    return 0;
  }
  const cJSON *e;
  cJSON_ArrayForEach(e, w)
  {
    if (!cJSON_IsNumber(e) || e->valuedouble < 0 || e->valuedouble > 3 || e->valuedouble != (int)e->valuedouble) {
      twp__sc_fail(c, TWB_EPARSE, f, "leg indices must be integers 0..3 (FL, FR, RL, RR)");
      return 0;
    }
    m |= 1u << (int)e->valuedouble;
  }
  return m;
}

/* The kind of a mode's value: 1 with *kind set, 0 when the mode takes no
 * value, -1 when the mode does not apply to the target. */
static int mode_kind(int target, int mode, twb_kind *kind)
{
  static const twb_kind joint[] = {TWB_ANGLE, TWB_ANGLE, TWB_ANGULAR_RATE, TWB_ANGULAR_ACCEL};
  if (target != TWP_ACT_DRIVE) {
    if (mode < TWP_MODE_HOLD || mode > TWP_MODE_ACCEL)
      return -1;
    *kind = joint[mode];
    return mode != TWP_MODE_HOLD;
  }
  *kind = mode == TWP_MODE_SPEED ? TWB_SPEED : TWB_TORQUE;
  if (mode == TWP_MODE_SPEED || mode == TWP_MODE_TORQUE)
    return 1;
  return mode == TWP_MODE_COAST ? 0 : -1;
}

/* "toward": a steering action's value signed toward or away from the
 * tilting side. */
static void parse_toward(twp__sctx *c, const cJSON *o, const char *p, int tilting_side, twp_action *a)
{
  static const char *const toward[] = {"tilting", "away", NULL};
  const char *s = twp__sc_str(c, o, p, "toward", 0);
  char f[96];
  if (s == NULL)
    return;
  twp__sc_join(f, sizeof f, p, "toward");
  if (a->target != TWP_ACT_STEER)
    twp__sc_fail(c, TWB_EPARSE, f, "only steering has a direction toward or away from the tilting side");
  /* gamma > 0 turns the rear frame counter-clockwise (its tail to the
   * right), which turns the machine to the right: toward the left is gamma < 0. */
  else if (twp__sc_pick(c, f, s, toward, 2) >= 0)
    a->value = -fabs(a->value) * (strcmp(s, "tilting") == 0 ? tilting_side : -tilting_side);
}

static void parse_action(twp__sctx *c, const cJSON *o, const char *p, int tilting_side, twp_action *a)
{
  static const char *const keys[] = {"t", "duration", "actuator", "which", "mode", "value", "toward", "comment",
                                     NULL};
  static const char *const acts[] = {"legs", "steer", "drive", NULL};
  static const char *const modes[] = {"hold", "position", "rate", "accel", "speed", "torque", "coast", NULL};
  const char *s;
  char f[96];
  twb_kind kind = TWB_ANGLE;
  int takes;
  if (!cJSON_IsObject(o)) {
    twp__sc_fail(c, TWB_EPARSE, p, "must be an object");
    return;
  }
  twp__sc_keys(c, o, p, keys);
  parse_timing(c, o, p, &a->t, &a->duration);
  twp__sc_join(f, sizeof f, p, "actuator");
  s = twp__sc_str(c, o, p, "actuator", 1);
  a->target = s ? twp__sc_pick(c, f, s, acts, 3) : 0;
  twp__sc_join(f, sizeof f, p, "mode");
  s = twp__sc_str(c, o, p, "mode", 1);
  a->mode = s ? twp__sc_pick(c, f, s, modes, 7) : 0;
  if (c->rc != 0)
    return;
  if ((takes = mode_kind(a->target, a->mode, &kind)) < 0) {
    twp__sc_fail(c, TWB_EPARSE, f, "mode \"%s\" does not apply to actuator \"%s\"", modes[a->mode], acts[a->target]);
    return;
  }
  a->value = 0.0;
  if (takes)
    twp__sc_qty(c, o, p, "value", kind, -MAX_VALUE, MAX_VALUE, 1, 0.0, &a->value);
  a->mask = a->target == TWP_ACT_STEER ? 1u : a->target == TWP_ACT_DRIVE ? 0xFu : parse_which(c, o, p, tilting_side);
  parse_toward(c, o, p, tilting_side, a);
}

/* Parses the array d[key] into up to max entries, *n of them, calling
 * one(c, item, "key[i]", s, i) for each; errors name the entry. */
static void parse_list(twp__sctx *c, const cJSON *d, const char *key, const char *what, int max, int *n,
                       twp_scenario *s, void (*one)(twp__sctx *, const cJSON *, const char *, twp_scenario *, int))
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(d, key), *it;
  *n = 0;
  if (a == NULL)
    return;
  if (!cJSON_IsArray(a)) {
    twp__sc_fail(c, TWB_EPARSE, key, "must be an array of %s", what);
    return;
  }
  cJSON_ArrayForEach(it, a)
  {
    char p[48];
    snprintf(p, sizeof p, "%s[%d]", key, *n);
    if (*n == max) {
      twp__sc_fail(c, TWB_EPARSE, p, "more than %d %s", max, what);
      return;
    }
    one(c, it, p, s, (*n)++);
  }
}

static void one_action(twp__sctx *c, const cJSON *it, const char *p, twp_scenario *s, int i)
{
  parse_action(c, it, p, s->tilting_side, &s->action[i]);
}

void twp__sc_schedule(twp__sctx *c, const cJSON *d, twp_scenario *s)
{
  parse_list(c, d, "schedule", "actions", TWP_MAX_ACTIONS, &s->n_actions, s, one_action);
}

/* The sensor fault's fields: sensor, axis/leg index, value of its kind. */
static void parse_sensor_fault(twp__sctx *c, const cJSON *o, const char *p, twp_fault *ft)
{
  static const twb_kind kinds[TWP_SENS_KINDS] = {TWB_ANGULAR_RATE, TWB_ACCEL, TWB_ANGLE, TWB_ANGLE, TWB_ANGLE};
  static const int max_index[TWP_SENS_KINDS] = {2, 2, 2, 3, -1};
  const char *s = twp__sc_str(c, o, p, "sensor", 1);
  char f[96];
  double idx;
  twp__sc_join(f, sizeof f, p, "sensor");
  ft->sensor = s ? twp__sc_pick(c, f, s, sensor_names, TWP_SENS_KINDS) : 0;
  if (c->rc != 0)
    return;
  twp__sc_num(c, o, p, "index", -1, max_index[ft->sensor], 0, -1, &idx);
  ft->index = (int)idx;
  if (ft->kind != TWP_FAULT_SENSOR_FREEZE)
    twp__sc_qty(c, o, p, "value", kinds[ft->sensor], -MAX_VALUE, MAX_VALUE, 1, 0.0, &ft->value);
  if (ft->kind == TWP_FAULT_SENSOR_NOISE && ft->value < 0.0)
    twp__sc_fail(c, TWB_EPHYS, p, "a noise standard deviation must be >= 0");
}

static void parse_payload(twp__sctx *c, const cJSON *o, const char *p, twp_fault *ft)
{
  twp__sc_qty(c, o, p, "mass", TWB_MASS, 1.0, 1e5, 1, 0, &ft->value);
  twp__sc_array(c, o, p, "pos", TWB_LENGTH, 3, -20.0, 20.0, 1, ft->pos);
}

static void parse_fault_params(twp__sctx *c, const cJSON *o, const char *p, twp_fault *ft)
{
  double idx;
  switch (ft->kind) {
  case TWP_FAULT_SENSOR_BIAS:
  case TWP_FAULT_SENSOR_NOISE:
  case TWP_FAULT_SENSOR_FREEZE:
    parse_sensor_fault(c, o, p, ft);
    break;
  case TWP_FAULT_LEG_STALL:
  case TWP_FAULT_LEG_COLLAPSE:
  case TWP_FAULT_LEG_WEAKEN:
    twp__sc_num(c, o, p, "leg", 0, 3, 1, 0, &idx);
    ft->index = (int)idx;
    if (ft->kind == TWP_FAULT_LEG_WEAKEN)
      twp__sc_num(c, o, p, "factor", 0.0, 0.999, 1, 0, &ft->value);
    break;
  case TWP_FAULT_TYRE_LOSS:
    twp__sc_num(c, o, p, "wheel", 0, 3, 1, 0, &idx);
    ft->index = (int)idx;
    twp__sc_num(c, o, p, "factor", 0.01, 0.999, 1, 0, &ft->value);
    break;
  case TWP_FAULT_PAYLOAD_SHIFT:
    parse_payload(c, o, p, ft);
    break;
  case TWP_FAULT_DROP_SAMPLES:
    twp__sc_num(c, o, p, "probability", 0.0, 1.0, 1, 0, &ft->value);
    break;
  default:
    twp__sc_qty(c, o, p, "delay", TWB_TIME, 1e-3, 10.0, 1, 0, &ft->value);
    break;
  }
}

static void parse_fault(twp__sctx *c, const cJSON *o, const char *p, twp_fault *ft)
{
  static const char *const keys[] = {"t", "duration", "kind", "sensor", "index", "value", "leg", "wheel",
                                     "factor", "mass", "pos", "probability", "delay", "comment", NULL};
  const char *k;
  char f[96];
  if (!cJSON_IsObject(o)) {
    twp__sc_fail(c, TWB_EPARSE, p, "must be an object");
    return;
  }
  memset(ft, 0, sizeof *ft);
  ft->sensor = -1;
  ft->index = -1;
  twp__sc_keys(c, o, p, keys);
  parse_timing(c, o, p, &ft->t, &ft->duration);
  twp__sc_join(f, sizeof f, p, "kind");
  k = twp__sc_str(c, o, p, "kind", 1);
  ft->kind = k ? twp__sc_pick(c, f, k, fault_names, TWP_FAULT_KINDS) : 0;
  if (c->rc == 0)
    parse_fault_params(c, o, p, ft);
}

static void one_fault(twp__sctx *c, const cJSON *it, const char *p, twp_scenario *s, int i)
{
  parse_fault(c, it, p, &s->fault[i]);
}

void twp__sc_faults(twp__sctx *c, const cJSON *d, twp_scenario *s)
{
  parse_list(c, d, "faults", "faults", TWP_MAX_FAULTS, &s->n_faults, s, one_fault);
}
