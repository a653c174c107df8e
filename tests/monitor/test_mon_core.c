/* Unit tests of twmon_core: TIP_WARNING storms, TIP_IMMINENT, STALE
 * raise/clear, restore from a log, rejections and time checks, vehicles that
 * leave or fall silent, validation against the truth. (DIVERGENCE:
 * test_mon_divergence.c; twmon_hyst and twmon_opts: test_mon_tilt.c.) */
#include <stdio.h>

#include "mon_fixture.h"
#include "twmon_snapshot.h"
#include "twm_margins.h"

/* ------------------------------------------------------------ TIP_WARNING */


/* A margin with +-30 % noise around its warning threshold crosses it
 * hundreds of times and gives exactly one alert; clearing needs 2 s above
 * the clear threshold. */
static void noisy_margin_one_alert(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  uint32_t x = 12345;
  int crossings = 0, below_prev = 0;
  int64_t t = 0;
  uint64_t seq = 1;
  for (; t < 20000 * MS; t += 10 * MS, seq++) {
    tiltwin_TwinEstimate e = estimate_at(1, seq, t, 0.0, &pts, 8);
    double drift = 1.15 - 0.3 * (double)t / (20000.0 * MS); /* mean from 15 % above to 15 % below */
    e.dyn_energy_margin = c.dem_warn * (drift + 0.6 * ((double)(lcg(&x) % 10001) / 10000.0 - 0.5));
    int below = e.dyn_energy_margin < c.dem_warn;
    crossings += seq > 1 && below != below_prev;
    below_prev = below;
    assert_int_equal(twmon_on_estimate(m, &e, t, NULL, 0), 0);
  }
  assert_true(crossings > 500);
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_RAISED), 1);
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_CLEARED), 0);
  int64_t high_from = t;
  for (; t < high_from + 3000 * MS; t += 10 * MS, seq++) {
    tiltwin_TwinEstimate e = estimate_at(1, seq, t, 0.0, &pts, 8);
    assert_int_equal(twmon_on_estimate(m, &e, t, NULL, 0), 0);
  }
  const tiltwin_Alert *cl = find(&s, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_CLEARED);
  assert_non_null(cl);
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_CLEARED), 1);
  assert_int_equal(cl->clear_t_ns, high_from + 2000 * MS);
  assert_int_equal(cl->alert_id, find(&s, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_RAISED)->alert_id);
  twmon_destroy(m);
}

/* The force-angle measure alone raises it too, after fa_hold (an impulsive
 * dip shorter than that raises nothing); the alert carries the value. */
static void force_angle_warning(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  for (int64_t k = 0; k <= 120; k++) { /* 0.3 s dip from 0.2 s, then a lasting one from 0.6 s */
    int64_t t = k * 10 * MS;
    tiltwin_TwinEstimate e = estimate_at(1, (uint64_t)k + 1, t, 0.0, &pts, 8);
    if ((t >= 200 * MS && t < 500 * MS) || t >= 600 * MS)
      e.fa_measure = 0.5 * c.fa_warn;
    twmon_on_estimate(m, &e, 0, NULL, 0);
  }
  assert_int_equal(s.n, 1);
  const tiltwin_Alert *a = find(&s, tiltwin_ALERT_TIP_WARNING, tiltwin_ALERT_RAISED);
  assert_non_null(a);
  assert_int_equal(a->raise_t_ns, 1100 * MS); /* the lasting dip's onset (0.6 s) + fa_hold (0.5 s) */
  assert_double_equal(a->value, 0.5 * c.fa_warn, 1e-9);
  assert_double_equal(a->threshold, c.fa_warn, 1e-9);
  assert_int_equal(a->severity, tiltwin_SEV_WARNING);
  twmon_destroy(m);
}

/* ------------------------------------------------------------ TIP_IMMINENT */

static void tip_imminent(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  uint64_t seq = 1;
  int64_t t = 0;
  /* a tip predicted beyond the horizon is not imminent */
  tiltwin_TwinEstimate e = estimate_at(4, seq++, t, 0.0, &pts, 8);
  e.tips_over = true;
  e.time_to_tip = 3.0;
  twmon_on_estimate(m, &e, t, NULL, 0);
  assert_int_equal(s.n, 0);
  /* within it: raised on the first sample; flickering keeps one alert */
  for (t = 10 * MS; t < 610 * MS; t += 10 * MS) {
    e = estimate_at(4, seq++, t, 0.0, &pts, 8);
    e.tips_over = (seq % 2) == 0;
    e.time_to_tip = 0.8;
    twmon_on_estimate(m, &e, t, NULL, 0);
  }
  const tiltwin_Alert *r = find(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_RAISED);
  assert_non_null(r);
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_RAISED), 1);
  assert_int_equal(r->severity, tiltwin_SEV_CRITICAL);
  assert_double_equal(r->value, 0.8, 1e-12);
  assert_double_equal(r->threshold, 2.0, 1e-12);
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_CLEARED), 0);
  /* no tip for tip_clear_hold: cleared exactly then */
  int64_t calm = t;
  for (; t < calm + 1500 * MS; t += 10 * MS) {
    e = estimate_at(4, seq++, t, 0.0, &pts, 8);
    twmon_on_estimate(m, &e, t, NULL, 0);
  }
  const tiltwin_Alert *cl = find(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_CLEARED);
  assert_non_null(cl);
  assert_int_equal(cl->clear_t_ns, calm + 1000 * MS);
  assert_int_equal(cl->alert_id, r->alert_id);
  assert_int_equal(cl->raise_t_ns, r->raise_t_ns);
  twmon_destroy(m);
}

