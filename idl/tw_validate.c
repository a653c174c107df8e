/* tw_validate: plausibility checks for ChassisState and TwinEstimate samples. */
#include "tw_validate.h"

#include <math.h>
#include <stdio.h>

#include "tw_traj.h"
#include "twb_math.h"

static const char *const names[TW_VAL_COUNT] = {
  [TW_VAL_OK] = "ok",
  [TW_VAL_NONFINITE] = "nonfinite",
  [TW_VAL_QUATERNION] = "quaternion-norm",
  [TW_VAL_GYRO_RANGE] = "gyro-range",
  [TW_VAL_ACCEL_RANGE] = "accel-range",
  [TW_VAL_VEL_RANGE] = "velocity-range",
  [TW_VAL_ARTIC_RANGE] = "articulation-range",
  [TW_VAL_LEG_RANGE] = "leg-range",
  [TW_VAL_LENGTH_RANGE] = "leg-length-range",
  [TW_VAL_WHEEL_RANGE] = "wheel-speed-range",
  [TW_VAL_FORCE_RANGE] = "force-range",
  [TW_VAL_TIME_NEGATIVE] = "time-negative",
  [TW_VAL_TIME_BACKWARDS] = "time-backwards",
  [TW_VAL_TIME_REPEATED] = "time-repeated",
  [TW_VAL_AXIS_NORM] = "axis-norm",
  [TW_VAL_HORIZON_NEGATIVE] = "horizon-negative",
  [TW_VAL_TRAJ_LENGTH] = "trajectory-length",
  [TW_VAL_TRAJ_POINT] = "trajectory-point",
  [TW_VAL_TRAJ_ORDER] = "trajectory-order",
  [TW_VAL_STATUS] = "status",
  [TW_VAL_DRIVE_RANGE] = "drive-torque-range",
  [TW_VAL_TIME_JUMP] = "time-jump",
  [TW_VAL_TIME_AHEAD] = "time-ahead",
};

const char *tw_val_name(tw_val_result r)
{
  return (r >= 0 && r < TW_VAL_COUNT) ? names[r] : "unknown";
}

tw_val_limits tw_val_limits_default(void)
{
  tw_val_limits l = {
    .quat_norm_tol = 1e-3,
    .max_gyro = 34.9,        /* 2000 deg/s, a common MEMS IMU full scale */
    .max_accel = 156.9,      /* 16 g full scale */
    .max_speed = 15.0,       /* harvesters drive below 25 km/h; margin for slides */
    .max_artic = 0.9,        /* +-44 deg articulation stops, plus margin */
    .max_artic_rate = 2.0,   /* rad/s */
    .max_leg = 1.2,          /* rad, beyond the swing stops */
    .max_leg_rate = 3.0,     /* rad/s */
    .max_leg_length = 5.0,   /* m */
    .max_wheel = 60.0,       /* rad/s: 40 m/s at a 0.66 m tyre radius */
    .max_force = 5.0e6,      /* N: 25 MPa on a 0.5 m bore, far above any cylinder here */
    .max_drive_torque = 1.0e5, /* N m: 4 x the 25 kN m hub drives of config/chassis/ecolog570d.json */
    .axis_norm_tol = 1e-3,
    .max_time_jump = 5.0,    /* s: 500 samples at 100 Hz that the receiver's clock did not see pass */
    .max_time_lead = 1.0,    /* s: well above latency jitter and a receiver's stalls; a sample
                                accepted this far ahead costs at most this much of later data */
    .time_resync = 1.0,      /* s: a clock that really moved loses about this much data */
  };
  return l;
}

typedef struct field_ref {
  const char *name;
  const double *v;
  size_t n;
} field_ref;

static tw_val_result fail(tw_val_result r, char *d, size_t dn, const char *field, size_t k, double v,
                          double lim)
{
  if (d != NULL)
    snprintf(d, dn, "%s: %s[%zu] = %g (limit %g)", tw_val_name(r), field, k, v, lim);
  return r;
}

