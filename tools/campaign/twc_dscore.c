/* twc_dscore: a dds run scored from the plants' logs, the alert log and the late reader's samples. */
#define _POSIX_C_SOURCE 200809L
#include "twc_dscore.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "twb_error.h"
#include "twmon_alert.h"
#include "tws_score.h"

#define PATHN 4200

typedef struct sample {
  int64_t t_ns;
  uint32_t id, faults;
  double tilt, sm, dem; /* rad, m, J */
  int tipped;
  size_t seq;           /* its place in the logs: equal times keep it */
} sample;

typedef struct event {
  double now; /* s, when the monitor raised it (data time; a STALE's plus its limit) */
  size_t seq; /* its place in the log */
  tiltwin_Alert a;
} event;

typedef struct key {
  uint64_t id;
  int state;
} key;

typedef struct list {
  void *v;
  size_t n, cap, size;
} list;

typedef struct dctx {
  const twc_spec *s;
  twmon_config cfg;
  list smp, ev, logk, latek;
  size_t last[TWC_MAX_VEHICLES + 1]; /* 1 + the index of each vehicle's last truth sample, 0 none */
  char *err;
  size_t errlen;
  int rc;
} dctx;

static void *push(dctx *c, list *l)
{
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 256;
    void *nv = realloc(l->v, cap * l->size);
    if (nv == NULL) {
      snprintf(c->err, c->errlen, "out of memory scoring a dds run");
      c->rc = TWB_ENOMEM;
      return NULL;
    }
    l->v = nv;
    l->cap = cap;
  }
  return (char *)l->v + l->size * l->n++;
}

static double num(const cJSON *o, const char *k)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, k);
  return cJSON_IsNumber(it) ? it->valuedouble : NAN; /* null: NaN, as the log writes it */
}

/* Calls line(c, text, n, path, lineno) for every line of path. Returns c->rc. */
static int each_line(dctx *c, const char *path, int (*line)(dctx *, const char *, size_t, const char *, size_t))
{
  FILE *f = fopen(path, "r");
  char *buf = NULL;
  size_t cap = 0, no = 0;
  ssize_t n;
  if (f == NULL) {
    snprintf(c->err, c->errlen, "%s: %s", path, strerror(errno));
    return c->rc = TWB_EIO;
  }
  while (c->rc == 0 && (n = getline(&buf, &cap, f)) > 0)
    if (buf[n - 1] == '\n') /* a torn last line (a killed writer) is not a record */
      line(c, buf, (size_t)n - 1, path, ++no);
  free(buf);
  fclose(f);
  return c->rc;
}

static int bad(dctx *c, const char *path, size_t no, const char *what)
{
  snprintf(c->err, c->errlen, "%s:%zu: %s", path, no, what);
  return c->rc = TWB_EPARSE;
}

/* ------------------------------------------------------------ the plants' logs */

static int plant_line(dctx *c, const char *text, size_t n, const char *path, size_t no)
{
  cJSON *o = cJSON_ParseWithLength(text, n);
  const cJSON *type = cJSON_GetObjectItemCaseSensitive(o, "type"), *ev = cJSON_GetObjectItemCaseSensitive(o, "event");
  double id = num(o, "vehicle");
  sample *x;
  if (!cJSON_IsString(type) || !(id >= 1 && id <= TWC_MAX_VEHICLES)) {
    cJSON_Delete(o);
    return bad(c, path, no, "not a plant log line with a vehicle id 1..31");
  }
  if (strcmp(type->valuestring, "truth") == 0 && (x = push(c, &c->smp)) != NULL) {
    *x = (sample){.t_ns = (int64_t)num(o, "t_ns"), .id = (uint32_t)id, .faults = (uint32_t)num(o, "active_faults"),
                  .tilt = num(o, "tilt_angle"), .sm = num(o, "static_margin"), .dem = num(o, "dyn_energy_margin"),
                  .seq = c->smp.n - 1};
    c->last[x->id] = c->smp.n;
  } else if (strcmp(type->valuestring, "event") == 0 && cJSON_IsString(ev) &&
             strcmp(ev->valuestring, "tipover") == 0 && c->last[(int)id] > 0 && (x = push(c, &c->smp)) != NULL) {
    *x = ((sample *)c->smp.v)[c->last[(int)id] - 1]; /* the tip-over is seen on its last sample */
    x->tipped = 1;
    x->seq = c->smp.n - 1;
  }
  cJSON_Delete(o);
  return c->rc;
}