/* ------------------------------------------------------------ STALE */

static void stale_raise_and_clear(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  uint64_t seq = 1;
  int64_t t;
  for (t = 0; t <= 1000 * MS; t += 10 * MS, seq++) {
    tiltwin_ChassisState a = state_at(1, seq, t, 0.0), b = state_at(2, seq, t, 0.0);
    twmon_on_state(m, &a, t, NULL, NULL, 0);
    if (t < 500 * MS)
      twmon_on_state(m, &b, t, NULL, NULL, 0);
  }
  twmon_sweep_stale(m, 560 * MS); /* vehicle 2 is 0.07 s old: not yet */
  assert_int_equal(s.n, 0);
  twmon_sweep_stale(m, 1000 * MS);
  assert_int_equal(s.n, 1);
  assert_int_equal(s.rec[0].vehicle_id, 2);
  assert_int_equal(s.rec[0].kind, tiltwin_ALERT_STALE_PLANT);
  assert_int_equal(s.rec[0].raise_t_ns, 490 * MS); /* its last data time */
  twmon_sweep_stale(m, 1000 * MS);                 /* no second alert */
  twmon_source_lost(m, 2, TWMON_SRC_PLANT, 1000 * MS);
  twmon_source_lost(m, 1, TWMON_SRC_TWIN, 1000 * MS); /* never had estimates: nothing */
  twmon_source_lost(m, 99, TWMON_SRC_PLANT, 1000 * MS); /* unknown vehicle */
  assert_int_equal(s.n, 1);
  tiltwin_ChassisState b = state_at(2, seq, t, 0.0);
  twmon_on_state(m, &b, t, NULL, NULL, 0);
  assert_int_equal(s.n, 2);
  assert_int_equal(s.rec[1].state, tiltwin_ALERT_CLEARED);
  assert_int_equal(s.rec[1].alert_id, s.rec[0].alert_id);
  assert_int_equal(s.rec[1].clear_t_ns, t);
  assert_int_equal(twmon_active_count(m, tiltwin_ALERT_STALE_PLANT), 0);
  twmon_destroy(m);
}

/* A status (deadline, lost writer) makes a vehicle stale at once, unless its
 * data is newer than the limit (the status is then about the past). */
static void stale_twin_from_status(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  tiltwin_TwinEstimate e = estimate_at(5, 1, 0, 0.0, &pts, 8);
  twmon_on_estimate(m, &e, 0, NULL, 0);
  twmon_source_lost(m, 5, TWMON_SRC_TWIN, 150 * MS); /* younger than the 0.2 s limit: a late status */
  assert_int_equal(s.n, 0);
  twmon_source_lost(m, 5, TWMON_SRC_TWIN, 250 * MS);
  assert_int_equal(s.n, 1);
  assert_int_equal(s.rec[0].kind, tiltwin_ALERT_STALE_TWIN);
  e = estimate_at(5, 2, 30 * MS, 0.0, &pts, 8);
  twmon_on_estimate(m, &e, 260 * MS, NULL, 0);
  assert_int_equal(s.n, 2);
  assert_int_equal(s.rec[1].state, tiltwin_ALERT_CLEARED);
  twmon_destroy(m);
}

/* Estimates that keep coming but fall behind the states (a twin working off
 * a backlog after a hang) are stale: raised by the first one more than
 * stale_twin behind the newest state (exactly that far is not), once, and
 * cleared by the first one back within it; a monitor without states takes
 * every estimate as current. */
