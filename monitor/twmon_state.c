/* twmon_state: one ChassisState in: validated, then it clears STALE_PLANT,
 * gives the measured tilt and steps DIVERGENCE. */
#include "twmon_core.h"

#include <stdio.h>
#include <string.h>

#include "twmon_internal.h"
#include "twmon_tilt.h"

_Static_assert(TW_VAL_COUNT <= 32, "rejected_seen holds one bit per tw_val_result");

/* A plant restart: seq back to 1 and time back; history starts over. */
static bool is_restart(const twmon_vehicle *v, const tiltwin_ChassisState *s)
{
  return v->have_state && s->seq == 1 && s->t_ns < v->state_t_ns;
}

/* Counts rejection r of v; *first (may be NULL) 1 when v had none of that kind yet. */
static void count_rejection(twmon *m, twmon_vehicle *v, tw_val_result r, int *first)
{
  m->st.states_rejected[r]++;
  if (first != NULL)
    *first = !(v->rejected_seen & (1u << r));
  v->rejected_seen |= 1u << r;
}

/* The tilt about the last estimate's axis, for the view. */
static void measure_tilt(twmon_vehicle *v, const tiltwin_ChassisState *s)
{
  if (v->est.valid)
    v->have_tilt = twmon_measured_tilt(s->att_q, v->est.axis_dir, &v->tilt) == 0 &&
                   twmon_measured_tilt_rate(s->att_q, s->gyro, v->est.axis_dir, &v->tilt_rate) == 0;
}

int twmon_on_state(twmon *m, const tiltwin_ChassisState *s, int64_t now_ns, int *first, char *detail,
                   size_t detail_len)
{
  twmon_vehicle *v = twmon__get_or_add(m, s->vehicle_id);
  if (first != NULL)
    *first = 0;
  if (v == NULL) {
    if (detail != NULL)
      snprintf(detail, detail_len, "out of memory");
    return TWB_ENOMEM;
  }
  bool restart = is_restart(v, s);
  tw_val_result r = tw_validate_state(s, &m->lim, v->have_state && !restart ? v->state_t_ns : INT64_MIN, detail,
                                      detail_len);
  if (r != TW_VAL_OK) {
    count_rejection(m, v, r, first);
    return TWB_EREJECTED;
  }
  if (restart) {
    m->st.plant_restarts++;
    v->ring_n = 0;
    v->have_lp = false;
  }
  int64_t prev_rx = v->state_rx_ns;
  m->st.states++;
  twmon__keep_attitude(v, s);
  v->have_state = true;
  v->state_t_ns = s->t_ns;
  v->state_rx_ns = now_ns;
  twmon__clear_stale(m, v, TWMON_SRC_PLANT, s->t_ns, now_ns, prev_rx);
  measure_tilt(v, s);
  twmon__step_divergence(m, v, s);
  twmon__compare_truth(m, v);
  return 0;
}