static tw_val_result fail_nonfinite(char *d, size_t dn, const char *field, size_t k, double v)
{
  if (d != NULL)
    snprintf(d, dn, "%s: %s[%zu] = %g", tw_val_name(TW_VAL_NONFINITE), field, k, v);
  return TW_VAL_NONFINITE;
}

/* Index into f of the first field with a non-finite element (that element's
 * index in *k), or n when all are finite. */
static size_t first_nonfinite(const field_ref *f, size_t n, size_t *k)
{
  for (size_t i = 0; i < n; i++)
    for (*k = 0; *k < f[i].n; (*k)++)
      if (!isfinite(f[i].v[*k]))
        return i;
  return n;
}

static tw_val_result check_finite(const tiltwin_ChassisState *s, char *d, size_t dn)
{
  const field_ref f[] = {
    {"att_q", s->att_q, 4},           {"gyro", s->gyro, 3},
    {"vel", s->vel, 3},               {"accel", s->accel, 3},
    {"artic_angle", &s->artic_angle, 1}, {"artic_rate", &s->artic_rate, 1},
    {"leg_angle", s->leg_angle, 4},   {"leg_rate", s->leg_rate, 4},
    {"leg_length", s->leg_length, 4}, {"wheel_speed", s->wheel_speed, 4},
    {"leg_cyl_force", s->leg_cyl_force, 4}, {"steer_torque", &s->steer_torque, 1},
    {"drive_torque", s->drive_torque, 4},
  };
  size_t n = sizeof f / sizeof f[0], k, i = first_nonfinite(f, n, &k);
  return i < n ? fail_nonfinite(d, dn, f[i].name, k, f[i].v[k]) : TW_VAL_OK;
}

/* First k with |v[k]| > lim (or v[k] <= 0 when positive is set), or n. */
static size_t first_out(const double *v, size_t n, double lim, int positive)
{
  for (size_t k = 0; k < n; k++)
    if (fabs(v[k]) > lim || (positive && v[k] <= 0.0))
      return k;
  return n;
}

typedef struct range_check {
  tw_val_result r;
  const char *name;
  const double *v;
  size_t n;
  double lim;
  int positive;
} range_check;

static tw_val_result check_ranges(const tiltwin_ChassisState *s, const tw_val_limits *l, char *d, size_t dn)
{
  const range_check c[] = {
    {TW_VAL_GYRO_RANGE, "gyro", s->gyro, 3, l->max_gyro, 0},
    {TW_VAL_ACCEL_RANGE, "accel", s->accel, 3, l->max_accel, 0},
    {TW_VAL_VEL_RANGE, "vel", s->vel, 3, l->max_speed, 0},
    {TW_VAL_ARTIC_RANGE, "artic_angle", &s->artic_angle, 1, l->max_artic, 0},
    {TW_VAL_ARTIC_RANGE, "artic_rate", &s->artic_rate, 1, l->max_artic_rate, 0},
    {TW_VAL_LEG_RANGE, "leg_angle", s->leg_angle, 4, l->max_leg, 0},
    {TW_VAL_LEG_RANGE, "leg_rate", s->leg_rate, 4, l->max_leg_rate, 0},
    {TW_VAL_LENGTH_RANGE, "leg_length", s->leg_length, 4, l->max_leg_length, 1},
    {TW_VAL_WHEEL_RANGE, "wheel_speed", s->wheel_speed, 4, l->max_wheel, 0},
    {TW_VAL_FORCE_RANGE, "leg_cyl_force", s->leg_cyl_force, 4, l->max_force, 0},
    {TW_VAL_FORCE_RANGE, "steer_torque", &s->steer_torque, 1, l->max_force, 0},
    {TW_VAL_DRIVE_RANGE, "drive_torque", s->drive_torque, 4, l->max_drive_torque, 0},
  };
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    size_t k = first_out(c[i].v, c[i].n, c[i].lim, c[i].positive);
    if (k < c[i].n)
      return fail(c[i].r, d, dn, c[i].name, k, c[i].v[k], c[i].lim);
  }
  return TW_VAL_OK;
}

/* ------------------------------------------------------------ time */

#define NONE TW_VAL_NO_CLOCK