static void stale_twin_behind(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  int64_t lim = (int64_t)(c.stale_twin * S), t = 0;
  uint64_t seq = 1;
  for (; t <= 3000 * MS; t += 10 * MS, seq++) {
    tiltwin_ChassisState st = state_at(7, seq, t, 0.0);
    assert_int_equal(twmon_on_state(m, &st, t, NULL, NULL, 0), 0);
  }
  t -= 10 * MS; /* the newest state's time */
  tiltwin_TwinEstimate e = estimate_at(7, 1, t - lim, 0.0, &pts, 8);
  assert_int_equal(twmon_on_estimate(m, &e, t, NULL, 0), 0);
  assert_int_equal(s.n, 0);
  e = estimate_at(7, 2, t - lim + 1 * MS, 0.0, &pts, 8); /* time goes on: the newer, nearer one */
  assert_int_equal(twmon_on_estimate(m, &e, t, NULL, 0), 0);
  assert_int_equal(s.n, 0);
  tiltwin_ChassisState st = state_at(7, seq++, t + 2000 * MS, 0.0); /* the twin stops keeping up */
  assert_int_equal(twmon_on_state(m, &st, t + 2000 * MS, NULL, NULL, 0), 0);
  int64_t behind = t - lim + 10 * MS; /* 2.19 s behind the new state */
  e = estimate_at(7, 3, behind, 0.0, &pts, 8);
  assert_int_equal(twmon_on_estimate(m, &e, t + 2000 * MS, NULL, 0), 0);
  assert_int_equal(s.n, 1);
  assert_int_equal(s.rec[0].kind, tiltwin_ALERT_STALE_TWIN);
  assert_int_equal(s.rec[0].state, tiltwin_ALERT_RAISED);
  assert_int_equal(s.rec[0].raise_t_ns, behind);
  assert_double_equal(s.rec[0].value, 2.19, 1e-9);
  assert_double_equal(s.rec[0].threshold, c.stale_twin, 1e-12);
  twmon_snapshot snap;
  assert_int_equal(twmon_snapshot_take(m, t + 2000 * MS, &snap), 0);
  assert_double_equal(twmon_snapshot_find(&snap, 7)->twin_lag, 2.19, 1e-9); /* what /metrics shows */
  twmon_snapshot_free(&snap);
  e = estimate_at(7, 4, behind + 1000 * MS, 0.0, &pts, 8); /* still 1.19 s behind: no second alert */
  assert_int_equal(twmon_on_estimate(m, &e, t + 2000 * MS, NULL, 0), 0);
  assert_int_equal(s.n, 1);
  e = estimate_at(7, 5, t + 2000 * MS - lim, 0.0, &pts, 8); /* caught up */
  assert_int_equal(twmon_on_estimate(m, &e, t + 2001 * MS, NULL, 0), 0);
  assert_int_equal(s.n, 2);
  assert_int_equal(s.rec[1].state, tiltwin_ALERT_CLEARED);
  assert_int_equal(s.rec[1].alert_id, s.rec[0].alert_id);
  assert_int_equal(s.rec[1].clear_t_ns, t + 2000 * MS - lim);
  for (uint64_t k = 1; k <= 3; k++) { /* vehicle 8 has no states: its old estimates are not behind anything */
    e = estimate_at(8, k, (int64_t)k * 10 * MS, 0.0, &pts, 8);
    assert_int_equal(twmon_on_estimate(m, &e, t + 2001 * MS, NULL, 0), 0);
  }
  assert_int_equal(s.n, 2);
  assert_int_equal(twmon_snapshot_take(m, t + 2001 * MS, &snap), 0);
  assert_double_equal(twmon_snapshot_find(&snap, 7)->twin_lag, 0.2, 1e-9);
  assert_true(isnan(twmon_snapshot_find(&snap, 8)->twin_lag));
  twmon_snapshot_free(&snap);
  twmon_destroy(m);
}

/* A lost writer makes exactly the vehicles it served stale. */
static void stale_by_lost_writer(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  for (uint32_t vid = 1; vid <= 4; vid++) {
    tiltwin_ChassisState st = state_at(vid, 1, 10 * MS, 0.0);
    twmon_on_state(m, &st, 0, NULL, NULL, 0);
    twmon_note_writer(m, vid, TWMON_SRC_PLANT, vid <= 2 ? 11 : 12);
  }
  twmon_writer_lost(m, TWMON_SRC_PLANT, 12, 1000 * MS);
  twmon_writer_lost(m, TWMON_SRC_TWIN, 11, 1000 * MS); /* no estimates from it: nothing */
  assert_int_equal(s.n, 2);
  assert_int_equal(s.rec[0].vehicle_id, 3);
  assert_int_equal(s.rec[1].vehicle_id, 4);
  assert_int_equal(s.rec[0].kind, tiltwin_ALERT_STALE_PLANT);
  twmon_destroy(m);
}

/* A vehicle's estimates from another writer than its last ones count one
 * handover each time (the standby takes over, the primary takes back); its
 * first writer and the plant's writers count none. */
