/* twp_fault: fault onsets/ends, sensor corruption, sample drops and delays. */
#include "twp_fault.h"

#include <math.h>
#include <string.h>

#include "twb_math.h"

enum { PENDING = 0, ACTIVE = 1, OVER = 2 };

void twp_faults_init(twp_faults *f, const twp_scenario *s, uint32_t id)
{
  memset(f, 0, sizeof *f);
  f->s = s;
  twp_rng_seed(&f->rng, s->seed * 0x9E3779B97F4A7C15ull + id);
}

static int is_sensor_fault(int kind)
{
  return kind == TWP_FAULT_SENSOR_BIAS || kind == TWP_FAULT_SENSOR_NOISE || kind == TWP_FAULT_SENSOR_FREEZE;
}

/* Switches the plant side of fault ft on or off. */
static int plant_fault(twp_vehicle *v, const twp_fault *ft, int on)
{
  switch (ft->kind) {
  case TWP_FAULT_LEG_STALL:
    return twp_vehicle_leg_stall(v, ft->index, on);
  case TWP_FAULT_LEG_WEAKEN:
    return twp_vehicle_leg_force(v, ft->index, on ? ft->value : 1.0);
  case TWP_FAULT_LEG_COLLAPSE:
    return twp_vehicle_leg_force(v, ft->index, on ? 0.0 : 1.0);
  case TWP_FAULT_TYRE_LOSS:
    return twp_vehicle_tyre_factor(v, ft->index, on ? ft->value : 1.0);
  case TWP_FAULT_PAYLOAD_SHIFT:
    return twp_vehicle_payload(v, on ? ft->value : 0.0, ft->pos);
  default:
    return 0;
  }
}

static void add_event(twp_fault_event *ev, int max, int *n, int index, int start)
{
  if (*n < max)
    ev[(*n)++] = (twp_fault_event){index, start};
}

int twp_faults_update(twp_faults *f, twp_vehicle *v, double t, twp_fault_event *ev, int max, int *n)
{
  *n = 0;
  for (int i = 0; i < f->s->n_faults; i++) {
    const twp_fault *ft = &f->s->fault[i];
    int rc = 0;
    if (f->state[i] == PENDING && t >= ft->t) {
      f->state[i] = ACTIVE;
      f->capture[i] = 1;
      rc = plant_fault(v, ft, 1);
      add_event(ev, max, n, i, 1);
    } else if (f->state[i] == ACTIVE && t >= ft->t + ft->duration) {
      f->state[i] = OVER;
      rc = plant_fault(v, ft, 0);
      add_event(ev, max, n, i, 0);
    }
    if (rc != 0)
      return rc;
  }
  return 0;
}

uint32_t twp_faults_active(const twp_faults *f)
{
  uint32_t bits = 0;
  for (int i = 0; i < f->s->n_faults; i++)
    if (f->state[i] == ACTIVE)
      bits |= 1u << f->s->fault[i].kind;
  return bits;
}

/* q <- q (x) exp(rotation vector r / 2): a body-frame attitude error. */
static void rotate_quat(double q[4], const double r[3])
{
  double ang = twb_norm(r), s, d[4], o[4];
  if (ang == 0.0)
    return;
  s = sin(0.5 * ang) / ang;
  d[0] = cos(0.5 * ang);
  d[1] = r[0] * s;
  d[2] = r[1] * s;
  d[3] = r[2] * s;
  o[0] = q[0] * d[0] - q[1] * d[1] - q[2] * d[2] - q[3] * d[3];
  o[1] = q[0] * d[1] + q[1] * d[0] + q[2] * d[3] - q[3] * d[2];
  o[2] = q[0] * d[2] - q[1] * d[3] + q[2] * d[0] + q[3] * d[1];
  o[3] = q[0] * d[3] + q[1] * d[2] - q[2] * d[1] + q[3] * d[0];
  memcpy(q, o, sizeof o);
}

/* The error to add to component i of the sensor for fault ft. */
static double offset(twp_faults *f, const twp_fault *ft)
{
  return ft->kind == TWP_FAULT_SENSOR_NOISE ? ft->value * twp_rng_gauss(&f->rng) : ft->value;
}

