/* twc_score: a run's outcome as a line, and its scores against the truth. */
#include "twc_score.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BIT(k) (1u << (k))

static const char *const OUT_NAME[TWC_NOUT] = {
  "tipped", "tip_t_s", "cross_t_s", "inevitable_t_s", "peak_tilt_rad", "fault_bits", "fault_start_s",
  "fault_end_s", "true_dem_min_J", "imminent_t_s", "imminent_last_t_s", "imminent_time_to_tip_s",
  "raised_TIP_WARNING", "raised_TIP_IMMINENT", "raised_DIVERGENCE", "raised_STALE_PLANT", "raised_STALE_TWIN",
  "before_TIP_WARNING", "before_TIP_IMMINENT", "before_DIVERGENCE", "before_STALE_PLANT", "before_STALE_TWIN",
  "after_TIP_WARNING_s", "after_TIP_IMMINENT_s", "after_DIVERGENCE_s", "after_STALE_PLANT_s", "after_STALE_TWIN_s",
  "margin_rms_m", "loaded_share", "sim_t_s", "estimates", "rejected",
  "vehicles", "dist_start_s", "dist_end_s",
  "stale_plant_vehicles", "stale_plant_raise_s", "stale_plant_clear_s", "stale_plant_open",
  "stale_twin_vehicles", "stale_twin_raise_s", "stale_twin_clear_s", "stale_twin_open",
  "alerts_logged", "alerts_late", "alerts_lost", "alerts_extra", "alerts_doubled", "alerts_dropped",
  "alert_estimates", "alert_ttt_within", "alert_ttt_error_median",
};

const char *twc_out_name(int i)
{
  return i >= 0 && i < TWC_NOUT ? OUT_NAME[i] : NULL;
}

/* err with what would break a CSV cell or the line (commas, newlines) made blank. */
static void clean(char *dst, size_t n, const char *src)
{
  snprintf(dst, n, "%s", src ? src : "");
  for (char *p = dst; *p; p++)
    if (*p == ',' || *p == '\n' || *p == '\r' || *p == '"')
      *p = ' ';
}

void twc_outcome_from(twc_outcome *o, int rc, const tws_vehicle *v, const tws_result *r, const char *err)
{
  double *f = o->f;
  memset(o, 0, sizeof *o);
  for (int i = 0; i < TWC_NOUT; i++)
    f[i] = NAN;
  o->status = rc == 0 && v != NULL ? TWC_OK : TWC_FAILED;
  clean(o->error, sizeof o->error, rc != 0 ? err : v == NULL ? "the run had no vehicle" : "");
  if (o->status != TWC_OK)
    return;
  f[TWC_O_TIPPED] = v->tipped;
  f[TWC_O_TIP_T] = v->tip_t;
  f[TWC_O_CROSS_T] = v->cross_t;
  f[TWC_O_INEVITABLE_T] = v->inevitable_t;
  f[TWC_O_PEAK_TILT] = v->peak_tilt;
  f[TWC_O_FAULT_BITS] = v->fault_bits;
  f[TWC_O_FAULT_START] = v->fault_start_t;
  f[TWC_O_FAULT_END] = v->fault_end_t;
  f[TWC_O_DEM_MIN] = isfinite(v->dem_min) ? v->dem_min : NAN;
  f[TWC_O_IMMINENT_T] = v->first_raise_t[tiltwin_ALERT_TIP_IMMINENT];
  f[TWC_O_IMMINENT_LAST_T] = v->imminent_last_t;
  f[TWC_O_IMMINENT_TTT] = v->imminent_ttt;
  for (int k = 0; k < TWMON_NKINDS; k++) {
    f[TWC_O_RAISED + k] = v->raised[k];
    f[TWC_O_BEFORE + k] = v->raised_before_fault[k];
    f[TWC_O_AFTER + k] = v->first_after_fault_t[k];
  }
  if (v->alert_n > 0) { /* estimates: inproc mode only (the dds mode's logs have none) */
    f[TWC_O_ALERT_N] = v->alert_n;
    f[TWC_O_ALERT_WITHIN] = v->alert_within;
    f[TWC_O_ALERT_ERR] = v->alert_err_median;
  }
  f[TWC_O_MARGIN_RMS] = tws_margin_rms(v);
  f[TWC_O_LOADED] = tws_loaded_share(v);
  f[TWC_O_SIM_T] = r->sim_time;
  f[TWC_O_ESTIMATES] = (double)r->estimates;
  f[TWC_O_REJECTED] = (double)r->rejected;
}