static void handovers_counted(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  static const uint64_t writers[] = {21, 21, 22, 22, 21, 21};
  for (uint32_t vid = 1; vid <= 2; vid++) {
    tiltwin_ChassisState st = state_at(vid, 1, 10 * MS, 0.0);
    twmon_on_state(m, &st, 0, NULL, NULL, 0);
    twmon_note_writer(m, vid, TWMON_SRC_PLANT, vid);
  }
  for (size_t i = 0; i < sizeof writers / sizeof writers[0]; i++)
    twmon_note_writer(m, 1, TWMON_SRC_TWIN, writers[i]); /* vehicle 1: away and back */
  twmon_note_writer(m, 2, TWMON_SRC_TWIN, 22);           /* vehicle 2: one writer all along */
  twmon_note_writer(m, 2, TWMON_SRC_TWIN, 22);
  twmon_note_writer(m, 2, TWMON_SRC_PLANT, 7);           /* a new plant writer: no twin handover */
  twmon_note_writer(m, 9, TWMON_SRC_TWIN, 23);           /* an unknown vehicle: nothing */
  assert_int_equal(twmon_get_stats(m)->twin_handovers, 2);
  twmon_destroy(m);
}

/* At a take-back the primary and the standby may both answer one state:
 * the second of them, from another writer than the accepted one, is ignored
 * and counted, not rejected (its writer then the vehicle's, as the monitor's
 * loop notes it); a writer repeating its own time is rejected; without a
 * writer (0) the time rule alone holds. */
static void handover_repeat_ignored(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  const twmon_stats *st = twmon_get_stats(m);
  struct {
    uint64_t seq, writer;
    int64_t t_ms;
    int rc;
  } in[] = {{1, 21, 10, 0},  {2, 21, 20, 0},  /* the standby serves the vehicle */
            {3, 22, 20, 0},                   /* the primary back, the same state: ignored, a handover */
            {4, 22, 20, TWB_EREJECTED},       /* the primary's own time again: rejected */
            {5, 22, 30, 0},                   /* the primary's next state: accepted */
            {6, 0, 30, TWB_EREJECTED}};       /* no writer known: the time rule */
  for (size_t i = 0; i < sizeof in / sizeof in[0]; i++) {
    tiltwin_TwinEstimate e = estimate_at(1, in[i].seq, in[i].t_ms * MS, 0.0, &pts, 8);
    assert_int_equal(twmon_on_estimate_from(m, &e, in[i].writer, in[i].t_ms * MS, NULL, 0), in[i].rc);
    if (in[i].rc == 0)
      twmon_note_writer(m, 1, TWMON_SRC_TWIN, in[i].writer);
  }
  assert_int_equal(st->handover_repeats, 1);
  assert_int_equal(st->estimates_rejected[TW_VAL_TIME_REPEATED], 2);
  assert_int_equal(st->estimates, 3);
  assert_int_equal(st->twin_handovers, 1);
  twmon_destroy(m);
}

/* ------------------------------------------------------------ recording */

/* A refused record is retried: the alert is raised once, ids have no gaps. */
static void emit_failure_retried(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  s.refuse = 2;
  for (int k = 0; k < 4; k++) {
    tiltwin_TwinEstimate e = estimate_at(1, (uint64_t)k + 1, k * 10 * MS, 0.0, &pts, 8);
    e.tips_over = true;
    e.time_to_tip = 0.5;
    twmon_on_estimate(m, &e, 0, NULL, 0);
  }
  assert_int_equal(s.n, 1);
  assert_int_equal(s.rec[0].alert_id, 1);
  assert_int_equal(s.rec[0].raise_t_ns, 20 * MS);
  assert_int_equal(twmon_get_stats(m)->emit_failures, 2);
  twmon_destroy(m);
}

/* Restored from a log: ids continue, an open alert is cleared with its own id. */
static void restore_continues(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  tiltwin_Alert a;
  memset(&a, 0, sizeof a);
  a.vehicle_id = 3;
  a.alert_id = 6;
  a.kind = tiltwin_ALERT_DIVERGENCE;
  a.state = tiltwin_ALERT_RAISED;
  assert_int_equal(twmon_restore(m, &a), 0);
  a.state = tiltwin_ALERT_CLEARED;
  assert_int_equal(twmon_restore(m, &a), 0);
  a.alert_id = 7;
  a.kind = tiltwin_ALERT_TIP_IMMINENT;
  a.state = tiltwin_ALERT_RAISED;
  a.raise_t_ns = 5;
  assert_int_equal(twmon_restore(m, &a), 0);
  assert_int_equal(twmon_active_count(m, tiltwin_ALERT_TIP_IMMINENT), 1);
  assert_int_equal(twmon_active_count(m, tiltwin_ALERT_DIVERGENCE), 0);
  /* still tipping: no second raise; a new kind gets id 8 */
  tiltwin_TwinEstimate e = estimate_at(3, 1, 0, 0.0, &pts, 8);
  e.tips_over = true;
  e.time_to_tip = 0.5;
  e.dyn_energy_margin = -1.0;
  for (int64_t t = 0; t <= 100 * MS; t += 10 * MS) {
    e.t_ns = t;
    twmon_on_estimate(m, &e, t, NULL, 0);
  }
  assert_int_equal(s.n, 1);
  assert_int_equal(s.rec[0].kind, tiltwin_ALERT_TIP_WARNING);
  assert_int_equal(s.rec[0].alert_id, 8);
  for (int64_t t = 200 * MS; t <= 1300 * MS; t += 10 * MS) {
    tiltwin_TwinEstimate calm = estimate_at(3, 2, t, 0.0, &pts, 8);
    twmon_on_estimate(m, &calm, t, NULL, 0);
  }
  const tiltwin_Alert *cl = find(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_CLEARED);
  assert_non_null(cl);
  assert_int_equal(cl->alert_id, 7);
  assert_int_equal(cl->raise_t_ns, 5);
  a.kind = (tiltwin_AlertKind)9;
  assert_int_equal(twmon_restore(m, &a), TWB_EINVAL);
  twmon_destroy(m);
}