void tw_val_clock_init(tw_val_clock *c)
{
  c->t_ns = INT64_MIN;
  c->rx_ns = c->lead_ns = c->bad_since_ns = NONE;
  c->cand_t_ns = INT64_MIN;
  c->cand_rx_ns = NONE;
  c->cand_n = 0;
}

/* Samples in a row on one timeline before a moved clock is taken: a
 * restarted source sends a hundred a second; garbage times jump about. */
#define RESYNC_SAMPLES 10
/* ns: how much faster than the receiver's clock a timeline may advance
 * between two of its samples (the default max_time_lead: latency jitter). */
#define CAND_SLACK_NS 1000000000LL

/* 1 when t_ns received at rx_ns continues the timeline of c's rejected samples. */
static int on_timeline(const tw_val_clock *c, int64_t t_ns, int64_t rx_ns)
{
  if (c->cand_n == 0 || rx_ns == NONE || c->cand_rx_ns == NONE || t_ns <= c->cand_t_ns)
    return 0;
  return (double)t_ns - (double)c->cand_t_ns <= (double)(rx_ns - c->cand_rx_ns) + (double)CAND_SLACK_NS;
}

/* Rejections that a clock which really moved (restarted, stepped, runs
 * fast) gives on every sample: they start the resync wait. */
static int moved_clock(tw_val_result r)
{
  return r == TW_VAL_TIME_BACKWARDS || r == TW_VAL_TIME_JUMP || r == TW_VAL_TIME_AHEAD;
}

void tw_val_clock_note(tw_val_clock *c, int64_t t_ns, int64_t rx_ns, tw_val_result r)
{
  if (rx_ns < 0)
    rx_ns = NONE;
  if (r == TW_VAL_OK) {
    int rebase = c->lead_ns == NONE || c->bad_since_ns != NONE;
    c->t_ns = t_ns;
    c->rx_ns = rx_ns;
    if (rx_ns == NONE)
      c->lead_ns = NONE;
    else if (rebase || t_ns - rx_ns > c->lead_ns) /* both >= 0: no overflow */
      c->lead_ns = t_ns - rx_ns;
    c->bad_since_ns = NONE;
    c->cand_n = 0;
  } else if (moved_clock(r)) {
    if (c->bad_since_ns == NONE)
      c->bad_since_ns = rx_ns;
    c->cand_n = on_timeline(c, t_ns, rx_ns) ? c->cand_n + 1 : 1;
    c->cand_t_ns = t_ns;
    c->cand_rx_ns = rx_ns;
  }
}

/* The time rule that t_ns, received at rx_ns, breaks after the accepted
 * samples of c, or TW_VAL_OK; *by (s) is the jump or the lead. A big jump
 * that the receiver's clock saw pass too is a vehicle back from silence. */
static tw_val_result time_rule(const tw_val_clock *c, int64_t t_ns, int64_t rx_ns, const tw_val_limits *l,
                               double *by)
{
  int clocked = rx_ns != NONE && c->rx_ns != NONE;
  if (t_ns < 0)
    return TW_VAL_TIME_NEGATIVE;
  if (c->t_ns == INT64_MIN)
    return TW_VAL_OK;
  if (t_ns < c->t_ns)
    return TW_VAL_TIME_BACKWARDS;
  if (t_ns == c->t_ns)
    return TW_VAL_TIME_REPEATED;
  *by = ((double)t_ns - (double)c->t_ns) * 1e-9; /* a caller's prev_t_ns may be negative: no int64 overflow */
  if (*by > l->max_time_jump && !(clocked && *by <= (double)(rx_ns - c->rx_ns) * 1e-9 + l->max_time_lead))
    return TW_VAL_TIME_JUMP;
  if (!clocked)
    return TW_VAL_OK;
  *by = ((double)t_ns - (double)rx_ns - (double)c->lead_ns) * 1e-9;
  return *by > l->max_time_lead ? TW_VAL_TIME_AHEAD : TW_VAL_OK;
}