int twc_outcome_format(size_t run, const twc_outcome *o, char *buf, size_t len)
{
  size_t at = 0;
  int w = snprintf(buf, len, "%zu %d", run, o->status);
  for (int i = 0; i < TWC_NOUT && w >= 0 && (at += (size_t)w) < len; i++)
    w = snprintf(buf + at, len - at, " %.17g", o->f[i]);
  if (w >= 0 && (at += (size_t)w) < len)
    w = snprintf(buf + at, len - at, " %s", o->error);
  return w < 0 || at + (size_t)w >= len ? -1 : 0;
}

int twc_outcome_parse(const char *line, size_t *run, twc_outcome *o)
{
  char *end;
  const char *p = line;
  unsigned long long r = strtoull(p, &end, 10);
  memset(o, 0, sizeof *o);
  if (end == p || *end != ' ')
    return -1;
  *run = (size_t)r;
  p = end;
  o->status = (int)strtol(p, &end, 10);
  if (end == p || o->status < TWC_OK || o->status > TWC_CRASHED)
    return -1;
  for (int i = 0; i < TWC_NOUT; i++) {
    p = end;
    o->f[i] = strtod(p, &end);
    if (end == p)
      return -1;
  }
  if (*end == ' ')
    end++;
  clean(o->error, sizeof o->error, end);
  return 0;
}

/* ------------------------------------------------------------ scores */

uint32_t twc_expected(const twc_fault *ft)
{
  switch (ft->kind) {
  case TWP_FAULT_SENSOR_BIAS: return ft->sensor == TWP_SENS_GYRO ? BIT(tiltwin_ALERT_DIVERGENCE) : 0;
  case TWP_FAULT_SENSOR_NOISE:
    return ft->sensor == TWP_SENS_GYRO || ft->sensor == TWP_SENS_ATTITUDE ? BIT(tiltwin_ALERT_DIVERGENCE) : 0;
  case TWP_FAULT_PAYLOAD_SHIFT: return BIT(tiltwin_ALERT_DIVERGENCE);
  case TWP_FAULT_DROP_SAMPLES:
  case TWP_FAULT_DELAY_SAMPLES: return BIT(tiltwin_ALERT_STALE_PLANT);
  default: return 0; /* none, freeze, leg and tyre faults: see docs/campaigns.md */
  }
}

twmon_config twc_run_config(const twc_spec *s, const twc_run *r)
{
  twmon_config cfg = twmon_config_default();
  if (r->sweep >= 0)
    twc_sweep_apply(&s->sweep, s->sweep.value[r->sweep], &cfg);
  return cfg;
}

/* Alerts before the fault that nothing in the truth justified: a TIP_WARNING
 * while the true dynamic energy margin stayed above dem_warn, a TIP_IMMINENT
 * in a run that did not tip over, any other kind. */
static void false_alerts(const twc_outcome *o, const twmon_config *cfg, twc_scores *sc)
{
  const double *f = o->f;
  for (int k = 0; k < TWMON_NKINDS; k++)
    sc->false_alerts[k] = (uint32_t)f[TWC_O_BEFORE + k];
  if (f[TWC_O_DEM_MIN] < cfg->dem_warn)
    sc->false_alerts[tiltwin_ALERT_TIP_WARNING] = 0;
  if (f[TWC_O_TIPPED] != 0.0)
    sc->false_alerts[tiltwin_ALERT_TIP_IMMINENT] = sc->false_alerts[tiltwin_ALERT_TIP_WARNING] = 0;
}

static void detection(const twc_fault *ft, const twc_outcome *o, twc_scores *sc)
{
  const double *f = o->f;
  sc->expected = twc_expected(ft);
  sc->detected = -1;
  sc->latency = NAN;
  if (ft->kind == TWC_NOFAULT || sc->expected == 0 || isnan(f[TWC_O_FAULT_START]))
    return;
  for (int k = 0; k < TWMON_NKINDS; k++)
    if ((sc->expected & BIT(k)) && isfinite(f[TWC_O_AFTER + k]))
      sc->latency = fmin(isnan(sc->latency) ? INFINITY : sc->latency, f[TWC_O_AFTER + k] - f[TWC_O_FAULT_START]);
  sc->detected = isfinite(sc->latency);
}

/* The vehicles of all plant hosts (on loopback: vehicle 1). */
static uint32_t all_vehicles(const twc_spec *s)
{
  uint32_t m = s->n_host == 0 ? BIT(1) : 0;
  for (int i = 0; i < s->n_host; i++)
    for (int k = 0; k < s->host[i].vehicles; k++)
      m |= BIT(s->host[i].first_id + (uint32_t)k);
  return m;
}

