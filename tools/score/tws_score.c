/* tws_score: plant -> engine -> monitor core in one process, scored against
 * the plant's truth sample by sample. */
#include "tws_score.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tw_traj.h"
#include "twb_error.h"
#include "twm_margins.h"
#include "twmon_core.h"
#include "twp_run.h"
#include "twt_engine.h"

typedef struct track {
  tws_vehicle s;
  double neg_start;     /* s, start of the current stretch of negative true static margin; NaN */
  double neg_lead_raise; /* s, the last TIP_IMMINENT raise at or before neg_start */
  double doomed;        /* s, start of the current stretch of negative true dynamic energy margin; NaN */
  double last_imminent; /* s, the last TIP_IMMINENT raise so far */
  size_t pred_n;        /* estimates kept below since the first TIP_IMMINENT raise */
  double pred_t[TWS_ALERT_MAX];   /* s, their sample times */
  double pred_ttt[TWS_ALERT_MAX]; /* s, their time_to_tip; NaN where the prediction does not tip */
} track;

/* The vehicles scored so far (tws_tracker's inside). */
struct tws_tracker {
  track *v;
  size_t n, cap;
  double outage;        /* s, an outside fault's start (tws_track_outage); NaN: none */
};

typedef struct ctx {
  twt_engine *eng;
  twmon *mon;
  tws_tracker tk;
  track *cur;           /* the vehicle whose sample is being processed (emit's) */
  double now;           /* s, that sample's time */
  int imminent_raised;  /* emit saw a TIP_IMMINENT raise for cur */
  int tyres_slide;      /* the engine's twt_config.tyres_slide */
  double light_N;       /* N, the twin's contact threshold (twt_engine_contact_threshold) */
  tw_traj_store traj;   /* the estimate's trajectory */
  int rc;
  char *err;
  size_t errlen;
} ctx;

static double sec(int64_t t_ns) { return (double)t_ns * 1e-9; }

static track *find(tws_tracker *c, uint32_t id)
{
  for (size_t i = 0; i < c->n; i++)
    if (c->v[i].s.vehicle_id == id)
      return &c->v[i];
  if (c->n == c->cap) {
    size_t cap = c->cap ? 2 * c->cap : 8;
    track *nv = realloc(c->v, cap * sizeof *nv);
    if (nv == NULL)
      return NULL;
    c->v = nv;
    c->cap = cap;
  }
  track *t = &c->v[c->n++];
  memset(t, 0, sizeof *t);
  t->s.vehicle_id = id;
  t->s.tip_t = t->s.cross_t = t->s.imminent_ttt = t->s.imminent_last_t = t->s.over_t = NAN;
  for (int k = 0; k < TWMON_NKINDS; k++)
    t->s.first_raise_t[k] = NAN;
  t->s.inevitable_t = NAN;
  t->s.fault_start_t = t->s.fault_end_t = NAN;
  t->s.dem_min = INFINITY;
  for (int k = 0; k < TWMON_NKINDS; k++)
    t->s.first_after_fault_t[k] = NAN;
  t->neg_start = t->neg_lead_raise = t->last_imminent = t->doomed = NAN;
  t->s.alert_err_median = NAN;
  return t;
}

/* Alert a, raised at now (s), into vehicle t's score. */
static void alert(const tws_tracker *c, track *t, const tiltwin_Alert *a, double now)
{
  if (a->state != tiltwin_ALERT_RAISED || (int)a->kind < 0 || (int)a->kind >= TWMON_NKINDS)
    return;
  t->s.raised[a->kind]++;
  if (isnan(t->s.first_raise_t[a->kind]))
    t->s.first_raise_t[a->kind] = sec(a->raise_t_ns);
  /* by when it was raised, not its raise_t: a STALE alert carries the last
   * data time of the silent source, which is before the fault that silenced it */
  if (isnan(t->s.fault_start_t) && !(now >= c->outage))
    t->s.raised_before_fault[a->kind]++;
  else if (!isnan(t->s.fault_start_t) && isnan(t->s.first_after_fault_t[a->kind]))
    t->s.first_after_fault_t[a->kind] = now;
  if (a->kind == tiltwin_ALERT_TIP_IMMINENT)
    t->last_imminent = sec(a->raise_t_ns);
}