static void describe_time(tw_val_result r, const char *field, int64_t t_ns, const tw_val_clock *c, double by,
                          const tw_val_limits *l, char *d, size_t dn)
{
  long long t = (long long)t_ns, prev = (long long)(c->t_ns == INT64_MIN ? 0 : c->t_ns);
  if (r == TW_VAL_TIME_JUMP)
    snprintf(d, dn, "%s: %s = %lld is %.3g s after %lld (limit %g s)", tw_val_name(r), field, t, by, prev,
             l->max_time_jump);
  else if (r == TW_VAL_TIME_AHEAD)
    snprintf(d, dn, "%s: %s = %lld runs %.3g s ahead of the receiver's clock (limit %g s)", tw_val_name(r), field,
             t, by, l->max_time_lead);
  else
    snprintf(d, dn, "%s: %s = %lld after %lld", tw_val_name(r), field, t, prev);
}

/* The time checks of a sample at t_ns received at rx_ns, with the resync:
 * a vehicle whose clock moved is taken again after time_resync of time
 * rejections, by a sample that continues the timeline the last
 * RESYNC_SAMPLES rejected ones followed (so a spray of garbage times, which
 * follows none, never moves the clock). */
static tw_val_result check_time(const tw_val_clock *c, int64_t t_ns, int64_t rx_ns, const tw_val_limits *l,
                                const char *field, char *d, size_t dn)
{
  double by = 0.0;
  tw_val_result r;
  if (rx_ns < 0)
    rx_ns = NONE;
  r = time_rule(c, t_ns, rx_ns, l, &by);
  if (moved_clock(r) && rx_ns != NONE && c->bad_since_ns != NONE &&
      (double)(rx_ns - c->bad_since_ns) * 1e-9 >= l->time_resync && c->cand_n >= RESYNC_SAMPLES &&
      on_timeline(c, t_ns, rx_ns))
    return TW_VAL_OK;
  if (r != TW_VAL_OK && d != NULL)
    describe_time(r, field, t_ns, c, by, l, d, dn);
  return r;
}

/* A clock that knows only the previous accepted time. */
static tw_val_clock clock_after(int64_t prev_t_ns)
{
  tw_val_clock c;
  tw_val_clock_init(&c);
  c.t_ns = prev_t_ns;
  return c;
}

static void clear_detail(char *d, size_t dn)
{
  if (d != NULL && dn > 0)
    d[0] = '\0';
}

/* ------------------------------------------------------------ ChassisState */

static tw_val_result check_status(const tiltwin_ChassisState *s, char *d, size_t dn)
{
  if (s->status == 0)
    return TW_VAL_OK;
  if (d != NULL)
    snprintf(d, dn, "%s: status = 0x%x (0: all valid)", tw_val_name(TW_VAL_STATUS), (unsigned)s->status);
  return TW_VAL_STATUS;
}

tw_val_result tw_validate_state_at(const tiltwin_ChassisState *s, const tw_val_limits *lim, const tw_val_clock *c,
                                   int64_t rx_ns, char *detail, size_t detail_len)
{
  tw_val_result r;
  double qn;
  if ((r = check_status(s, detail, detail_len)) != TW_VAL_OK || (r = check_finite(s, detail, detail_len)) != TW_VAL_OK)
    return r;
  qn = sqrt(s->att_q[0] * s->att_q[0] + s->att_q[1] * s->att_q[1] + s->att_q[2] * s->att_q[2] +
            s->att_q[3] * s->att_q[3]);
  if (fabs(qn - 1.0) > lim->quat_norm_tol)
    return fail(TW_VAL_QUATERNION, detail, detail_len, "|att_q|", 0, qn, 1.0 + lim->quat_norm_tol);
  if ((r = check_ranges(s, lim, detail, detail_len)) != TW_VAL_OK ||
      (r = check_time(c, s->t_ns, rx_ns, lim, "t_ns", detail, detail_len)) != TW_VAL_OK)
    return r;
  clear_detail(detail, detail_len);
  return TW_VAL_OK;
}

tw_val_result tw_validate_state(const tiltwin_ChassisState *s, const tw_val_limits *lim, int64_t prev_t_ns,
                                char *detail, size_t detail_len)
{
  tw_val_clock c = clock_after(prev_t_ns);
  return tw_validate_state_at(s, lim, &c, NONE, detail, detail_len);
}

