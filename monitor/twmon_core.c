/* twmon_core: per-vehicle tables, residuals and the alert state machines. */
#include "twmon_core.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "twmon_hyst.h"
#include "twmon_tilt.h"

#define NS_PER_S 1e9
#define RING 6      /* predictions kept per vehicle (decimated to div_lead / 4 apart) */
#define ATT_RING 8  /* attitudes of the last accepted states, to bring a truth into Gl */

/* One kept prediction of the twin. */
typedef struct pred {
  int64_t t_ns;                              /* ns, time of the state it was made from */
  double axis_dir[3];                        /* unit critical axis in G */
  double horizon;                            /* s */
  uint32_t n;                                /* points used */
  tiltwin_TiltPoint pts[tiltwin_MAX_PRED];   /* t s, angle rad, rate rad/s */
} pred;

typedef struct alert_slot {
  twmon_hyst h;       /* active flag and pending timer */
  uint64_t id;        /* alert_id while active */
  int64_t raise_t_ns; /* ns, data time of the raise */
} alert_slot;

/* The twin's last estimate, what validation and the view need of it. */
typedef struct est_summary {
  bool valid;
  uint64_t state_seq;
  double axis_point[3], axis_dir[3], com[3]; /* m, 1, m in Gl (heading-free, origin at O) */
  unsigned axis_pair;                        /* bit set of the axis wheels */
  double static_margin;                      /* m */
  double dem;                                /* J */
  double fa;                                 /* N m */
} est_summary;

typedef struct truth_summary {
  bool valid;
  uint64_t seq;
  double axis_point[3], axis_dir[3], com[3]; /* m, 1, m in G */
  unsigned axis_pair;                        /* bit set of the axis wheels */
  double static_margin;                      /* m */
} truth_summary;

typedef struct vehicle {
  uint32_t id;
  bool have_state, have_est;
  int64_t state_t_ns, est_t_ns;      /* ns, data time of the last accepted sample */
  int64_t state_rx_ns, est_rx_ns;    /* ns, monotonic arrival of the last accepted sample */
  uint32_t rejected_seen;            /* bit per tw_val_result already reported */
  uint64_t writer[2];                /* opaque writer id of the last sample, by twmon_source */
  bool have_tilt;
  double tilt, tilt_rate;            /* rad, rad/s: measured about the last estimate's axis */
  pred ring[RING];
  int ring_n, ring_head;             /* head: index of the newest */
  est_summary est;
  truth_summary truth;
  uint64_t compared_seq;             /* last seq validated, 0: none */
  bool have_lp;
  int64_t lp_t_ns;                   /* ns, data time of the last residual */
  double lp_angle, lp_rate;          /* rad, rad/s: low-passed residuals */
  uint64_t att_seq[ATT_RING];        /* seq of the state each attitude came from, 0: none */
  double att_q[ATT_RING][4];         /* its att_q (O -> G) */
  alert_slot slot[TWMON_NKINDS];
  twmon_hyst dem_low, fa_low;        /* TIP_WARNING's two detectors: below threshold since (never set active) */
} vehicle;

struct twmon {
  twmon_config cfg;
  twmon_emit_fn emit;
  void *ud;
  uint64_t next_id;
  vehicle **v; /* sorted by id */
  size_t n, cap;
  tw_val_limits lim;
  twmon_stats st;
};

static int64_t s_to_ns(double s)
{
  return (int64_t)llround(s * NS_PER_S);
}

/* ------------------------------------------------------------ config */

twmon_config twmon_config_default(void)
{
  twmon_config c = {
    .monitor_id = 1,
    /* Margins of the config/chassis/ecolog570d.json machine (m = 18.1 t, CoM 1.77 m
     * from the side edge, docs/monitor.md) with its resultant 20 deg (warn) and
     * 25 deg (clear) of roll short of the edge: m g rho (1 - cos a), a rho sin(a) m g. */
    .dem_warn = 19.0e3,   /* J */
    .dem_clear = 29.0e3,  /* J */
    .fa_warn = 37.0e3,    /* N m */
    .fa_clear = 58.0e3,   /* N m */
    .warn_hold = 0.1,     /* 10 samples at 100 Hz: a one-sample spike is not a warning */
    .fa_hold = 0.5,       /* a roll period of the tyre mode (2.1 Hz): impulsive loads are not a warning */
    .warn_clear_hold = 2.0,
    .tip_horizon = 2.0,
    .tip_clear_hold = 1.0,
    .div_angle = 0.035,   /* 2 deg: 4 x a good IMU's dynamic roll error */
    .div_rate = 0.15,     /* rad/s */
    .div_time = 0.5,
    .div_clear_frac = 0.5,
    .div_clear_time = 1.0,
    .div_lead = 0.25,
    .div_tau = 0.5,       /* the tyre roll mode's (shorter) decay time: its 2-3.4 Hz ringing 7-10x weaker */
    .stale_plant = 0.1,   /* TW_QOS_STATE_DEADLINE_NS */
    .stale_twin = 0.2,    /* TW_QOS_ESTIMATE_DEADLINE_NS */
  };
  return c;
}