/* ------------------------------------------------------------ rejections */

static void garbage_rejected_and_counted(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  char why[160];
  int first = -1;
  tiltwin_ChassisState st = state_at(1, 1, 100 * MS, 0.0);
  assert_int_equal(twmon_on_state(m, &st, 0, &first, why, sizeof why), 0);
  st = state_at(1, 2, 110 * MS, 0.0);
  st.gyro[1] = NAN;
  assert_int_equal(twmon_on_state(m, &st, 0, &first, why, sizeof why), TWB_EREJECTED);
  assert_int_equal(first, 1);
  assert_non_null(strstr(why, "nonfinite: gyro"));
  assert_int_equal(twmon_on_state(m, &st, 0, &first, why, sizeof why), TWB_EREJECTED);
  assert_int_equal(first, 0);
  st = state_at(1, 3, 50 * MS, 0.0);
  assert_int_equal(twmon_on_state(m, &st, 0, &first, why, sizeof why), TWB_EREJECTED);
  assert_int_equal(first, 1);
  assert_non_null(strstr(why, "time-backwards"));
  /* a plant restart (seq 1 again) is accepted */
  st = state_at(1, 1, 0, 0.0);
  assert_int_equal(twmon_on_state(m, &st, 0, &first, why, sizeof why), 0);
  const twmon_stats *sts = twmon_get_stats(m);
  assert_int_equal(sts->states, 2);
  assert_int_equal(sts->states_rejected[TW_VAL_NONFINITE], 2);
  assert_int_equal(sts->states_rejected[TW_VAL_TIME_BACKWARDS], 1);
  assert_int_equal(sts->plant_restarts, 1);
  /* estimates: NaN margin, non-unit axis, unordered trajectory */
  tw_traj_store pts;
  tiltwin_TwinEstimate e = estimate_at(1, 1, 0, 0.0, &pts, 8);
  e.fa_measure = NAN;
  assert_int_equal(twmon_on_estimate(m, &e, 0, why, sizeof why), TWB_EREJECTED);
  e = estimate_at(1, 1, 0, 0.0, &pts, 8);
  e.axis_dir[1] = 0.5;
  assert_int_equal(twmon_on_estimate(m, &e, 0, why, sizeof why), TWB_EREJECTED);
  assert_string_equal(why, "estimate field axis_dir: not a unit vector"); /* the monitor logs this text */
  e = estimate_at(1, 1, 0, 0.0, &pts, 8);
  pts.t[3] = 0.0f;
  assert_int_equal(twmon_on_estimate(m, &e, 0, why, sizeof why), TWB_EREJECTED);
  assert_int_equal(sts->estimates_rejected[TW_VAL_NONFINITE], 1);
  assert_int_equal(sts->estimates_rejected[TW_VAL_AXIS_NORM], 1);
  assert_int_equal(sts->estimates_rejected[TW_VAL_TRAJ_ORDER], 1);
  assert_int_equal(s.n, 0);
  twmon_destroy(m);
}

/* Estimate times per vehicle like state times: backwards, repeated, a jump
 * into the far future and one running ahead of the monitor's clock are
 * rejected, counted by reason, reported once per vehicle and reason; a
 * polluted vehicle takes its next good sample. */