void twc_dist_expect(const twc_spec *s, const twc_run *r, const twmon_config *cfg, uint32_t expect[2])
{
  const twc_dist *d = r->dist >= 0 ? &s->dist[r->dist] : NULL;
  const twc_host *h = d != NULL && d->kind == TWC_DIST_NET ? &s->host[d->host] : NULL;
  /* a silence shorter than twice a stale limit may end before the sweep sees it */
  int plant_long = d != NULL && d->duration > 2.0 * cfg->stale_plant,
      twin_long = d != NULL && d->duration > 2.0 * cfg->stale_twin;
  uint32_t all = all_vehicles(s), own = 0;
  expect[0] = expect[1] = 0;
  if (d == NULL || (h != NULL && d->loss < 100.0))
    return; /* a share of the samples lost: the next arrives within the limits (docs/campaigns.md) */
  if (h != NULL && h->role == TWC_ROLE_PLANT) {
    for (int k = 0; k < h->vehicles; k++)
      own |= BIT(h->first_id + (uint32_t)k);
    expect[0] = plant_long ? own : 0; /* its states reach no one, */
    expect[1] = twin_long ? own : 0;  /* so the twin estimates nothing for them either */
  } else if (h != NULL) {
    expect[0] = h->role == TWC_ROLE_MONITOR && plant_long ? all : 0;
    expect[1] = twin_long ? all : 0;
  } else if (d->target == TWC_ROLE_TWIN) {
    expect[1] = twin_long ? all : 0; /* KILL or STOP of the monitor: nothing it could say */
  }
}

/* The network or process fault's scores from the STALE columns. */
static void dist_scores(const twc_spec *s, const twc_run *r, const twc_outcome *o, const twmon_config *cfg,
                        twc_scores *sc)
{
  const double *f = o->f;
  uint32_t got[2];
  double open = 0;
  sc->dist_detected = sc->dist_cleared = -1;
  if (isnan(f[TWC_O_VEHICLES]))
    return; /* inproc */
  twc_dist_expect(s, r, cfg, sc->dist_expect);
  for (int k = 0; k < 2; k++) {
    const double *x = &f[TWC_O_STALE + 4 * k];
    got[k] = (uint32_t)x[TWC_S_VEHICLES];
    open += x[TWC_S_OPEN];
    sc->dist_stray |= got[k] & ~sc->dist_expect[k];
  }
  if (sc->dist_expect[0] | sc->dist_expect[1])
    sc->dist_detected = (got[0] & sc->dist_expect[0]) == sc->dist_expect[0] &&
                        (got[1] & sc->dist_expect[1]) == sc->dist_expect[1];
  if (got[0] | got[1])
    sc->dist_cleared = open == 0;
}

void twc_score_run(const twc_spec *s, const twc_run *r, const twc_outcome *o, twc_scores *sc)
{
  const double *f = o->f;
  twmon_config cfg = twc_run_config(s, r);
  double end;
  memset(sc, 0, sizeof *sc);
  sc->detected = sc->imminent_caught = sc->dist_detected = sc->dist_cleared = -1;
  sc->latency = sc->lead_cross = sc->lead_inevitable = sc->ttt_error = NAN;
  if (o->status != TWC_OK)
    return;
  detection(&s->fault[r->fault], o, sc);
  false_alerts(o, &cfg, sc);
  end = f[TWC_O_TIPPED] != 0.0 ? f[TWC_O_TIP_T] : f[TWC_O_SIM_T];
  sc->nominal_time = isfinite(f[TWC_O_FAULT_START]) ? fmin(end, f[TWC_O_FAULT_START]) : end;
  if (isfinite(f[TWC_O_DIST_START])) /* dds: the network or process fault ends the nominal part too */
    sc->nominal_time = fmin(sc->nominal_time, f[TWC_O_DIST_START]);
  if (isfinite(f[TWC_O_VEHICLES])) /* dds: every vehicle drove that long */
    sc->nominal_time *= f[TWC_O_VEHICLES];
  dist_scores(s, r, o, &cfg, sc);
  if (f[TWC_O_TIPPED] != 0.0) {
    sc->imminent_caught = isfinite(f[TWC_O_IMMINENT_LAST_T]);
    sc->lead_cross = f[TWC_O_CROSS_T] - f[TWC_O_IMMINENT_LAST_T];
    sc->lead_inevitable = f[TWC_O_INEVITABLE_T] - f[TWC_O_IMMINENT_T];
    double left = f[TWC_O_CROSS_T] - f[TWC_O_IMMINENT_T];
    if (left > 0.0 && f[TWC_O_IMMINENT_TTT] >= 0.0)
      sc->ttt_error = f[TWC_O_IMMINENT_TTT] / left - 1.0;
  }
}
