/* twmon_hyst: raise/clear hysteresis with hold times. */
#include "twmon_hyst.h"

twmon_hyst_event twmon_hyst_step(twmon_hyst *h, const twmon_hyst_cfg *cfg, bool raise_cond, bool clear_cond,
                                 int64_t t_ns)
{
  bool cond = h->active ? clear_cond : raise_cond;
  int64_t hold = h->active ? cfg->clear_hold_ns : cfg->raise_hold_ns;
  if (!cond) {
    h->pending = false;
    return TWMON_HYST_NONE;
  }
  if (!h->pending || t_ns < h->since_ns) {
    h->pending = true;
    h->since_ns = t_ns;
  }
  if (t_ns - h->since_ns < hold)
    return TWMON_HYST_NONE;
  return h->active ? TWMON_HYST_CLEAR : TWMON_HYST_RAISE;
}

void twmon_hyst_set(twmon_hyst *h, bool active)
{
  h->active = active;
  h->pending = false;
}