/* ------------------------------------------------------------ TwinEstimate */

static tw_val_result reject(tw_val_result r, char *d, size_t dn, const char *field, const char *problem)
{
  if (d != NULL)
    snprintf(d, dn, "estimate field %s: %s", field, problem);
  return r;
}

/* A bounded sequence's length within MAX_PRED and its buffer there when it
 * has points. */
static int seq_ok(uint32_t length, const void *buffer)
{
  return length <= tiltwin_MAX_PRED && (length == 0 || buffer != NULL);
}

/* Both forms of the trajectory well formed (tw_traj.h), then the points of
 * the one readers take: finite, at t >= 0, in time order. */
static tw_val_result check_trajectory(const tiltwin_TwinEstimate *e, char *d, size_t dn)
{
  const char *name = tw_traj_is_current(e) ? "traj_t/traj_angle/traj_rate" : "trajectory";
  if (!seq_ok(e->trajectory._length, e->trajectory._buffer) || !seq_ok(e->traj_t._length, e->traj_t._buffer) ||
      !seq_ok(e->traj_angle._length, e->traj_angle._buffer) || !seq_ok(e->traj_rate._length, e->traj_rate._buffer))
    return reject(TW_VAL_TRAJ_LENGTH, d, dn, name, "too long");
  if (e->traj_t._length != e->traj_angle._length || e->traj_t._length != e->traj_rate._length)
    return reject(TW_VAL_TRAJ_LENGTH, d, dn, name, "lengths differ");
  float prev_t = 0.0f;
  for (uint32_t k = 0, n = tw_traj_length(e); k < n; k++) {
    tiltwin_TiltPoint p = tw_traj_point(e, k);
    if (!isfinite(p.t) || !isfinite(p.angle) || !isfinite(p.rate) || p.t < 0.0f)
      return reject(TW_VAL_TRAJ_POINT, d, dn, name, "non-finite or negative point");
    if (k > 0 && p.t < prev_t)
      return reject(TW_VAL_TRAJ_ORDER, d, dn, name, "times not increasing");
    prev_t = p.t;
  }
  return TW_VAL_OK;
}

tw_val_result tw_validate_estimate_at(const tiltwin_TwinEstimate *e, const tw_val_limits *lim, const tw_val_clock *c,
                                      int64_t rx_ns, char *detail, size_t detail_len)
{
  const field_ref f[] = {
    {"static_margin", &e->static_margin, 1}, {"dyn_energy_margin", &e->dyn_energy_margin, 1},
    {"fa_measure", &e->fa_measure, 1},       {"horizon", &e->horizon, 1},
    {"time_to_tip", &e->time_to_tip, 1},     {"axis_dir", e->axis_dir, 3},
    {"axis_point", e->axis_point, 3},        {"com", e->com, 3},
    {"tilt_angle", &e->tilt_angle, 1},
  };
  size_t n = sizeof f / sizeof f[0], k;
  tw_val_result r;
  if (first_nonfinite(f, n, &k) < n)
    return reject(TW_VAL_NONFINITE, detail, detail_len, "margins/axis/com", "not finite");
  if (fabs(twb_norm(e->axis_dir) - 1.0) > lim->axis_norm_tol)
    return reject(TW_VAL_AXIS_NORM, detail, detail_len, "axis_dir", "not a unit vector");
  if (e->horizon < 0.0)
    return reject(TW_VAL_HORIZON_NEGATIVE, detail, detail_len, "horizon", "negative");
  if ((r = check_trajectory(e, detail, detail_len)) != TW_VAL_OK ||
      (r = check_time(c, e->t_ns, rx_ns, lim, "estimate t_ns", detail, detail_len)) != TW_VAL_OK)
    return r;
  clear_detail(detail, detail_len);
  return TW_VAL_OK;
}

tw_val_result tw_validate_estimate(const tiltwin_TwinEstimate *e, const tw_val_limits *lim, int64_t prev_t_ns,
                                   char *detail, size_t detail_len)
{
  tw_val_clock c = clock_after(prev_t_ns);
  return tw_validate_estimate_at(e, lim, &c, NONE, detail, detail_len);
}