/* The monitor's emit: every alert is recorded here, none is refused. */
static int emit(void *ud, const tiltwin_Alert *a)
{
  ctx *c = ud;
  track *t = c->cur != NULL && c->cur->s.vehicle_id == a->vehicle_id ? c->cur : find(&c->tk, a->vehicle_id);
  if (t == NULL)
    return TWB_ENOMEM;
  alert(&c->tk, t, a, c->now);
  if (a->state == tiltwin_ALERT_RAISED && a->kind == tiltwin_ALERT_TIP_IMMINENT)
    c->imminent_raised = t == c->cur;
  return 0;
}

static int fail(ctx *c, int rc, const char *what, uint32_t id)
{
  snprintf(c->err, c->errlen, "vehicle %u: %s (%s)", (unsigned)id, what, twb_strerror(rc));
  c->rc = rc;
  return rc;
}

/* 1 when the estimate's loaded wheels differ from the truth's only by
 * wheels the truth loads with less than light_N that the twin takes for
 * unloaded. */
static int only_light(const tiltwin_TwinEstimate *e, const tiltwin_PlantTruth *tr, double light_N)
{
  int differ = 0;
  for (int k = 0; k < 4; k++) {
    if (e->in_contact[k] == tr->in_contact[k])
      continue;
    if (e->in_contact[k] || !(tr->normal_force[k] < light_N))
      return 0;
    differ = 1;
  }
  return differ;
}

/* The estimate against the truth of the same sample: the loaded wheels on
 * every sample, the static margin while the roll is below
 * TWM_FOOTPRINT_ROLL_MAX (beyond it the truth's footprint margin has no meaning,
 * as for the margin stretches of follow_truth). */
static void compare(tws_vehicle *s, const tiltwin_TwinEstimate *e, const tiltwin_PlantTruth *tr, double light_N)
{
  int same = 1, light = only_light(e, tr, light_N);
  for (int k = 0; k < 4; k++)
    same &= e->in_contact[k] == tr->in_contact[k];
  s->compared++;
  s->same_loaded += (uint64_t)same;
  s->light_n += (uint64_t)light;
  if (isfinite(e->static_margin) && isfinite(tr->static_margin) && fabs(tr->tilt_angle) < TWM_FOOTPRINT_ROLL_MAX) {
    double d = e->static_margin - tr->static_margin;
    s->margin_n++;
    s->margin_sumsq += d * d;
    s->margin_max = fmax(s->margin_max, fabs(d));
    s->margin_same_n += (uint64_t)same;
    s->margin_same_sumsq += same ? d * d : 0.0;
    s->light_sumsq += light ? d * d : 0.0;
  }
}

/* From the first TIP_IMMINENT raise until the tip-over, the estimate's
 * predicted time to tip, for score_alert once the crossing is known. */
static void keep_prediction(track *t, const tiltwin_TwinEstimate *e)
{
  if (t->s.tipped || isnan(t->s.first_raise_t[tiltwin_ALERT_TIP_IMMINENT]) || t->pred_n == TWS_ALERT_MAX)
    return;
  t->pred_t[t->pred_n] = sec(e->t_ns);
  t->pred_ttt[t->pred_n] = e->tips_over ? e->time_to_tip : NAN;
  t->pred_n++;
}

