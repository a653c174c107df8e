/* twmon_state: one ChassisState in: validated, then it clears STALE_PLANT,
 * gives the measured tilt and steps DIVERGENCE. */
#include "twmon_core.h"

#include <stdio.h>
#include <string.h>

#include "twmon_internal.h"
#include "twmon_tilt.h"

/* A plant restart: seq back to 1 and time back; history starts over. */
static bool is_restart(const twmon_vehicle *v, const tiltwin_ChassisState *s)
{
  return v->have_state && s->seq == 1 && s->t_ns < v->state_t_ns;
}

/* The tilt about the last estimate's axis, for the view. */
static void measure_tilt(twmon_vehicle *v, const tiltwin_ChassisState *s)
{
  if (v->est.valid)
    v->have_tilt = twmon_measured_tilt(s->att_q, v->est.axis_dir, &v->tilt) == 0 &&
                   twmon_measured_tilt_rate(s->att_q, s->gyro, v->est.axis_dir, &v->tilt_rate) == 0;
}

/* Validates s against v's state clock (a fresh one for a plant restart)
 * and moves it for an accepted one. */
static tw_val_result admit(twmon *m, twmon_vehicle *v, const tiltwin_ChassisState *s, int64_t now_ns, char *detail,
                           size_t detail_len)
{
  tw_val_clock fresh, *c = &v->clock[TWMON_SRC_PLANT];
  bool restart = is_restart(v, s);
  if (restart) {
    tw_val_clock_init(&fresh);
    c = &fresh;
  }
  tw_val_result r = tw_validate_state_at(s, &m->lim, c, now_ns, detail, detail_len);
  tw_val_clock_note(c, s->t_ns, now_ns, r);
  if (r == TW_VAL_OK && restart)
    v->clock[TWMON_SRC_PLANT] = fresh;
  return r;
}

/* The plant's clock went back (restarted, or re-based by the validator):
 * the kept predictions, the low-pass and the twin's time are another run's. */
static void start_over(twmon *m, twmon_vehicle *v)
{
  m->st.plant_restarts++;
  v->ring_n = 0;
  v->lp_pred.have = false;
  v->lp_imu.have = false;
  v->have_imu = false;
  v->impact_ns = 0;
  v->lp_restart = false;
  tw_val_clock_init(&v->clock[TWMON_SRC_TWIN]);
}

int twmon_on_state(twmon *m, const tiltwin_ChassisState *s, int64_t now_ns, int *first, char *detail,
                   size_t detail_len)
{
  twmon_vehicle *v;
  if (first != NULL)
    *first = 0;
  m->now_ns = now_ns;
  if (!twmon__serves(m, s->vehicle_id))
    return 0;
  if ((v = twmon__for_sample(m, s->vehicle_id, true, NULL)) == NULL) {
    if (detail != NULL)
      snprintf(detail, detail_len, "out of memory");
    return TWB_ENOMEM;
  }
  v->heard_ns = now_ns;
  tw_val_result r = admit(m, v, s, now_ns, detail, detail_len);
  if (r != TW_VAL_OK) {
    bool once = twmon__rejected(m, v, TWMON_SRC_PLANT, r);
    if (first != NULL)
      *first = once;
    return TWB_EREJECTED;
  }
  if (v->have_state && s->t_ns < v->state_t_ns)
    start_over(m, v);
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