static void time_checks_and_recovery(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  char why[160];
  tw_traj_store pts;
  const int64_t te[] = {100 * MS, 90 * MS, 80 * MS, 100 * MS, INT64_MAX, 3000 * MS, 110 * MS};
  const int want[] = {TW_VAL_OK, TW_VAL_TIME_BACKWARDS, TW_VAL_TIME_BACKWARDS, TW_VAL_TIME_REPEATED,
                      TW_VAL_TIME_JUMP, TW_VAL_TIME_AHEAD, TW_VAL_OK};
  for (int k = 0; k < 7; k++) {
    tiltwin_TwinEstimate e = estimate_at(3, (uint64_t)k + 1, te[k], 0.0, &pts, 8);
    assert_int_equal(twmon_on_estimate(m, &e, (100 + k) * MS, why, sizeof why), want[k] ? TWB_EREJECTED : 0);
    if (want[k] != TW_VAL_OK && k != 2)
      assert_non_null(strstr(why, tw_val_name((tw_val_result)want[k])));
    else
      assert_string_equal(why, ""); /* accepted, or the same reason again: only counted */
  }
  const twmon_stats *sts = twmon_get_stats(m);
  assert_int_equal(sts->estimates, 2);
  assert_int_equal(sts->estimates_rejected[TW_VAL_TIME_BACKWARDS], 2);
  assert_int_equal(sts->estimates_rejected[TW_VAL_TIME_JUMP], 1);
  assert_int_equal(sts->estimates_rejected[TW_VAL_TIME_AHEAD], 1);
  /* states: a future one, one with a sensor status, then the next good one */
  const int64_t ts[] = {1 * S, INT64_MAX, 1 * S + 20 * MS, 1 * S + 30 * MS};
  const int wst[] = {TW_VAL_OK, TW_VAL_TIME_JUMP, TW_VAL_STATUS, TW_VAL_OK};
  for (int k = 0; k < 4; k++) {
    tiltwin_ChassisState st = state_at(3, (uint64_t)k + 1, ts[k], 0.0);
    st.status = k == 2 ? 0x2 : 0;
    assert_int_equal(twmon_on_state(m, &st, 1 * S + k * 10 * MS, NULL, NULL, 0), wst[k] ? TWB_EREJECTED : 0);
    assert_int_equal(sts->states_rejected[wst[k]], wst[k] ? 1 : 0);
  }
  assert_int_equal(sts->states, 2);
  assert_int_equal(s.n, 0);
  twmon_destroy(m);
}

/* ------------------------------------------------------------ leaving, silence */

/* A vehicle whose run ended (its state disposed, TIP_IMMINENT active) is
 * cleared and forgotten; the twin's last estimate of it, which comes after
 * the dispose, raises nothing; a new run (its state) brings it back. */
static void left_vehicle_raises_nothing(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  tiltwin_ChassisState st = state_at(2, 1, 10 * MS, 0.0);
  tiltwin_TwinEstimate e = estimate_at(2, 1, 10 * MS, 0.0, &pts, 8);
  e.tips_over = true;
  e.time_to_tip = 0.5;
  assert_int_equal(twmon_on_state(m, &st, 10 * MS, NULL, NULL, 0), 0);
  assert_int_equal(twmon_on_estimate(m, &e, 10 * MS, NULL, 0), 0);
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_RAISED), 1);
  twmon_vehicle_left(m, 2); /* the plant disposed it */
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_CLEARED), 1);
  e = estimate_at(2, 2, 20 * MS, 1.5, &pts, 8); /* the twin's last: tip-over in 0.00 s */
  e.tips_over = true;
  e.time_to_tip = 0.0;
  assert_int_equal(twmon_on_estimate(m, &e, 21 * MS, NULL, 0), 0);
  twmon_vehicle_left(m, 2); /* the twin disposed its estimate */
  assert_int_equal(s.n, 2);
  assert_int_equal(twmon_vehicle_count(m), 0);
  assert_int_equal(twmon_get_stats(m)->estimates_after_leave, 1);
  st = state_at(2, 1, 10 * MS, 0.0);
  assert_int_equal(twmon_on_state(m, &st, 5 * S, NULL, NULL, 0), 0);
  e = estimate_at(2, 1, 10 * MS, 0.0, &pts, 8);
  e.tips_over = true;
  e.time_to_tip = 0.5;
  assert_int_equal(twmon_on_estimate(m, &e, 5 * S, NULL, 0), 0);
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_RAISED), 2);
  twmon_destroy(m);
}

/* A monitor of shard 1/2 (vehicles with an odd bucket) ignores the states,
 * estimates and truths of vehicle 2, even a tipping one, and counts them;
 * vehicle 3 it monitors. */