static int by_value(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The predictions kept from the first TIP_IMMINENT up to the crossing
 * against the true remaining time (cross_t less the sample's time). */
static void score_alert(track *t)
{
  double err[TWS_ALERT_MAX];
  size_t m = 0;
  for (size_t i = 0; i < t->pred_n && t->pred_t[i] < t->s.cross_t; i++) {
    double left = t->s.cross_t - t->pred_t[i];
    t->s.alert_n++;
    if (isnan(t->pred_ttt[i]))
      continue;
    err[m] = t->pred_ttt[i] / left - 1.0;
    t->s.alert_within += fabs(err[m]) <= 0.25;
    m++;
  }
  t->s.alert_tips = (uint32_t)m;
  if (m == 0)
    return;
  qsort(err, m, sizeof err[0], by_value);
  t->s.alert_err_median = m % 2 ? err[m / 2] : 0.5 * (err[m / 2 - 1] + err[m / 2]);
}

static int estimate(ctx *c, track *t, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, int64_t now)
{
  tiltwin_TwinEstimate est;
  char detail[160];
  int first, rc;
  memset(&est, 0, sizeof est);
  tw_traj_attach(&est, &c->traj);
  rc = twmon_on_state(c->mon, st, now, &first, detail, sizeof detail);
  if (rc != 0 && rc != TWB_EREJECTED)
    return fail(c, rc, "the monitor failed on a state", st->vehicle_id);
  rc = twt_engine_process(c->eng, st, &est, NULL);
  if (rc != 0)
    return 0; /* rejected or unusable: counted by the engine, as the twin would */
  c->imminent_raised = 0;
  rc = twmon_on_estimate(c->mon, &est, now, NULL, 0);
  if (rc != 0 && rc != TWB_EREJECTED)
    return fail(c, rc, "the monitor failed on an estimate", st->vehicle_id);
  if (c->imminent_raised && isnan(t->s.imminent_ttt))
    t->s.imminent_ttt = est.time_to_tip;
  keep_prediction(t, &est);
  if (isnan(t->s.over_t) && est.dyn_energy_margin < 0.0)
    t->s.over_t = sec(est.t_ns);
  if (tr != NULL)
    compare(&t->s, &est, tr, c->light_N);
  return 0;
}

/* The faults active in the truth: their first onset and the end after it. */
static void follow_faults(track *t, const tiltwin_PlantTruth *tr)
{
  double now = sec(tr->t_ns);
  t->s.fault_bits |= tr->active_faults;
  if (tr->active_faults != 0 && isnan(t->s.fault_start_t))
    t->s.fault_start_t = now;
  else if (tr->active_faults == 0 && !isnan(t->s.fault_start_t) && isnan(t->s.fault_end_t))
    t->s.fault_end_t = now;
  if (isnan(t->s.fault_start_t) && isfinite(tr->dyn_energy_margin))
    t->s.dem_min = fmin(t->s.dem_min, tr->dyn_energy_margin);
}

/* The truth's tilt, margin stretches and tip-over. */
static void follow_truth(track *t, const tiltwin_PlantTruth *tr, int tipped)
{
  double now = sec(tr->t_ns);
  t->s.peak_tilt = fmax(t->s.peak_tilt, fabs(tr->tilt_angle));
  if (fabs(tr->tilt_angle) < TWM_FOOTPRINT_ROLL_MAX) { /* beyond, the footprint margins lose their meaning */
    if (tr->static_margin >= 0.0) {
      t->neg_start = NAN;
    } else if (tr->static_margin < 0.0 && isnan(t->neg_start)) { /* NaN leaves it */
      t->neg_start = now;
      t->neg_lead_raise = t->last_imminent;
    }
    if (tr->dyn_energy_margin >= 0.0) /* NaN (no load on the wheels: falling) leaves it */
      t->doomed = NAN;
    else if (tr->dyn_energy_margin < 0.0 && isnan(t->doomed))
      t->doomed = now;
  }
  if (tipped && !t->s.tipped) {
    t->s.tipped = 1;
    t->s.inevitable_t = t->doomed;
    t->s.tip_t = now;
    t->s.cross_t = isnan(t->neg_start) ? now : t->neg_start;
    t->s.imminent_last_t = isnan(t->neg_start) ? t->last_imminent : t->neg_lead_raise;
    score_alert(t);
  }
}

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr,
                      const twp_vehicle *v)
{
  ctx *c = user;
  int64_t now = tr->t_ns;
  int rc;
  if (c->rc != 0)
    return;
  if (c->eng == NULL) {
    twt_config cfg = twt_default_config();
    cfg.tyres_slide = twp_vehicle_tyres_slide(v); /* the twin knows the machine's tyres */
    cfg.tyre_damping = twp_vehicle_tyre_damping(v);
    if ((rc = twt_engine_create(twp_vehicle_chassis(v), &cfg, &c->eng)) != 0) {
      fail(c, rc, "creating the twin's engine failed", tr->vehicle_id);
      return;
    }
    c->light_N = twt_engine_contact_threshold(c->eng);
    c->tyres_slide = cfg.tyres_slide;
  }
  if (twp_vehicle_tyres_slide(v) != c->tyres_slide) { /* a bad set of scenarios: tws_run's 2 */
    snprintf(c->err, c->errlen, "vehicle %u: its tyres %s where the first vehicle's %s: one twin serves one kind of tyre",
             (unsigned)tr->vehicle_id, c->tyres_slide ? "grip" : "slide", c->tyres_slide ? "slide" : "grip");
    c->rc = 2;
    return;
  }
  if ((c->cur = find(&c->tk, tr->vehicle_id)) == NULL) {
    fail(c, TWB_ENOMEM, "out of memory", tr->vehicle_id);
    return;
  }
  c->now = sec(now);
  follow_faults(c->cur, tr);
  if (st != NULL && estimate(c, c->cur, st, tr, now) != 0)
    return;
  twmon_sweep_stale(c->mon, now);
  follow_truth(c->cur, tr, twp_vehicle_tipped(v));
  if (c->cur->s.tipped) { /* the plant disposes a vehicle that tipped over: it leaves */
    twmon_vehicle_left(c->mon, tr->vehicle_id);
    twt_engine_forget(c->eng, tr->vehicle_id);
  }
}

/* A delayed state arriving now: the twin and the monitor get it late, as over
 * DDS; it has no truth of its own sample time to compare with. */
static void on_late(void *user, const tiltwin_ChassisState *st, int64_t now)
{
  ctx *c = user;
  if (c->rc != 0 || c->eng == NULL)
    return;
  if ((c->cur = find(&c->tk, st->vehicle_id)) == NULL) {
    fail(c, TWB_ENOMEM, "out of memory", st->vehicle_id);
    return;
  }
  if (c->cur->s.tipped)
    return;
  c->now = sec(now);
  estimate(c, c->cur, st, NULL, now);
}

static int by_id(const void *a, const void *b)
{
  uint32_t x = ((const tws_vehicle *)a)->vehicle_id, y = ((const tws_vehicle *)b)->vehicle_id;
  return (x > y) - (x < y);
}

/* The tracker's vehicles, sorted by id, into r (r->v owned by r). Returns 0 or TWB_ENOMEM. */
static int vehicles(const tws_tracker *c, tws_result *r)
{
  if ((r->v = calloc(c->n ? c->n : 1, sizeof *r->v)) == NULL)
    return TWB_ENOMEM;
  for (size_t i = 0; i < c->n; i++)
    r->v[i] = c->v[i].s;
  r->n = c->n;
  qsort(r->v, r->n, sizeof *r->v, by_id);
  return 0;
}

static int collect(ctx *c, tws_result *r)
{
  twt_counters k;
  if (vehicles(&c->tk, r) != 0)
    return TWB_ENOMEM;
  if (c->eng != NULL) {
    twt_engine_counters(c->eng, &k, NULL);
    r->estimates = k.estimates;
    r->rejected = k.rejected;
    r->model_errors = k.model_errors;
  }
  return 0;
}

int tws_run(const tws_opts *o, tws_result *r, char *err, size_t errlen)
{
  ctx c = {.err = err, .errlen = errlen, .tk = {.outage = NAN}};
  twmon_config mcfg = o->monitor != NULL ? *o->monitor : twmon_config_default();
  twp_run_opts po;
  twp_run_stats st;
  int rc;
  memset(r, 0, sizeof *r);
  if (o->n_scenarios < 1) {
    snprintf(err, errlen, "no scenario given");
    return 2;
  }
  if ((c.mon = twmon_create(&mcfg, emit, &c)) == NULL) {
    snprintf(err, errlen, "out of memory creating the monitor");
    return TWB_ENOMEM;
  }
  twp_run_opts_default(&po);
  po.scenario = o->scenarios[0];
  po.more = o->scenarios + 1;
  po.n_more = o->n_scenarios - 1;
  po.use_dds = 0;
  po.realtime = 0;
  po.duration = o->duration;
  po.have_seed = o->have_seed;
  po.seed = o->seed;
  po.on_sample = on_sample;
  po.on_late = on_late;
  po.user = &c;
  rc = twp_run(&po, &st, err, errlen);
  if (rc == TWP_RUN_BADINPUT)
    rc = 2;
  else if (c.rc != 0) /* what err says (the run then fails for the err it finds written) */
    rc = c.rc;
  else if (rc == 0)
    rc = collect(&c, r);
  r->sim_time = st.sim_time;
  twt_engine_destroy(c.eng);
  twmon_destroy(c.mon);
  free(c.tk.v);
  return rc;
}

/* ------------------------------------------------------------ streams scored elsewhere */

tws_tracker *tws_tracker_create(void)
{
  tws_tracker *t = calloc(1, sizeof *t);
  if (t != NULL)
    t->outage = NAN;
  return t;
}

void tws_tracker_destroy(tws_tracker *t)
{
  if (t != NULL)
    free(t->v);
  free(t);
}

void tws_track_outage(tws_tracker *t, double start)
{
  if (!(t->outage <= start))
    t->outage = start;
}

int tws_track_truth(tws_tracker *t, const tiltwin_PlantTruth *tr, int tipped)
{
  track *v = find(t, tr->vehicle_id);
  if (v == NULL)
    return TWB_ENOMEM;
  if (v->s.tipped)
    return 0;
  follow_faults(v, tr);
  follow_truth(v, tr, tipped);
  return 0;
}

int tws_track_alert(tws_tracker *t, const tiltwin_Alert *a, double now)
{
  track *v = find(t, a->vehicle_id);
  if (v == NULL)
    return TWB_ENOMEM;
  alert(t, v, a, now);
  return 0;
}

int tws_tracker_result(const tws_tracker *t, tws_result *r)
{
  memset(r, 0, sizeof *r);
  return vehicles(t, r);
}

void tws_result_free(tws_result *r)
{
  free(r->v);
  r->v = NULL;
  r->n = 0;
}

double tws_lead(const tws_vehicle *v)
{
  return v->tipped ? v->cross_t - v->imminent_last_t : NAN;
}

double tws_after_inevitable(const tws_vehicle *v)
{
  return v->tipped ? v->first_raise_t[tiltwin_ALERT_TIP_IMMINENT] - v->inevitable_t : NAN;
}

double tws_true_ttt(const tws_vehicle *v)
{
  return v->tipped ? v->cross_t - v->first_raise_t[tiltwin_ALERT_TIP_IMMINENT] : NAN;
}

double tws_margin_rms(const tws_vehicle *v)
{
  return v->margin_n ? sqrt(v->margin_sumsq / (double)v->margin_n) : NAN;
}

double tws_margin_rms_same(const tws_vehicle *v)
{
  return v->margin_same_n ? sqrt(v->margin_same_sumsq / (double)v->margin_same_n) : NAN;
}

double tws_loaded_share(const tws_vehicle *v)
{
  return v->compared ? (double)v->same_loaded / (double)v->compared : NAN;
}

double tws_margin_light_share(const tws_vehicle *v)
{
  return v->margin_sumsq > 0.0 ? v->light_sumsq / v->margin_sumsq : NAN;
}