/* ------------------------------------------------------------ the alerts */

static int log_line(dctx *c, const char *text, size_t n, const char *path, size_t no)
{
  char msg[256];
  event *e;
  key *k;
  tiltwin_Alert a;
  if (twmon_alert_from_json(text, n, &a, msg, sizeof msg) != 0)
    return bad(c, path, no, msg);
  if (a.vehicle_id > TWC_MAX_VEHICLES)
    return bad(c, path, no, "an alert for a vehicle the run does not have");
  if ((k = push(c, &c->logk)) == NULL || (e = push(c, &c->ev)) == NULL)
    return c->rc;
  *k = (key){a.alert_id, (int)a.state};
  e->a = a;
  e->seq = c->ev.n - 1;
  /* a STALE alert carries the silent source's last data time: it is raised a limit later */
  e->now = (double)a.raise_t_ns * 1e-9 + (a.kind == tiltwin_ALERT_STALE_PLANT  ? c->cfg.stale_plant
                                          : a.kind == tiltwin_ALERT_STALE_TWIN ? c->cfg.stale_twin
                                                                                : 0.0);
  return 0;
}

/* tiltwin-topic echo --json: the Alert's fields by their IDL names, enums as numbers. */
static int late_line(dctx *c, const char *text, size_t n, const char *path, size_t no)
{
  cJSON *o = cJSON_ParseWithLength(text, n);
  double id = num(o, "alert_id"), st = num(o, "state");
  key *k;
  cJSON_Delete(o);
  if (!(id >= 0) || !(st == 0 || st == 1))
    return bad(c, path, no, "not an Alert sample with alert_id and state");
  if ((k = push(c, &c->latek)) != NULL)
    *k = (key){(uint64_t)id, (int)st};
  return c->rc;
}

static int by_key(const void *a, const void *b)
{
  const key *x = a, *y = b;
  return x->id != y->id ? (x->id > y->id) - (x->id < y->id) : (x->state > y->state) - (x->state < y->state);
}

static int by_time(const void *a, const void *b)
{
  const sample *x = a, *y = b;
  return x->t_ns != y->t_ns ? (x->t_ns > y->t_ns) - (x->t_ns < y->t_ns) : (x->seq > y->seq) - (x->seq < y->seq);
}

static int by_now(const void *a, const void *b)
{
  const event *x = a, *y = b;
  return x->now != y->now ? (x->now > y->now) - (x->now < y->now) : (x->seq > y->seq) - (x->seq < y->seq);
}

static int by_seq(const void *a, const void *b)
{
  const event *x = a, *y = b;
  return (x->seq > y->seq) - (x->seq < y->seq);
}

/* Keys of l sorted; how many repeat one before them. */
static size_t sort_keys(list *l)
{
  key *k = l->v;
  size_t d = 0;
  qsort(k, l->n, sizeof *k, by_key);
  for (size_t i = 1; i < l->n; i++)
    d += by_key(&k[i - 1], &k[i]) == 0;
  return d;
}

/* How many distinct keys of a are not in b (both sorted). */
static size_t missing(const list *a, const list *b)
{
  const key *x = a->v, *y = b->v;
  size_t j = 0, n = 0;
  for (size_t i = 0; i < a->n; i++) {
    if (i > 0 && by_key(&x[i - 1], &x[i]) == 0)
      continue;
    while (j < b->n && by_key(&y[j], &x[i]) < 0)
      j++;
    n += j == b->n || by_key(&y[j], &x[i]) != 0;
  }
  return n;
}