static int bad(char *err, size_t n, const char *opt, const char *problem)
{
  if (err != NULL)
    snprintf(err, n, "%s: %s", opt, problem);
  return TWB_EINVAL;
}

typedef struct range_rule {
  const char *opt;
  double v, lo, hi;
} range_rule;

int twmon_config_check(const twmon_config *c, char *err, size_t errlen)
{
  const range_rule r[] = {
    {"--dem-warn", c->dem_warn, -1e12, 1e12},      {"--dem-clear", c->dem_clear, -1e12, 1e12},
    {"--fa-warn", c->fa_warn, -1e12, 1e12},        {"--fa-clear", c->fa_clear, -1e12, 1e12},
    {"--warn-hold", c->warn_hold, 0, 3600},        {"--warn-clear-hold", c->warn_clear_hold, 0, 3600},
    {"--fa-hold", c->fa_hold, 0, 3600},
    {"--tip-horizon", c->tip_horizon, 0, 3600},    {"--tip-clear-hold", c->tip_clear_hold, 0, 3600},
    {"--div-angle", c->div_angle, 1e-6, 3.15},     {"--div-rate", c->div_rate, 1e-6, 100},
    {"--div-time", c->div_time, 0, 3600},          {"--div-clear-frac", c->div_clear_frac, 0, 1},
    {"--div-clear-time", c->div_clear_time, 0, 3600}, {"--div-lead", c->div_lead, 0, 60},
    {"--div-tau", c->div_tau, 0, 60},
    {"--stale-plant", c->stale_plant, 1e-3, 3600}, {"--stale-twin", c->stale_twin, 1e-3, 3600},
  };
  for (size_t i = 0; i < sizeof r / sizeof r[0]; i++)
    if (!isfinite(r[i].v) || r[i].v < r[i].lo || r[i].v > r[i].hi)
      return bad(err, errlen, r[i].opt, "out of range");
  if (c->dem_clear < c->dem_warn)
    return bad(err, errlen, "--dem-clear", "must not be below --dem-warn");
  if (c->fa_clear < c->fa_warn)
    return bad(err, errlen, "--fa-clear", "must not be below --fa-warn");
  return 0;
}

/* ------------------------------------------------------------ vehicle table */