static void outside_shard_ignored(void **state)
{
  (void)state;
  sink s;
  memset(&s, 0, sizeof s);
  twmon_config c = twmon_config_default();
  c.shard = (tw_shard){1, 2};
  twmon *m = twmon_create(&c, sink_emit, &s);
  assert_non_null(m);
  tw_traj_store pts;
  for (uint32_t id = 2; id <= 3; id++) {
    tiltwin_ChassisState st = state_at(id, 1, 10 * MS, 0.0);
    tiltwin_TwinEstimate e = estimate_at(id, 1, 10 * MS, 0.0, &pts, 8);
    tiltwin_PlantTruth tr;
    memset(&tr, 0, sizeof tr);
    tr.vehicle_id = id;
    tr.seq = 1;
    e.tips_over = true;
    e.time_to_tip = 0.5;
    assert_int_equal(twmon_on_state(m, &st, 10 * MS, NULL, NULL, 0), 0);
    assert_int_equal(twmon_on_estimate(m, &e, 10 * MS, NULL, 0), 0);
    twmon_on_truth(m, &tr);
  }
  assert_int_equal(twmon_vehicle_count(m), 1);
  assert_int_equal(twmon_get_stats(m)->outside_shard, 3);
  assert_int_equal(count(&s, tiltwin_ALERT_TIP_IMMINENT, tiltwin_ALERT_RAISED), 1);
  assert_int_equal(s.rec[0].vehicle_id, 3);
  twmon_destroy(m);
}

/* 10 000 vehicle ids, one state each, then silence: after evict_after the
 * table is empty, and its memory does not grow over repeated sprays. */
static void silent_vehicles_evicted(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  size_t cap = 0;
  for (int64_t round = 0; round < 3; round++) {
    int64_t t0 = round * 100 * S;
    for (uint32_t id = 1; id <= 10000; id++) {
      tiltwin_ChassisState st = state_at(id * 3 + (uint32_t)round, 1, 10 * MS, 0.0);
      assert_int_equal(twmon_on_state(m, &st, t0, NULL, NULL, 0), 0);
    }
    assert_int_equal(twmon_vehicle_count(m), 10000);
    assert_int_equal(twmon_evict(m, t0 + 59 * S), 0);
    assert_int_equal(twmon_evict(m, t0 + 61 * S), 10000);
    assert_int_equal(twmon_vehicle_count(m), 0);
    if (round == 0)
      cap = twmon_vehicle_capacity(m);
    assert_int_equal(twmon_vehicle_capacity(m), cap);
  }
  assert_true(cap >= 10000 && cap <= 16384);
  assert_int_equal(twmon_get_stats(m)->evicted, 30000);
  assert_int_equal(s.n, 0);
  twmon_destroy(m);
}

/* A silent vehicle's active alerts are cleared before it is forgotten; a
 * clear that is not recorded keeps it, to be tried again. */
static void eviction_clears_alerts_first(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tiltwin_ChassisState st = state_at(5, 1, 10 * MS, 0.0);
  assert_int_equal(twmon_on_state(m, &st, 0, NULL, NULL, 0), 0);
  twmon_sweep_stale(m, 1 * S);
  assert_int_equal(count(&s, tiltwin_ALERT_STALE_PLANT, tiltwin_ALERT_RAISED), 1);
  s.refuse = 1;
  assert_int_equal(twmon_evict(m, 61 * S), 0);
  assert_int_equal(twmon_vehicle_count(m), 1);
  assert_int_equal(twmon_evict(m, 62 * S), 1);
  assert_int_equal(s.n, 2);
  assert_int_equal(s.rec[1].state, tiltwin_ALERT_CLEARED);
  assert_int_equal(s.rec[1].alert_id, s.rec[0].alert_id);
  assert_non_null(strstr(s.rec[1].reason, "evicted"));
  assert_int_equal(twmon_vehicle_count(m), 0);
  twmon_destroy(m);
}

/* ------------------------------------------------------------ fleet, validation */

static void many_vehicles_sorted(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  for (int k = 0; k < 3000; k++) {
    uint32_t vid = (uint32_t)((k * 7919) % 3000) + 1;
    tiltwin_ChassisState st = state_at(vid, 1, 10 * MS, 0.0);
    twmon_on_state(m, &st, 0, NULL, NULL, 0);
  }
  assert_int_equal(twmon_vehicle_count(m), 3000);
  char line[256];
  unsigned prev = 0, id = 0;
  for (size_t i = 0; i < 3000; i++) {
    assert_int_equal(twmon_view_line(m, i, line, sizeof line, NULL), 0);
    assert_int_equal(sscanf(line, "vehicle %u", &id), 1);
    assert_true(id > prev);
    prev = id;
  }
  assert_int_equal(twmon_view_line(m, 3000, line, sizeof line, NULL), TWB_EINVAL);
  twmon_vehicle_left(m, 1500);
  assert_int_equal(twmon_vehicle_count(m), 2999);
  twmon_destroy(m);
}

/* The machine heads psi = 0.6 rad in the world: the truth (world G) is brought
 * into the twin's heading-free frame with the state's attitude before comparing. */