static void agreement(dctx *c, twc_outcome *o)
{
  double *f = o->f;
  f[TWC_O_DOUBLED] = (double)(sort_keys(&c->logk) + sort_keys(&c->latek));
  f[TWC_O_LOGGED] = (double)c->logk.n;
  f[TWC_O_LATE] = (double)c->latek.n;
  f[TWC_O_LOST] = (double)missing(&c->logk, &c->latek);
  f[TWC_O_EXTRA] = (double)missing(&c->latek, &c->logk);
}

/* Per STALE kind, the alerts raised from the fault's start on: vehicles, first raise, last clear, open ones. */
static void stale(dctx *c, double from, twc_outcome *o)
{
  const event *e = c->ev.v;
  for (int k = 0; k < 2; k++) {
    double *x = &o->f[TWC_O_STALE + 4 * k], first = INFINITY, clear = -INFINITY;
    uint32_t mask = 0, open = 0;
    for (size_t i = 0; i < c->ev.n; i++) {
      int cleared = 0;
      if ((int)e[i].a.kind != tiltwin_ALERT_STALE_PLANT + k || e[i].a.state != tiltwin_ALERT_RAISED ||
          e[i].now < from)
        continue;
      mask |= 1u << e[i].a.vehicle_id;
      first = fmin(first, (double)e[i].a.raise_t_ns * 1e-9);
      for (size_t j = 0; j < c->ev.n; j++)
        if (e[j].a.alert_id == e[i].a.alert_id && e[j].a.state == tiltwin_ALERT_CLEARED) {
          cleared = 1;
          clear = fmax(clear, (double)e[j].a.clear_t_ns * 1e-9);
        }
      open += (uint32_t)!cleared;
    }
    x[TWC_S_VEHICLES] = mask;
    x[TWC_S_FIRST] = isfinite(first) ? first : NAN;
    x[TWC_S_CLEAR] = isfinite(clear) && open == 0 ? clear : NAN;
    x[TWC_S_OPEN] = open;
  }
}

/* 1 when a is the clear of a TIP_WARNING, TIP_IMMINENT or DIVERGENCE
 * raised before from (s) and cleared in [from, until). */
static int cleared_in(const tiltwin_Alert *a, double from, double until)
{
  double cleared = (double)a->clear_t_ns * 1e-9;
  return a->state == tiltwin_ALERT_CLEARED && a->kind < tiltwin_ALERT_STALE_PLANT &&
         (double)a->raise_t_ns * 1e-9 < from && cleared >= from && cleared < until;
}

/* 1 when the events of base clear vehicle's alert of kind in [from, until). */
static int base_clears(const dctx *base, uint32_t vehicle, int kind, double from, double until)
{
  const event *e = base->ev.v;
  for (size_t i = 0; i < base->ev.n; i++)
    if (e[i].a.vehicle_id == vehicle && (int)e[i].a.kind == kind && cleared_in(&e[i].a, from, until))
      return 1;
  return 0;
}

/* Alerts raised before from (s) and cleared in [from, until) (cleared_in):
 * alerts the monitor let go of during the network or process fault or in
 * the second after it, while the plants ran on (until stops short of their
 * end, where every alert clears). Whether their cause went on the log cannot
 * say; a raise again (the same kind for the vehicle) shows that it did, and
 * so does the baseline (base, when not NULL: the same plants without the
 * fault): a clear it makes too, of the same vehicle and kind in the same
 * window, is the scenario's own and not counted. */
static double dropped(const dctx *c, const dctx *base, double from, double until)
{
  const event *e = c->ev.v;
  size_t n = 0;
  for (size_t i = 0; i < c->ev.n; i++)
    n += cleared_in(&e[i].a, from, until) &&
         !(base != NULL && base_clears(base, e[i].a.vehicle_id, (int)e[i].a.kind, from, until));
  return (double)n;
}

/* The window dropped counts in for outcome o: from the fault's start to a
 * second after its end, short of the plants' end. 0 without a fault. */
