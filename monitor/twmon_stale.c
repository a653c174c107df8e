/* twmon_stale: STALE_PLANT and STALE_TWIN: raised when a source stops
 * (deadline, liveliness, the sweep) or, for the twin, when its estimates
 * fall behind the plant's states; cleared by the next accepted sample (of
 * the twin: the next that is not behind). */
#include "twmon_core.h"

#include <stdio.h>

#include "twmon_internal.h"

static const int stale_kind[2] = {[TWMON_SRC_PLANT] = tiltwin_ALERT_STALE_PLANT,
                                  [TWMON_SRC_TWIN] = tiltwin_ALERT_STALE_TWIN};
static const char *const src_topic[2] = {"ChassisState", "TwinEstimate"};

static void raise_stale(twmon *m, twmon_vehicle *v, twmon_source src, int64_t now_ns, const char *why)
{
  int kind = stale_kind[src];
  bool has = src == TWMON_SRC_PLANT ? v->have_state : v->have_est;
  if (!has || v->slot[kind].h.active)
    return;
  int64_t rx = src == TWMON_SRC_PLANT ? v->state_rx_ns : v->est_rx_ns;
  double limit = src == TWMON_SRC_PLANT ? m->cfg.stale_plant : m->cfg.stale_twin;
  if (now_ns - rx <= twmon__s_to_ns(limit))
    return; /* data newer than the limit: the status that led here is about the past */
  twmon_alert_msg msg = {(double)(now_ns - rx) / TWMON_NS_PER_S, limit, ""};
  snprintf(msg.reason, sizeof msg.reason, "no %s for %.2f s (%s)", src_topic[src], msg.value, why);
  twmon__raise(m, v, kind, src == TWMON_SRC_PLANT ? v->state_t_ns : v->est_t_ns, &msg);
}

void twmon__clear_stale(twmon *m, twmon_vehicle *v, twmon_source src, int64_t t_ns, int64_t now_ns,
                        int64_t prev_rx)
{
  int kind = stale_kind[src];
  if (!v->slot[kind].h.active)
    return;
  twmon_alert_msg msg = {(double)(now_ns - prev_rx) / TWMON_NS_PER_S,
                         src == TWMON_SRC_PLANT ? m->cfg.stale_plant : m->cfg.stale_twin, ""};
  snprintf(msg.reason, sizeof msg.reason, "%s data back", src_topic[src]);
  twmon__clear(m, v, kind, t_ns, &msg);
}

void twmon__estimate_lag(twmon *m, twmon_vehicle *v, int64_t t_ns, int64_t now_ns, int64_t prev_rx)
{
  int64_t lag = v->have_state ? v->state_t_ns - t_ns : 0;
  double limit = m->cfg.stale_twin;
  if (lag <= twmon__s_to_ns(limit)) {
    twmon__clear_stale(m, v, TWMON_SRC_TWIN, t_ns, now_ns, prev_rx);
    return;
  }
  if (v->slot[tiltwin_ALERT_STALE_TWIN].h.active)
    return;
  twmon_alert_msg msg = {(double)lag / TWMON_NS_PER_S, limit, ""};
  snprintf(msg.reason, sizeof msg.reason, "TwinEstimate %.2f s behind its ChassisState", msg.value);
  twmon__raise(m, v, tiltwin_ALERT_STALE_TWIN, t_ns, &msg);
}

void twmon_source_lost(twmon *m, uint32_t vehicle_id, twmon_source src, int64_t now_ns)
{
  twmon_vehicle *v = twmon__lookup(m, vehicle_id);
  if (v != NULL)
    raise_stale(m, v, src, now_ns, src == TWMON_SRC_PLANT ? "plant deadline missed" : "twin deadline missed");
}

void twmon_note_writer(twmon *m, uint32_t vehicle_id, twmon_source src, uint64_t writer)
{
  twmon_vehicle *v = twmon__lookup(m, vehicle_id);
  if (v == NULL)
    return;
  m->st.twin_handovers += src == TWMON_SRC_TWIN && v->writer[src] != 0 && v->writer[src] != writer;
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
  int64_t lim_p = twmon__s_to_ns(m->cfg.stale_plant), lim_t = twmon__s_to_ns(m->cfg.stale_twin);
  for (size_t i = 0; i < m->n; i++) {
    twmon_vehicle *v = m->v[i];
    if (v->have_state && now_ns - v->state_rx_ns > lim_p)
      raise_stale(m, v, TWMON_SRC_PLANT, now_ns, "older than the deadline");
    if (v->have_est && now_ns - v->est_rx_ns > lim_t)
      raise_stale(m, v, TWMON_SRC_TWIN, now_ns, "older than the deadline");
  }
}