static void validation_against_truth(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  tw_traj_store pts;
  const double psi = 0.6, cp = cos(psi), sp = sin(psi);
  tiltwin_ChassisState st = state_at(1, 42, 420 * MS, 0.0);
  st.att_q[0] = cos(psi / 2);
  st.att_q[3] = sin(psi / 2);
  assert_int_equal(twmon_on_state(m, &st, 0, NULL, NULL, 0), 0);
  tiltwin_PlantTruth tr;
  memset(&tr, 0, sizeof tr);
  tr.vehicle_id = 1;
  tr.seq = 42;
  const double dl[3] = {cos(0.1), sin(0.1), 0.0}; /* in Gl: 0.1 rad off the twin's +x */
  tr.axis_dir[0] = cp * dl[0] - sp * dl[1];
  tr.axis_dir[1] = sp * dl[0] + cp * dl[1];
  const double rel[3] = {0.0, -1.25, -1.4}; /* axis point relative to the CoM, in Gl */
  tr.com[0] = 10.0; /* the truth is in world G, the twin's frame has its origin at O */
  tr.com[1] = 5.0;
  tr.com[2] = 1.4;
  tr.axis_point[0] = tr.com[0] + cp * rel[0] - sp * rel[1];
  tr.axis_point[1] = tr.com[1] + sp * rel[0] + cp * rel[1];
  tr.axis_point[2] = tr.com[2] + rel[2];
  tr.static_margin = 1.25;
  twmon_on_truth(m, &tr);
  tiltwin_TwinEstimate e = estimate_at(1, 42, 420 * MS, 0.0, &pts, 8);
  twmon_on_estimate(m, &e, 0, NULL, 0);
  const twmon_stats *sts = twmon_get_stats(m);
  assert_int_equal(sts->val_axis_angle.n, 1);
  assert_double_equal(sts->val_axis_angle.max_abs, 0.1, 1e-12);
  assert_double_equal(sts->val_margin.sum, 1.3 - 1.25, 1e-12);
  /* relative to its CoM, the twin's axis is 1.3 m right at -1.3 m height, the truth's
   * 1.25 m right at -1.4 m, turned 0.1 rad about z: lines cross in plan, 0.1 m apart in z */
  assert_double_equal(sts->val_axis_dist.max_abs, 0.1, 1e-9);
  twmon_on_truth(m, &tr); /* the same seq is compared once */
  assert_int_equal(sts->val_axis_angle.n, 1);
  tr.seq = 43; /* no accepted state 43: no attitude, no comparison */
  e.state_seq = 43;
  e.t_ns = 430 * MS;
  twmon_on_truth(m, &tr);
  twmon_on_estimate(m, &e, 0, NULL, 0);
  assert_int_equal(sts->val_axis_angle.n, 1);
  /* past TWM_FOOTPRINT_ROLL_MAX the truth's footprint has no meaning: not
   * compared; just below it, compared */
  static const double roll[] = {TWM_FOOTPRINT_ROLL_MAX + 0.01, TWM_FOOTPRINT_ROLL_MAX - 0.01};
  for (int k = 0; k < 2; k++) {
    uint64_t seq = 44 + (uint64_t)k;
    st = state_at(1, seq, (int64_t)seq * 10 * MS, 0.0);
    st.att_q[0] = cos(psi / 2);
    st.att_q[3] = sin(psi / 2);
    assert_int_equal(twmon_on_state(m, &st, 0, NULL, NULL, 0), 0);
    tr.seq = seq;
    tr.tilt_angle = roll[k];
    twmon_on_truth(m, &tr);
    e = estimate_at(1, seq, (int64_t)seq * 10 * MS, 0.0, &pts, 8);
    twmon_on_estimate(m, &e, 0, NULL, 0);
    assert_int_equal(sts->val_compared, (uint64_t)(1 + k));
  }
  twmon_destroy(m);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(noisy_margin_one_alert),
    cmocka_unit_test(force_angle_warning),     cmocka_unit_test(tip_imminent),
    cmocka_unit_test(stale_raise_and_clear),   cmocka_unit_test(stale_twin_from_status),
    cmocka_unit_test(stale_twin_behind),       cmocka_unit_test(stale_by_lost_writer),
    cmocka_unit_test(handovers_counted),       cmocka_unit_test(handover_repeat_ignored),
    cmocka_unit_test(emit_failure_retried),    cmocka_unit_test(restore_continues),
    cmocka_unit_test(garbage_rejected_and_counted), cmocka_unit_test(time_checks_and_recovery),
    cmocka_unit_test(left_vehicle_raises_nothing), cmocka_unit_test(outside_shard_ignored), cmocka_unit_test(silent_vehicles_evicted),
    cmocka_unit_test(eviction_clears_alerts_first), cmocka_unit_test(many_vehicles_sorted),
    cmocka_unit_test(validation_against_truth),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