static int drop_window(const twc_outcome *o, double *from, double *until)
{
  double end = o->f[TWC_O_SIM_T] - 1e-3; /* the plants' end clears every alert: not a drop */
  if (!isfinite(o->f[TWC_O_DIST_START]))
    return 0;
  *from = o->f[TWC_O_DIST_START];
  *until = isfinite(o->f[TWC_O_DIST_END]) ? fmin(o->f[TWC_O_DIST_END] + 1.0, end) : end;
  return 1;
}

/* ------------------------------------------------------------ through the tracker */

static int feed_alerts(dctx *c, tws_tracker *t, size_t *i, double until)
{
  const event *e = c->ev.v;
  for (; *i < c->ev.n && e[*i].now < until; (*i)++)
    if (tws_track_alert(t, &e[*i].a, e[*i].now) != 0)
      return TWB_ENOMEM;
  return 0;
}

/* Truth and alerts in time order, as tws_run meets them: an alert after the truth of its sample. */
static int track(dctx *c, tws_tracker *t)
{
  const sample *x = c->smp.v;
  size_t ia = 0;
  int rc = 0;
  qsort(c->smp.v, c->smp.n, sizeof *x, by_time);
  qsort(c->ev.v, c->ev.n, sizeof(event), by_now);
  for (size_t i = 0; i < c->smp.n && rc == 0; i++) {
    tiltwin_PlantTruth tr;
    memset(&tr, 0, sizeof tr);
    tr.vehicle_id = x[i].id, tr.t_ns = x[i].t_ns, tr.active_faults = x[i].faults;
    tr.tilt_angle = x[i].tilt, tr.static_margin = x[i].sm, tr.dyn_energy_margin = x[i].dem;
    if ((rc = feed_alerts(c, t, &ia, (double)x[i].t_ns * 1e-9)) == 0)
      rc = tws_track_truth(t, &tr, x[i].tipped);
  }
  return rc != 0 ? rc : feed_alerts(c, t, &ia, INFINITY);
}

/* The vehicles as one: tws_vehicle's fields summed, the earliest time, the first tip-over's. */
static void merge(const tws_result *r, tws_vehicle *m)
{
  const tws_vehicle *tip = NULL;
  *m = r->v[0];
  for (size_t i = 0; i < r->n; i++)
    if (r->v[i].tipped && (tip == NULL || r->v[i].tip_t < tip->tip_t))
      tip = &r->v[i];
  if (tip != NULL) {
    m->tipped = 1, m->tip_t = tip->tip_t, m->cross_t = tip->cross_t, m->inevitable_t = tip->inevitable_t;
    m->imminent_last_t = tip->imminent_last_t;
  }
  for (size_t i = 1; i < r->n; i++) {
    const tws_vehicle *v = &r->v[i];
    m->peak_tilt = fmax(m->peak_tilt, v->peak_tilt);
    m->fault_bits |= v->fault_bits;
    m->fault_start_t = fmin(m->fault_start_t, v->fault_start_t); /* fmin: NaN only when both are */
    m->fault_end_t = fmax(m->fault_end_t, v->fault_end_t);
    m->dem_min = fmin(m->dem_min, v->dem_min);
    for (int k = 0; k < TWMON_NKINDS; k++) {
      m->raised[k] += v->raised[k];
      m->raised_before_fault[k] += v->raised_before_fault[k];
      m->first_raise_t[k] = fmin(m->first_raise_t[k], v->first_raise_t[k]);
      m->first_after_fault_t[k] = fmin(m->first_after_fault_t[k], v->first_after_fault_t[k]);
    }
  }
  m->compared = m->margin_n = 0; /* the estimates are not in these files: no margin errors */
}

