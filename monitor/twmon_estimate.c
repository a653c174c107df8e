/* twmon_estimate: one TwinEstimate in: validated, then it clears STALE_TWIN (or
 * raises it, when it is behind the plant's states),
 * is kept as a prediction and steps TIP_WARNING and TIP_IMMINENT. */
#include "twmon_core.h"

#include <stdio.h>
#include <string.h>

#include "twmon_internal.h"

/* True once cond has held for `hold` s (a twmon_hyst that is never set active). */
static bool held(twmon_hyst *h, bool cond, double hold, int64_t t_ns)
{
  twmon_hyst_cfg hc = {twmon__s_to_ns(hold), 0};
  return twmon_hyst_step(h, &hc, cond, false, t_ns) == TWMON_HYST_RAISE;
}

/* TIP_WARNING: the energy margin low for warn_hold, or the force-angle
 * measure low for fa_hold (it follows every impulsive load, the energy
 * margin only what can roll the machine over); cleared when both are back
 * above their clear thresholds for warn_clear_hold. */
static void step_warning(twmon *m, twmon_vehicle *v, const tiltwin_TwinEstimate *e)
{
  const twmon_config *c = &m->cfg;
  bool dem_low = held(&v->dem_low, e->dyn_energy_margin < c->dem_warn, c->warn_hold, e->t_ns);
  bool fa_low = held(&v->fa_low, e->fa_measure < c->fa_warn, c->fa_hold, e->t_ns);
  bool clear = e->dyn_energy_margin > c->dem_clear && e->fa_measure > c->fa_clear;
  twmon_hyst_cfg hc = {0, twmon__s_to_ns(c->warn_clear_hold)};
  twmon_hyst_event ev = twmon_hyst_step(&v->slot[tiltwin_ALERT_TIP_WARNING].h, &hc, dem_low || fa_low, clear, e->t_ns);
  if (ev == TWMON_HYST_NONE)
    return;
  twmon_alert_msg msg;
  if (dem_low || !fa_low) { /* the energy margin, unless only the force-angle is low */
    msg.value = e->dyn_energy_margin;
    msg.threshold = ev == TWMON_HYST_RAISE ? c->dem_warn : c->dem_clear;
  } else {
    msg.value = e->fa_measure;
    msg.threshold = c->fa_warn;
  }
  snprintf(msg.reason, sizeof msg.reason, "dynamic energy margin %.4g J (warn %.4g), force-angle %.4g N m (warn %.4g)",
           e->dyn_energy_margin, c->dem_warn, e->fa_measure, c->fa_warn);
  twmon__transition(m, v, tiltwin_ALERT_TIP_WARNING, ev, e->t_ns, &msg);
}

static void step_imminent(twmon *m, twmon_vehicle *v, const tiltwin_TwinEstimate *e)
{
  const twmon_config *c = &m->cfg;
  double horizon = e->horizon > 0.0 && e->horizon < c->tip_horizon ? e->horizon : c->tip_horizon;
  bool tip = e->tips_over && e->time_to_tip >= 0.0 && e->time_to_tip <= horizon;
  twmon_hyst_cfg hc = {0, twmon__s_to_ns(c->tip_clear_hold)};
  twmon_hyst_event ev = twmon_hyst_step(&v->slot[tiltwin_ALERT_TIP_IMMINENT].h, &hc, tip, !tip, e->t_ns);
  if (ev == TWMON_HYST_NONE)
    return;
  twmon_alert_msg msg = {e->time_to_tip, horizon, ""};
  if (tip)
    snprintf(msg.reason, sizeof msg.reason, "twin predicts tip-over in %.2f s (peak tilt %.3f rad)", e->time_to_tip,
             e->peak_tilt);
  else
    snprintf(msg.reason, sizeof msg.reason, "no tip-over predicted within %.2f s", horizon);
  twmon__transition(m, v, tiltwin_ALERT_TIP_IMMINENT, ev, e->t_ns, &msg);
}

static void keep_summary(twmon_vehicle *v, const tiltwin_TwinEstimate *e)
{
  twmon_est_summary *s = &v->est;
  s->valid = true;
  s->state_seq = e->state_seq;
  memcpy(s->axis_point, e->axis_point, sizeof s->axis_point);
  memcpy(s->axis_dir, e->axis_dir, sizeof s->axis_dir);
  s->axis_pair = twmon__wheel_pair(e->axis_wheels);
  memcpy(s->com, e->com, sizeof s->com);
  s->static_margin = e->static_margin;
  s->dem = e->dyn_energy_margin;
  s->fa = e->fa_measure;
  s->time_to_tip = e->tips_over && e->time_to_tip >= 0.0 ? e->time_to_tip : NAN;
}

/* Validates e against v's estimate clock and moves it for an accepted one;
 * counts a rejection, its detail kept only the first time (log it once). */
static tw_val_result admit(twmon *m, twmon_vehicle *v, const tiltwin_TwinEstimate *e, int64_t now_ns, char *detail,
                           size_t detail_len)
{
  tw_val_clock *c = &v->clock[TWMON_SRC_TWIN];
  tw_val_result r = tw_validate_estimate_at(e, &m->lim, c, now_ns, detail, detail_len);
  tw_val_clock_note(c, e->t_ns, now_ns, r);
  if (r != TW_VAL_OK && !twmon__rejected(m, v, TWMON_SRC_TWIN, r) && detail != NULL && detail_len > 0)
    detail[0] = '\0';
  return r;
}

int twmon_on_estimate(twmon *m, const tiltwin_TwinEstimate *e, int64_t now_ns, char *detail, size_t detail_len)
{
  return twmon_on_estimate_from(m, e, 0, now_ns, detail, detail_len);
}

/* e, from writer, answers the state v's last accepted estimate answered, and
 * another writer wrote that one. */
static bool handover_repeat(const twmon_vehicle *v, const tiltwin_TwinEstimate *e, uint64_t writer)
{
  uint64_t last = v->writer[TWMON_SRC_TWIN];
  return v->have_est && e->t_ns == v->est_t_ns && writer != 0 && last != 0 && writer != last;
}

int twmon_on_estimate_from(twmon *m, const tiltwin_TwinEstimate *e, uint64_t writer, int64_t now_ns, char *detail,
                           size_t detail_len)
{
  twmon_vehicle *v;
  bool gone;
  if (detail != NULL && detail_len > 0)
    detail[0] = '\0';
  m->now_ns = now_ns;
  if (!twmon__serves(m, e->vehicle_id))
    return 0;
  if ((v = twmon__for_sample(m, e->vehicle_id, false, &gone)) == NULL) {
    m->st.estimates_after_leave += gone;
    return gone ? 0 : TWB_ENOMEM;
  }
  v->heard_ns = now_ns;
  if (handover_repeat(v, e, writer)) {
    m->st.handover_repeats++;
    return 0;
  }
  if (admit(m, v, e, now_ns, detail, detail_len) != TW_VAL_OK)
    return TWB_EREJECTED;
  int64_t prev_rx = v->est_rx_ns;
  m->st.estimates++;
  v->have_est = true;
  v->est_t_ns = e->t_ns;
  v->est_rx_ns = now_ns;
  twmon__estimate_lag(m, v, e->t_ns, now_ns, prev_rx);
  keep_summary(v, e);
  twmon__ring_push(m, v, e);
  step_warning(m, v, e);
  step_imminent(m, v, e);
  twmon__compare_truth(m, v);
  return 0;
}