/* Index of id, or of where it would go (*found 0). */
static size_t find_pos(const twmon *m, uint32_t id, int *found)
{
  size_t lo = 0, hi = m->n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (m->v[mid]->id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  *found = lo < m->n && m->v[lo]->id == id;
  return lo;
}

static vehicle *lookup(const twmon *m, uint32_t id)
{
  int found;
  size_t i = find_pos(m, id, &found);
  return found ? m->v[i] : NULL;
}

static vehicle *get_or_add(twmon *m, uint32_t id)
{
  int found;
  size_t i = find_pos(m, id, &found);
  if (found)
    return m->v[i];
  if (m->n == m->cap) {
    size_t cap = m->cap ? 2 * m->cap : 64;
    vehicle **nv = realloc(m->v, cap * sizeof *nv);
    if (nv == NULL)
      return NULL;
    m->v = nv;
    m->cap = cap;
  }
  vehicle *v = calloc(1, sizeof *v);
  if (v == NULL)
    return NULL;
  v->id = id;
  memmove(&m->v[i + 1], &m->v[i], (m->n - i) * sizeof *m->v);
  m->v[i] = v;
  m->n++;
  return v;
}

twmon *twmon_create(const twmon_config *cfg, twmon_emit_fn emit, void *ud)
{
  twmon *m = calloc(1, sizeof *m);
  if (m == NULL)
    return NULL;
  m->cfg = *cfg;
  m->emit = emit;
  m->ud = ud;
  m->next_id = 1;
  m->lim = tw_val_limits_default();
  return m;
}

void twmon_destroy(twmon *m)
{
  if (m == NULL)
    return;
  for (size_t i = 0; i < m->n; i++)
    free(m->v[i]);
  free(m->v);
  free(m);
}

/* ------------------------------------------------------------ alerts */

static const tiltwin_AlertSeverity severity_of[TWMON_NKINDS] = {
  [tiltwin_ALERT_TIP_WARNING] = tiltwin_SEV_WARNING,  [tiltwin_ALERT_TIP_IMMINENT] = tiltwin_SEV_CRITICAL,
  [tiltwin_ALERT_DIVERGENCE] = tiltwin_SEV_WARNING,   [tiltwin_ALERT_STALE_PLANT] = tiltwin_SEV_WARNING,
  [tiltwin_ALERT_STALE_TWIN] = tiltwin_SEV_WARNING,
};

/* What an alert event says: value, threshold and reason. */
typedef struct alert_msg {
  double value;
  double threshold;
  char reason[161];
} alert_msg;

/* Builds the wire form of one event of v's `kind` alert and records it. */
static int record(twmon *m, const vehicle *v, int kind, tiltwin_AlertState state, uint64_t id, int64_t raise_t_ns,
                  int64_t clear_t_ns, const alert_msg *msg)
{
  tiltwin_Alert a;
  memset(&a, 0, sizeof a);
  a.vehicle_id = v->id;
  a.alert_id = id;
  a.monitor_id = m->cfg.monitor_id;
  a.kind = (tiltwin_AlertKind)kind;
  a.severity = severity_of[kind];
  a.state = state;
  a.raise_t_ns = raise_t_ns;
  a.clear_t_ns = clear_t_ns;
  a.value = msg->value;
  a.threshold = msg->threshold;
  memcpy(a.reason, msg->reason, sizeof a.reason);
  int rc = m->emit ? m->emit(m->ud, &a) : 0;
  if (rc != 0)
    m->st.emit_failures++;
  return rc;
}

/* Raises `kind` for v with the next id; the slot turns active only once recorded. */
static void raise_alert(twmon *m, vehicle *v, int kind, int64_t t_ns, const alert_msg *msg)
{
  if (record(m, v, kind, tiltwin_ALERT_RAISED, m->next_id, t_ns, 0, msg) != 0)
    return;
  v->slot[kind].id = m->next_id++;
  v->slot[kind].raise_t_ns = t_ns;
  twmon_hyst_set(&v->slot[kind].h, true);
  m->st.raised[kind]++;
}

/* Clears v's active `kind` alert (same id and raise time) at data time t_ns. */
static void clear_alert(twmon *m, vehicle *v, int kind, int64_t t_ns, const alert_msg *msg)
{
  alert_slot *sl = &v->slot[kind];
  if (record(m, v, kind, tiltwin_ALERT_CLEARED, sl->id, sl->raise_t_ns, t_ns, msg) != 0)
    return;
  twmon_hyst_set(&sl->h, false);
  m->st.cleared[kind]++;
}

/* Records a due transition of `kind` (the message is only built when one is due). */
static void transition(twmon *m, vehicle *v, int kind, twmon_hyst_event ev, int64_t t_ns, const alert_msg *msg)
{
  if (ev == TWMON_HYST_RAISE)
    raise_alert(m, v, kind, t_ns, msg);
  else if (ev == TWMON_HYST_CLEAR)
    clear_alert(m, v, kind, t_ns, msg);
}

int twmon_restore(twmon *m, const tiltwin_Alert *a)
{
  if ((int)a->kind < 0 || (int)a->kind >= TWMON_NKINDS)
    return TWB_EINVAL;
  vehicle *v = get_or_add(m, a->vehicle_id);
  if (v == NULL)
    return TWB_ENOMEM;
  if (a->alert_id >= m->next_id)
    m->next_id = a->alert_id + 1;
  alert_slot *s = &v->slot[a->kind];
  if (a->state == tiltwin_ALERT_RAISED) {
    s->id = a->alert_id;
    s->raise_t_ns = a->raise_t_ns;
    twmon_hyst_set(&s->h, true);
  } else if (s->h.active && s->id == a->alert_id) {
    twmon_hyst_set(&s->h, false);
  }
  return 0;
}

/* ------------------------------------------------------------ statistics */

static void run_add(twmon_running *r, double x)
{
  r->n++;
  r->sum += x;
  r->sumsq += x * x;
  if (fabs(x) > r->max_abs)
    r->max_abs = fabs(x);
}

/* ------------------------------------------------------------ staleness */

static const int stale_kind[2] = {[TWMON_SRC_PLANT] = tiltwin_ALERT_STALE_PLANT,
                                  [TWMON_SRC_TWIN] = tiltwin_ALERT_STALE_TWIN};
static const char *const src_topic[2] = {"ChassisState", "TwinEstimate"};

static void raise_stale(twmon *m, vehicle *v, twmon_source src, int64_t now_ns, const char *why)
{
  int kind = stale_kind[src];
  bool has = src == TWMON_SRC_PLANT ? v->have_state : v->have_est;
  if (!has || v->slot[kind].h.active)
    return;
  int64_t rx = src == TWMON_SRC_PLANT ? v->state_rx_ns : v->est_rx_ns;
  double limit = src == TWMON_SRC_PLANT ? m->cfg.stale_plant : m->cfg.stale_twin;
  if (now_ns - rx <= s_to_ns(limit))
    return; /* data newer than the limit: the status that led here is about the past */
  alert_msg msg = {(double)(now_ns - rx) / NS_PER_S, limit, ""};
  snprintf(msg.reason, sizeof msg.reason, "no %s for %.2f s (%s)", src_topic[src], msg.value, why);
  raise_alert(m, v, kind, src == TWMON_SRC_PLANT ? v->state_t_ns : v->est_t_ns, &msg);
}

static void clear_stale(twmon *m, vehicle *v, twmon_source src, int64_t t_ns, int64_t now_ns, int64_t prev_rx)
{
  int kind = stale_kind[src];
  if (!v->slot[kind].h.active)
    return;
  alert_msg msg = {(double)(now_ns - prev_rx) / NS_PER_S,
                   src == TWMON_SRC_PLANT ? m->cfg.stale_plant : m->cfg.stale_twin, ""};
  snprintf(msg.reason, sizeof msg.reason, "%s data back", src_topic[src]);
  clear_alert(m, v, kind, t_ns, &msg);
}

void twmon_source_lost(twmon *m, uint32_t vehicle_id, twmon_source src, int64_t now_ns)
{
  vehicle *v = lookup(m, vehicle_id);
  if (v != NULL)
    raise_stale(m, v, src, now_ns, src == TWMON_SRC_PLANT ? "plant deadline missed" : "twin deadline missed");
}

void twmon_note_writer(twmon *m, uint32_t vehicle_id, twmon_source src, uint64_t writer)
{
  vehicle *v = lookup(m, vehicle_id);
  if (v != NULL)
    v->writer[src] = writer;
}

void twmon_writer_lost(twmon *m, twmon_source src, uint64_t writer, int64_t now_ns)
{
  for (size_t i = 0; i < m->n; i++)
    if (m->v[i]->writer[src] == writer)
      raise_stale(m, m->v[i], src, now_ns, src == TWMON_SRC_PLANT ? "plant writer lost its liveliness"
                                                                  : "twin writer lost its liveliness");
}

void twmon_sweep_stale(twmon *m, int64_t now_ns)
{
  int64_t lim_p = s_to_ns(m->cfg.stale_plant), lim_t = s_to_ns(m->cfg.stale_twin);
  for (size_t i = 0; i < m->n; i++) {
    vehicle *v = m->v[i];
    if (v->have_state && now_ns - v->state_rx_ns > lim_p)
      raise_stale(m, v, TWMON_SRC_PLANT, now_ns, "older than the deadline");
    if (v->have_est && now_ns - v->est_rx_ns > lim_t)
      raise_stale(m, v, TWMON_SRC_TWIN, now_ns, "older than the deadline");
  }
}

/* ------------------------------------------------------------ predictions */

static const pred *ring_at(const vehicle *v, int k) /* k = 0: newest */
{
  return &v->ring[(v->ring_head - k + RING) % RING];
}

static void ring_push(twmon *m, vehicle *v, const tiltwin_TwinEstimate *e)
{
  int64_t spacing = s_to_ns(m->cfg.div_lead / 4.0);
  if (v->ring_n > 0) {
    const pred *newest = ring_at(v, 0);
    if (e->t_ns < newest->t_ns)
      v->ring_n = 0; /* the twin restarted its clock: old predictions mean nothing now */
    else if (e->t_ns < newest->t_ns + spacing)
      return;
  }
  v->ring_head = (v->ring_head + 1) % RING;
  if (v->ring_n < RING)
    v->ring_n++;
  pred *p = &v->ring[v->ring_head];
  p->t_ns = e->t_ns;
  memcpy(p->axis_dir, e->axis_dir, sizeof p->axis_dir);
  p->horizon = e->horizon;
  p->n = e->trajectory._length;
  memcpy(p->pts, e->trajectory._buffer, p->n * sizeof p->pts[0]);
}

/* Predicted angle and rate of p at dt s after its time; -1 outside it. */
static int pred_at(const pred *p, double dt, double *angle, double *rate)
{
  if (p->n == 0 || dt < p->pts[0].t || dt > p->pts[p->n - 1].t || dt > p->horizon)
    return -1;
  uint32_t k = 0;
  while (k + 1 < p->n && p->pts[k + 1].t < dt)
    k++;
  const tiltwin_TiltPoint *a = &p->pts[k], *b = &p->pts[k + 1 < p->n ? k + 1 : k];
  double span = (double)b->t - (double)a->t;
  double f = span > 0 ? (dt - a->t) / span : 0.0;
  *angle = a->angle + f * ((double)b->angle - a->angle);
  *rate = a->rate + f * ((double)b->rate - a->rate);
  return 0;
}

/* The newest kept prediction made at least div_lead before t_ns. */
static const pred *pred_for(const twmon *m, const vehicle *v, int64_t t_ns)
{
  int64_t lead = s_to_ns(m->cfg.div_lead);
  for (int k = 0; k < v->ring_n; k++) {
    const pred *p = ring_at(v, k);
    if (p->t_ns <= t_ns - lead && p->t_ns < t_ns)
      return p;
  }
  return NULL;
}

/* ------------------------------------------------------------ states */

/* First-order low-pass of the residuals in data time (time constant div_tau);
 * restarts from the raw value after a gap of 5 time constants or time going back. */
static void low_pass(const twmon_config *c, vehicle *v, int64_t t_ns, double ra, double rr)
{
  double dt = (double)(t_ns - v->lp_t_ns) / NS_PER_S;
  if (!v->have_lp || dt < 0.0 || dt > 5.0 * c->div_tau || c->div_tau <= 0.0) {
    v->lp_angle = ra;
    v->lp_rate = rr;
  } else {
    double k = 1.0 - exp(-dt / c->div_tau);
    v->lp_angle += k * (ra - v->lp_angle);
    v->lp_rate += k * (rr - v->lp_rate);
  }
  v->have_lp = true;
  v->lp_t_ns = t_ns;
}

static void step_divergence(twmon *m, vehicle *v, const tiltwin_ChassisState *s)
{
  const pred *p = pred_for(m, v, s->t_ns);
  double pa, pr, ma, mr;
  double lead = p ? (double)(s->t_ns - p->t_ns) / NS_PER_S : 0.0;
  if (p == NULL || pred_at(p, lead, &pa, &pr) != 0)
    return;
  if (twmon_measured_tilt(s->att_q, p->axis_dir, &ma) != 0 ||
      twmon_measured_tilt_rate(s->att_q, s->gyro, p->axis_dir, &mr) != 0)
    return;
  const twmon_config *c = &m->cfg;
  low_pass(c, v, s->t_ns, ma - pa, mr - pr);
  double fa = v->lp_angle, fr = v->lp_rate;
  run_add(&m->st.res_angle, ma - pa);
  run_add(&m->st.res_rate, mr - pr);
  run_add(&m->st.res_angle_lp, fa);
  run_add(&m->st.res_rate_lp, fr);
  bool by_angle = fabs(fa) > c->div_angle;
  bool raise = by_angle || fabs(fr) > c->div_rate;
  bool clear = fabs(fa) < c->div_clear_frac * c->div_angle && fabs(fr) < c->div_clear_frac * c->div_rate;
  twmon_hyst_cfg hc = {s_to_ns(c->div_time), s_to_ns(c->div_clear_time)};
  twmon_hyst_event ev = twmon_hyst_step(&v->slot[tiltwin_ALERT_DIVERGENCE].h, &hc, raise, clear, s->t_ns);
  if (ev == TWMON_HYST_NONE)
    return;
  bool angle_value = by_angle || !raise;
  alert_msg msg = {angle_value ? fabs(fa) : fabs(fr), angle_value ? c->div_angle : c->div_rate, ""};
  snprintf(msg.reason, sizeof msg.reason,
           "low-passed residuals: tilt %+.4f rad, rate %+.4f rad/s (raw %+.4f, %+.4f) at %.2f s lead", fa, fr,
           ma - pa, mr - pr, lead);
  transition(m, v, tiltwin_ALERT_DIVERGENCE, ev, s->t_ns, &msg);
}

static void compare_truth(twmon *m, vehicle *v);

/* A plant restart: seq back to 1 and time back; history starts over. */
static bool is_restart(const vehicle *v, const tiltwin_ChassisState *s)
{
  return v->have_state && s->seq == 1 && s->t_ns < v->state_t_ns;
}

tw_val_result twmon_on_state(twmon *m, const tiltwin_ChassisState *s, int64_t now_ns, int *first, char *detail,
                             size_t detail_len)
{
  vehicle *v = get_or_add(m, s->vehicle_id);
  if (first != NULL)
    *first = 0;
  if (v == NULL) {
    if (detail != NULL)
      snprintf(detail, detail_len, "out of memory");
    return TW_VAL_COUNT;
  }
  bool restart = is_restart(v, s);
  tw_val_result r = tw_validate_state(s, &m->lim, v->have_state && !restart ? v->state_t_ns : INT64_MIN, detail,
                                      detail_len);
  if (r != TW_VAL_OK) {
    m->st.states_rejected[r]++;
    if (first != NULL)
      *first = !(v->rejected_seen & (1u << r));
    v->rejected_seen |= 1u << r;
    return r;
  }
  if (restart) {
    m->st.plant_restarts++;
    v->ring_n = 0;
    v->have_lp = false;
  }
  int64_t prev_rx = v->state_rx_ns;
  m->st.states++;
  v->att_seq[s->seq % ATT_RING] = s->seq;
  memcpy(v->att_q[s->seq % ATT_RING], s->att_q, sizeof v->att_q[0]);
  v->have_state = true;
  v->state_t_ns = s->t_ns;
  v->state_rx_ns = now_ns;
  clear_stale(m, v, TWMON_SRC_PLANT, s->t_ns, now_ns, prev_rx);
  if (v->est.valid)
    v->have_tilt = twmon_measured_tilt(s->att_q, v->est.axis_dir, &v->tilt) == 0 &&
                   twmon_measured_tilt_rate(s->att_q, s->gyro, v->est.axis_dir, &v->tilt_rate) == 0;
  step_divergence(m, v, s);
  compare_truth(m, v);
  return TW_VAL_OK;
}

/* ------------------------------------------------------------ estimates */

/* True once cond has held for `hold` s (a twmon_hyst that is never set active). */
static bool held(twmon_hyst *h, bool cond, double hold, int64_t t_ns)
{
  twmon_hyst_cfg hc = {s_to_ns(hold), 0};
  return twmon_hyst_step(h, &hc, cond, false, t_ns) == TWMON_HYST_RAISE;
}

/* TIP_WARNING: the energy margin low for warn_hold, or the force-angle
 * measure low for fa_hold (it follows every impulsive load, the energy
 * margin only what can roll the machine over); cleared when both are back
 * above their clear thresholds for warn_clear_hold. */
static void step_warning(twmon *m, vehicle *v, const tiltwin_TwinEstimate *e)
{
  const twmon_config *c = &m->cfg;
  bool dem_low = held(&v->dem_low, e->dyn_energy_margin < c->dem_warn, c->warn_hold, e->t_ns);
  bool fa_low = held(&v->fa_low, e->fa_measure < c->fa_warn, c->fa_hold, e->t_ns);
  bool clear = e->dyn_energy_margin > c->dem_clear && e->fa_measure > c->fa_clear;
  twmon_hyst_cfg hc = {0, s_to_ns(c->warn_clear_hold)};
  twmon_hyst_event ev = twmon_hyst_step(&v->slot[tiltwin_ALERT_TIP_WARNING].h, &hc, dem_low || fa_low, clear, e->t_ns);
  if (ev == TWMON_HYST_NONE)
    return;
  alert_msg msg;
  if (dem_low || !fa_low) { /* the energy margin, unless only the force-angle is low */
    msg.value = e->dyn_energy_margin;
    msg.threshold = ev == TWMON_HYST_RAISE ? c->dem_warn : c->dem_clear;
  } else {
    msg.value = e->fa_measure;
    msg.threshold = c->fa_warn;
  }
  snprintf(msg.reason, sizeof msg.reason, "dynamic energy margin %.4g J (warn %.4g), force-angle %.4g N m (warn %.4g)",
           e->dyn_energy_margin, c->dem_warn, e->fa_measure, c->fa_warn);
  transition(m, v, tiltwin_ALERT_TIP_WARNING, ev, e->t_ns, &msg);
}

static void step_imminent(twmon *m, vehicle *v, const tiltwin_TwinEstimate *e)
{
  const twmon_config *c = &m->cfg;
  double horizon = e->horizon > 0.0 && e->horizon < c->tip_horizon ? e->horizon : c->tip_horizon;
  bool tip = e->tips_over && e->time_to_tip >= 0.0 && e->time_to_tip <= horizon;
  twmon_hyst_cfg hc = {0, s_to_ns(c->tip_clear_hold)};
  twmon_hyst_event ev = twmon_hyst_step(&v->slot[tiltwin_ALERT_TIP_IMMINENT].h, &hc, tip, !tip, e->t_ns);
  if (ev == TWMON_HYST_NONE)
    return;
  alert_msg msg = {e->time_to_tip, horizon, ""};
  if (tip)
    snprintf(msg.reason, sizeof msg.reason, "twin predicts tip-over in %.2f s (peak tilt %.3f rad)", e->time_to_tip,
             e->peak_tilt);
  else
    snprintf(msg.reason, sizeof msg.reason, "no tip-over predicted within %.2f s", horizon);
  transition(m, v, tiltwin_ALERT_TIP_IMMINENT, ev, e->t_ns, &msg);
}

/* Axis wheels (two indices 0..3) as a bit set; 0 when out of range. */
static unsigned wheel_pair(const uint8_t w[2])
{
  return (w[0] < 4 && w[1] < 4) ? (1u << w[0]) | (1u << w[1]) : 0u;
}

static void keep_summary(vehicle *v, const tiltwin_TwinEstimate *e)
{
  est_summary *s = &v->est;
  s->valid = true;
  s->state_seq = e->state_seq;
  memcpy(s->axis_point, e->axis_point, sizeof s->axis_point);
  memcpy(s->axis_dir, e->axis_dir, sizeof s->axis_dir);
  s->axis_pair = wheel_pair(e->axis_wheels);
  memcpy(s->com, e->com, sizeof s->com);
  s->static_margin = e->static_margin;
  s->dem = e->dyn_energy_margin;
  s->fa = e->fa_measure;
}

int twmon_on_estimate(twmon *m, const tiltwin_TwinEstimate *e, int64_t now_ns, char *detail, size_t detail_len)
{
  if (tw_validate_estimate(e, &m->lim, detail, detail_len) != TW_VAL_OK) {
    m->st.estimates_rejected++;
    return TWB_EINVAL;
  }
  vehicle *v = get_or_add(m, e->vehicle_id);
  if (v == NULL)
    return TWB_ENOMEM;
  int64_t prev_rx = v->est_rx_ns;
  m->st.estimates++;
  v->have_est = true;
  v->est_t_ns = e->t_ns;
  v->est_rx_ns = now_ns;
  clear_stale(m, v, TWMON_SRC_TWIN, e->t_ns, now_ns, prev_rx);
  keep_summary(v, e);
  ring_push(m, v, e);
  step_warning(m, v, e);
  step_imminent(m, v, e);
  compare_truth(m, v);
  return 0;
}

/* ------------------------------------------------------------ validation */

/* The attitude of the vehicle's accepted state `seq`, or NULL. */
static const double *attitude_of(const vehicle *v, uint64_t seq)
{
  int k = (int)(seq % ATT_RING);
  return seq != 0 && v->att_seq[k] == seq ? v->att_q[k] : NULL;
}

/* Twin against truth for the same seq: the truth (world G) is brought into
 * the twin's heading-free frame Gl with that state's attitude, and each axis
 * is taken relative to its own CoM (O's position in G is not on the wire). */
static void compare_truth(twmon *m, vehicle *v)
{
  const est_summary *e = &v->est;
  const truth_summary *t = &v->truth;
  if (!e->valid || !t->valid || e->state_seq != t->seq || v->compared_seq == t->seq)
    return;
  const double *q = attitude_of(v, t->seq);
  double pe[3], pt_g[3], pt[3], dt[3];
  for (int i = 0; i < 3; i++) {
    pe[i] = e->axis_point[i] - e->com[i];
    pt_g[i] = t->axis_point[i] - t->com[i];
  }
  if (q == NULL || twmon_world_to_level(q, pt_g, pt) != 0 || twmon_world_to_level(q, t->axis_dir, dt) != 0)
    return;
  double ang = twmon_angle_between(e->axis_dir, dt);
  double dist = twmon_line_distance(pe, e->axis_dir, pt, dt);
  if (ang < 0.0 || dist < 0.0)
    return;
  v->compared_seq = t->seq;
  run_add(&m->st.val_margin, e->static_margin - t->static_margin);
  m->st.val_compared++;
  if (e->axis_pair != t->axis_pair)
    return; /* another edge: on level ground left and right tie, which one is named is arbitrary */
  m->st.val_same_axis++;
  run_add(&m->st.val_axis_angle, ang);
  run_add(&m->st.val_axis_dist, dist);
}

void twmon_on_truth(twmon *m, const tiltwin_PlantTruth *t)
{
  vehicle *v = get_or_add(m, t->vehicle_id);
  if (v == NULL)
    return;
  m->st.truths++;
  truth_summary *s = &v->truth;
  s->valid = isfinite(t->static_margin);
  s->seq = t->seq;
  memcpy(s->axis_point, t->axis_point, sizeof s->axis_point);
  memcpy(s->axis_dir, t->axis_dir, sizeof s->axis_dir);
  memcpy(s->com, t->com, sizeof s->com);
  s->axis_pair = wheel_pair(t->axis_wheels);
  s->static_margin = t->static_margin;
  compare_truth(m, v);
}

/* ------------------------------------------------------------ departures */

void twmon_vehicle_left(twmon *m, uint32_t vehicle_id)
{
  int found;
  size_t i = find_pos(m, vehicle_id, &found);
  if (!found)
    return;
  vehicle *v = m->v[i];
  for (int k = 0; k < TWMON_NKINDS; k++) {
    if (!v->slot[k].h.active)
      continue;
    alert_msg msg = {0.0, 0.0, "vehicle left the fleet (instance disposed)"};
    clear_alert(m, v, k, v->have_state ? v->state_t_ns : v->est_t_ns, &msg);
    if (v->slot[k].h.active)
      return; /* not recorded: keep the vehicle, retry when it leaves again */
  }
  free(v);
  memmove(&m->v[i], &m->v[i + 1], (m->n - i - 1) * sizeof *m->v);
  m->n--;
}

/* ------------------------------------------------------------ reporting */

size_t twmon_vehicle_count(const twmon *m)
{
  return m->n;
}

size_t twmon_active_count(const twmon *m, int kind)
{
  size_t n = 0;
  if (kind < 0 || kind >= TWMON_NKINDS)
    return 0;
  for (size_t i = 0; i < m->n; i++)
    n += m->v[i]->slot[kind].h.active;
  return n;
}

const twmon_stats *twmon_get_stats(const twmon *m)
{
  return &m->st;
}

/* Active alert kinds of v as "A,B" (or "ok") in buf; returns 1 when any. */
static int state_text(const vehicle *v, char *buf, size_t n)
{
  size_t used = 0;
  int any = 0;
  buf[0] = '\0';
  for (int k = 0; k < TWMON_NKINDS; k++) {
    if (!v->slot[k].h.active)
      continue;
    int w = snprintf(buf + used, n - used, "%s%s", any ? "," : "", twmon_kind_name(k));
    if (w < 0 || (size_t)w >= n - used)
      break;
    used += (size_t)w;
    any = 1;
  }
  if (!any)
    snprintf(buf, n, "ok");
  return any;
}

int twmon_view_line(const twmon *m, size_t i, char *buf, size_t buflen, int *has_alert)
{
  if (i >= m->n)
    return -1;
  const vehicle *v = m->v[i];
  char st[96], tilt[48] = "tilt     --", margin[96] = "margin --";
  int any = state_text(v, st, sizeof st);
  if (has_alert != NULL)
    *has_alert = any;
  if (v->have_tilt)
    snprintf(tilt, sizeof tilt, "tilt %+6.2f deg %+6.2f deg/s", v->tilt * 57.29577951308232,
             v->tilt_rate * 57.29577951308232);
  if (v->est.valid)
    snprintf(margin, sizeof margin, "margin %6.3f m  dem %9.3g J  fa %9.3g N m", v->est.static_margin, v->est.dem,
             v->est.fa);
  snprintf(buf, buflen, "vehicle %6u  %-30s  %-46s  %s", v->id, tilt, margin, st);
  return 0;
}

static void print_running(FILE *f, const char *name, const char *unit, const twmon_running *r)
{
  if (r->n == 0) {
    fprintf(f, "  %s: no samples\n", name);
    return;
  }
  double mean = r->sum / (double)r->n;
  fprintf(f, "  %s: n=%llu mean=%.4g rms=%.4g max|.|=%.4g %s\n", name, (unsigned long long)r->n, mean,
          sqrt(r->sumsq / (double)r->n), r->max_abs, unit);
}

static void print_rejections(FILE *f, const twmon_stats *s)
{
  uint64_t total = 0;
  for (int r = 0; r < TW_VAL_COUNT; r++)
    total += s->states_rejected[r];
  fprintf(f, "  states: %llu accepted, %llu rejected", (unsigned long long)s->states, (unsigned long long)total);
  for (int r = 0; r < TW_VAL_COUNT; r++)
    if (s->states_rejected[r] > 0)
      fprintf(f, " %s=%llu", tw_val_name((tw_val_result)r), (unsigned long long)s->states_rejected[r]);
  fprintf(f, ", %llu plant restarts\n", (unsigned long long)s->plant_restarts);
}

void twmon_summary_print(const twmon *m, FILE *f)
{
  const twmon_stats *s = &m->st;
  fprintf(f, "tiltwin-monitor %u summary: %zu vehicles, next alert id %llu\n", m->cfg.monitor_id, m->n,
          (unsigned long long)m->next_id);
  print_rejections(f, s);
  fprintf(f, "  estimates: %llu accepted, %llu rejected; truths: %llu\n", (unsigned long long)s->estimates,
          (unsigned long long)s->estimates_rejected, (unsigned long long)s->truths);
  for (int k = 0; k < TWMON_NKINDS; k++)
    fprintf(f, "  alerts %-12s raised=%llu cleared=%llu active=%zu\n", twmon_kind_name(k),
            (unsigned long long)s->raised[k], (unsigned long long)s->cleared[k], twmon_active_count(m, k));
  fprintf(f, "  alert events not recorded (retried): %llu\n", (unsigned long long)s->emit_failures);
  print_running(f, "tilt residual", "rad", &s->res_angle);
  print_running(f, "tilt-rate residual", "rad/s", &s->res_rate);
  print_running(f, "low-passed tilt residual", "rad", &s->res_angle_lp);
  print_running(f, "low-passed tilt-rate residual", "rad/s", &s->res_rate_lp);
  if (s->truths > 0) {
    fprintf(f, "  validation: %llu estimates against the truth, the same axis wheels in %llu\n",
            (unsigned long long)s->val_compared, (unsigned long long)s->val_same_axis);
    print_running(f, "validation axis angle (same wheels)", "rad", &s->val_axis_angle);
    print_running(f, "validation axis distance (same wheels)", "m", &s->val_axis_dist);
    print_running(f, "validation static margin error", "m", &s->val_margin);
  }
}