static int hits(const twp_fault *ft, int i)
{
  return ft->index < 0 || ft->index == i;
}

static void corrupt(twp_faults *f, const twp_fault *ft, tiltwin_ChassisState *st)
{
  double r[3] = {0, 0, 0};
  for (int i = 0; i < 4; i++) {
    if (!hits(ft, i))
      continue;
    if (i < 3 && ft->sensor == TWP_SENS_GYRO)
      st->gyro[i] += offset(f, ft);
    else if (i < 3 && ft->sensor == TWP_SENS_ACCEL)
      st->accel[i] += offset(f, ft);
    else if (i < 3 && ft->sensor == TWP_SENS_ATTITUDE)
      r[i] = offset(f, ft);
    else if (ft->sensor == TWP_SENS_LEG_ANGLE)
      st->leg_angle[i] += offset(f, ft);
  }
  if (ft->sensor == TWP_SENS_ARTIC_ANGLE)
    st->artic_angle += offset(f, ft);
  if (ft->sensor == TWP_SENS_ATTITUDE)
    rotate_quat(st->att_q, r);
}

/* Where a freeze of this sensor keeps its values, and how many. */
static double *frozen_field(tiltwin_ChassisState *st, int sensor, int *n)
{
  static const int sizes[TWP_SENS_KINDS] = {3, 3, 4, 4, 1};
  double *fields[TWP_SENS_KINDS] = {st->gyro, st->accel, st->att_q, st->leg_angle, &st->artic_angle};
  *n = sizes[sensor];
  return fields[sensor];
}

static void freeze(twp_faults *f, int i, tiltwin_ChassisState *st)
{
  const twp_fault *ft = &f->s->fault[i];
  int n;
  double *field = frozen_field(st, ft->sensor, &n);
  if (f->capture[i]) {
    memcpy(f->frozen_vec[i], field, sizeof(double) * (size_t)n);
    f->capture[i] = 0;
  }
  for (int k = 0; k < n; k++) {
    int all = ft->sensor == TWP_SENS_ATTITUDE || ft->sensor == TWP_SENS_ARTIC_ANGLE;
    if (!all && !hits(ft, k))
      continue;
    field[k] = f->frozen_vec[i][k];
    if (ft->sensor == TWP_SENS_LEG_ANGLE)
      st->leg_rate[k] = 0.0;
  }
  if (ft->sensor == TWP_SENS_ARTIC_ANGLE)
    st->artic_rate = 0.0;
}

void twp_faults_apply(twp_faults *f, tiltwin_ChassisState *st)
{
  for (int i = 0; i < f->s->n_faults; i++) {
    const twp_fault *ft = &f->s->fault[i];
    if (f->state[i] != ACTIVE || !is_sensor_fault(ft->kind))
      continue;
    if (ft->kind == TWP_FAULT_SENSOR_FREEZE)
      freeze(f, i, st);
    else
      corrupt(f, ft, st);
  }
}

int twp_faults_drop(twp_faults *f)
{
  int drop = 0;
  for (int i = 0; i < f->s->n_faults; i++)
    if (f->state[i] == ACTIVE && f->s->fault[i].kind == TWP_FAULT_DROP_SAMPLES)
      drop |= twp_rng_uniform(&f->rng) < f->s->fault[i].value;
  return drop;
}

double twp_faults_delay(const twp_faults *f)
{
  double d = 0.0;
  for (int i = 0; i < f->s->n_faults; i++)
    if (f->state[i] == ACTIVE && f->s->fault[i].kind == TWP_FAULT_DELAY_SAMPLES)
      d = fmax(d, f->s->fault[i].value);
  return d;
}

double twp_faults_max_delay(const twp_scenario *s)
{
  double d = 0.0;
  for (int i = 0; i < s->n_faults; i++)
    if (s->fault[i].kind == TWP_FAULT_DELAY_SAMPLES)
      d = fmax(d, s->fault[i].value);
  return d;
}