static int outcome(dctx *c, const twc_world_result *w, twc_outcome *o)
{
  tws_tracker *t = tws_tracker_create();
  tws_result r;
  tws_vehicle m;
  int rc = t == NULL ? TWB_ENOMEM : 0;
  memset(&r, 0, sizeof r);
  if (rc == 0 && isfinite(w->dist_start))
    tws_track_outage(t, w->dist_start);
  if (rc == 0 && (rc = track(c, t)) == 0)
    rc = tws_tracker_result(t, &r);
  tws_tracker_destroy(t);
  if (rc == 0 && r.n == 0) {
    snprintf(c->err, c->errlen, "the plants' logs hold no truth");
    rc = TWB_EPARSE;
  }
  if (rc == 0) {
    merge(&r, &m);
    for (size_t i = 0; i < c->smp.n; i++)
      r.sim_time = fmax(r.sim_time, (double)((sample *)c->smp.v)[i].t_ns * 1e-9);
    twc_outcome_from(o, 0, &m, &r, "");
    o->f[TWC_O_ESTIMATES] = o->f[TWC_O_REJECTED] = NAN; /* the twin's, not in these files */
    o->f[TWC_O_VEHICLES] = (double)r.n;
  } else if (rc == TWB_ENOMEM) {
    snprintf(c->err, c->errlen, "out of memory scoring a dds run");
  }
  tws_result_free(&r);
  return c->rc = rc;
}

int twc_dscore_outcome(const twc_spec *s, const twc_run *r, const char *dir, const twc_world_result *w,
                       twc_outcome *o, char *err, size_t errlen)
{
  dctx c = {.s = s, .cfg = twc_run_config(s, r), .err = err, .errlen = errlen};
  char path[PATHN];
  c.smp.size = sizeof(sample), c.ev.size = sizeof(event), c.logk.size = c.latek.size = sizeof(key);
  for (int k = 0; k < (s->n_host > 0 ? s->n_host : 1) && c.rc == 0; k++)
    if (s->n_host == 0 || s->host[k].role == TWC_ROLE_PLANT) {
      snprintf(path, sizeof path, "%s/plant-%s.jsonl", dir, s->n_host > 0 ? s->host[k].name : "local");
      each_line(&c, path, plant_line);
    }
  snprintf(path, sizeof path, "%s/alerts.jsonl", dir);
  if (c.rc == 0)
    each_line(&c, path, log_line);
  snprintf(path, sizeof path, "%s/late.jsonl", dir);
  if (c.rc == 0 && w->monitor_at_end)
    each_line(&c, path, late_line);
  if (c.rc == 0 && outcome(&c, w, o) == 0) {
    o->f[TWC_O_DIST_START] = w->dist_start;
    o->f[TWC_O_DIST_END] = w->dist_end;
    qsort(c.ev.v, c.ev.n, sizeof(event), by_seq); /* back to the log's order */
    stale(&c, isfinite(w->dist_start) ? w->dist_start : -INFINITY, o);
    double from, until;
    o->f[TWC_O_DROPPED] = drop_window(o, &from, &until) ? dropped(&c, NULL, from, until) : 0.0;
    if (w->monitor_at_end)
      agreement(&c, o);
  }
  free(c.smp.v), free(c.ev.v), free(c.logk.v), free(c.latek.v);
  if (c.rc != 0)
    twc_outcome_from(o, c.rc, NULL, NULL, err);
  return c.rc;
}

int twc_dscore_dropped_vs(const twc_spec *s, const twc_run *r, const char *dir, const char *baseline_dir,
                          twc_outcome *o, char *err, size_t errlen)
{
  dctx c = {.s = s, .cfg = twc_run_config(s, r), .err = err, .errlen = errlen}, b = c;
  char path[PATHN];
  double from, until;
  c.ev.size = b.ev.size = sizeof(event), c.logk.size = b.logk.size = sizeof(key);
  if (!drop_window(o, &from, &until))
    return 0;
  snprintf(path, sizeof path, "%s/alerts.jsonl", dir);
  if (each_line(&c, path, log_line) == 0) {
    snprintf(path, sizeof path, "%s/alerts.jsonl", baseline_dir);
    if (each_line(&b, path, log_line) == 0)
      o->f[TWC_O_DROPPED] = dropped(&c, &b, from, until);
  }
  free(c.ev.v), free(c.logk.v), free(b.ev.v), free(b.logk.v);
  return c.rc != 0 ? c.rc : b.rc;
}
