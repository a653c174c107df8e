/* twmon_event: alert events: each raise and clear goes through the emit
 * callback and counts only once recorded; restoring the log's alerts. */
#include "twmon_core.h"

#include <string.h>

#include "twmon_internal.h"

static const tiltwin_AlertSeverity severity_of[TWMON_NKINDS] = {
  [tiltwin_ALERT_TIP_WARNING] = tiltwin_SEV_WARNING,  [tiltwin_ALERT_TIP_IMMINENT] = tiltwin_SEV_CRITICAL,
  [tiltwin_ALERT_DIVERGENCE] = tiltwin_SEV_WARNING,   [tiltwin_ALERT_STALE_PLANT] = tiltwin_SEV_WARNING,
  [tiltwin_ALERT_STALE_TWIN] = tiltwin_SEV_WARNING,
};

/* Builds the wire form of one event of v's `kind` alert and records it:
 * the emit callback's result (0: recorded). */
static int record(twmon *m, const twmon_vehicle *v, int kind, tiltwin_AlertState state, uint64_t id,
                  int64_t raise_t_ns, int64_t clear_t_ns, const twmon_alert_msg *msg)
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

void twmon__raise(twmon *m, twmon_vehicle *v, int kind, int64_t t_ns, const twmon_alert_msg *msg)
{
  if (record(m, v, kind, tiltwin_ALERT_RAISED, m->next_id, t_ns, 0, msg) != 0)
    return;
  v->slot[kind].id = m->next_id++;
  v->slot[kind].raise_t_ns = t_ns;
  twmon_hyst_set(&v->slot[kind].h, true);
  m->st.raised[kind]++;
}

void twmon__clear(twmon *m, twmon_vehicle *v, int kind, int64_t t_ns, const twmon_alert_msg *msg)
{
  twmon_slot *sl = &v->slot[kind];
  if (record(m, v, kind, tiltwin_ALERT_CLEARED, sl->id, sl->raise_t_ns, t_ns, msg) != 0)
    return;
  twmon_hyst_set(&sl->h, false);
  m->st.cleared[kind]++;
}

void twmon__transition(twmon *m, twmon_vehicle *v, int kind, twmon_hyst_event ev, int64_t t_ns,
                       const twmon_alert_msg *msg)
{
  if (ev == TWMON_HYST_RAISE)
    twmon__raise(m, v, kind, t_ns, msg);
  else if (ev == TWMON_HYST_CLEAR)
    twmon__clear(m, v, kind, t_ns, msg);
}

int twmon_restore(twmon *m, const tiltwin_Alert *a)
{
  if ((int)a->kind < 0 || (int)a->kind >= TWMON_NKINDS)
    return TWB_EINVAL;
  twmon_vehicle *v = twmon__get_or_add(m, a->vehicle_id);
  if (v == NULL)
    return TWB_ENOMEM;
  if (a->alert_id >= m->next_id)
    m->next_id = a->alert_id + 1;
  twmon_slot *s = &v->slot[a->kind];
  if (a->state == tiltwin_ALERT_RAISED) {
    s->id = a->alert_id;
    s->raise_t_ns = a->raise_t_ns;
    twmon_hyst_set(&s->h, true);
  } else if (s->h.active && s->id == a->alert_id) {
    twmon_hyst_set(&s->h, false);
  }
  return 0;
}
