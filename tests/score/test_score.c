#include <string.h>
/* tiltwin-score's library: plant -> engine -> monitor core in one process,
 * scored against the truth, on shipped scenarios whose outcome is known. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "tw_test.h"
#include "tws_score.h"

#define SCEN TILTWIN_SOURCE_DIR "/config/scenarios/"

static void run(const char *const *paths, int n, tws_result *r)
{
  tws_opts o = {.scenarios = paths, .n_scenarios = n};
  char err[256];
  int rc = tws_run(&o, r, err, sizeof err);
  if (rc != 0)
    print_error("%s\n", err);
  assert_int_equal(rc, 0);
}

/* A machine standing still on flat ground: nothing to alert, and the
 * estimate matches the truth on every sample. */
static void test_idle_is_quiet(void **state)
{
  (void)state;
  const char *p[] = {SCEN "idle_flat.json"};
  tws_result r;
  run(p, 1, &r);
  assert_int_equal(r.n, 1);
  const tws_vehicle *v = &r.v[0];
  for (int k = 0; k < TWMON_NKINDS; k++)
    assert_int_equal(v->raised[k], 0);
  assert_false(v->tipped);
  assert_true(isnan(tws_lead(v)));
  assert_true(v->compared > 100);
  assert_double_equal(tws_loaded_share(v), 1.0, 0.0);
  assert_true(tws_margin_rms(v) < 1e-3);
  assert_double_equal(tws_margin_rms_same(v), tws_margin_rms(v), 0.0); /* every sample has the same wheels */
  assert_int_equal(v->light_n, 0);
  assert_double_equal(tws_margin_light_share(v), 0.0, 0.0);
  tws_result_free(&r);
}

/* The static margin's error split by the loaded wheels (docs/twin.md): on
 * the paper's obstacle the few samples with a wheel classed otherwise than
 * the truth (a load between the two contact thresholds) make most of the
 * rms; where the wheels agree it is the polygon's own error, under 0.1 m. */
static void test_margin_error_split(void **state)
{
  (void)state;
  const char *p[] = {SCEN "paper_obstacle.json"};
  tws_result r;
  run(p, 1, &r);
  const tws_vehicle *v = &r.v[0];
  assert_true(v->margin_same_n < v->margin_n && v->margin_same_n > v->margin_n * 9 / 10);
  assert_true(tws_margin_rms_same(v) > 0.0 && tws_margin_rms_same(v) < 0.1);
  assert_true(tws_margin_rms(v) > 2.0 * tws_margin_rms_same(v));
  tws_result_free(&r);
}

/* Which part of the split: with grip tyres most samples with other wheels
 * than the truth's are the estimate misreading a load at the strike (in
 * its one-wheel phases, whose margin is not scored, so they need not make
 * most of the margin's error); with the ADAMS tyre, whose strike throws
 * the machine, most samples and most of the error are wheels the truth
 * loads with less than the twin's threshold and the twin takes for
 * unloaded (the two thresholds). */
static void test_margin_error_light(void **state)
{
  (void)state;
  const char *grip[] = {SCEN "paper_obstacle.json"}, *adams[] = {SCEN "paper_obstacle_adams.json"};
  tws_result r;
  run(grip, 1, &r);
  const tws_vehicle *v = &r.v[0];
  uint64_t differ = v->compared - v->same_loaded;
  assert_true(differ > 0 && v->light_n < differ / 2);
  assert_true(differ <= v->compared / 50); /* 5 of 600 (13 before the legs' turning was in the balance) */
  tws_result_free(&r);
  run(adams, 1, &r);
  v = &r.v[0];
  differ = v->compared - v->same_loaded;
  assert_true(v->light_n > differ / 2 && v->light_n <= differ);
  assert_true(tws_margin_light_share(v) > 0.5 && tws_margin_light_share(v) <= 1.0);
  tws_result_free(&r);
}

/* The slope tip-over beside an idle machine: the tip-over is seen, its CoM
 * crosses the axis before the tilt reaches the tipover angle, TIP_IMMINENT
 * comes before the crossing, and only that vehicle alerts. */
static void test_slope_tips(void **state)
{
  (void)state;
  const char *p[] = {SCEN "slope_tipover.json", SCEN "demo/idle.json"};
  tws_result r;
  run(p, 2, &r);
  assert_int_equal(r.n, 2);
  const tws_vehicle *v = &r.v[0], *idle = &r.v[1];
  assert_true(v->tipped);
  assert_true(v->cross_t > 1.0 && v->cross_t < v->tip_t);
  assert_true(v->tip_t < 5.0);
  assert_true(v->peak_tilt > 0.5);
  assert_int_equal(v->raised[tiltwin_ALERT_TIP_IMMINENT], 1);
  assert_true(tws_lead(v) > 0.2 && tws_lead(v) < 3.0);
  /* issue 12's bar: TIP_IMMINENT no later than 50 ms after the tip became
   * inevitable (the true dynamic energy margin negative from then on) */
  assert_true(v->inevitable_t > 1.0 && v->inevitable_t < v->cross_t);
  assert_true(tws_after_inevitable(v) <= 0.05 && tws_after_inevitable(v) > -1.0);
  assert_true(v->imminent_ttt > 0.0 && v->imminent_ttt < 3.0);
  assert_double_equal(tws_true_ttt(v), v->cross_t - v->first_raise_t[tiltwin_ALERT_TIP_IMMINENT], 1e-12);
  /* every estimate from the first TIP_IMMINENT to the crossing (100 Hz) is
   * scored, each against its own remaining time */
  assert_int_equal(v->alert_n, (uint32_t)lround(100.0 * tws_true_ttt(v)));
  assert_true(v->alert_tips >= 1 && v->alert_tips <= v->alert_n);
  assert_true(v->alert_within <= v->alert_tips);
  assert_true(v->alert_err_median >= -1.0 && v->alert_err_median < 3.0);
  assert_int_equal(v->raised[tiltwin_ALERT_STALE_PLANT], 0); /* it left the fleet: no stale alert */
  assert_true(tws_loaded_share(v) > 0.5 && tws_loaded_share(v) <= 1.0);
  assert_false(idle->tipped);
  for (int k = 0; k < TWMON_NKINDS; k++)
    assert_int_equal(idle->raised[k], 0);
  assert_int_equal(idle->alert_n, 0);
  assert_true(isnan(idle->alert_err_median));
  tws_result_free(&r);
}

/* The tilt table tips the machine over slowly: issue 12's bar for a tip-over
 * that becomes inevitable late is TIP_IMMINENT at least 1.0 s before the
 * CoM crosses the axis (1.19 s today), and the crossing and the moment of no
 * return come together at the end of the roll-over, not at the tipover angle.
 * The static margin is scored while the roll is below TWM_FOOTPRINT_ROLL_MAX:
 * past it the lifted wheels' ground points lie beyond the loaded edge and
 * the truth's footprint margin flips sign (errors of 2.27 m when scored). */
static void test_tilt_table_lead(void **state)
{
  (void)state;
  const char *p[] = {SCEN "tilt_table.json"};
  tws_result r;
  run(p, 1, &r);
  const tws_vehicle *v = &r.v[0];
  assert_true(v->tipped);
  assert_true(v->cross_t > 30.0 && v->cross_t < v->tip_t - 1.0);
  assert_true(v->inevitable_t <= v->cross_t + 0.05 && v->inevitable_t > v->cross_t - 1.0);
  assert_true(tws_lead(v) >= 1.0 && tws_lead(v) < 10.0);
  /* TIP_IMMINENT as soon as the twin sees the energy to tip over, not after
   * it reused a prediction from below the barrier (0.04 s later, when it did) */
  assert_true(v->over_t > 30.0 && v->over_t < v->cross_t);
  assert_true(v->first_raise_t[tiltwin_ALERT_TIP_IMMINENT] <= v->over_t + 1e-9);
  assert_true(v->first_raise_t[tiltwin_ALERT_TIP_IMMINENT] > v->over_t - 0.5);
  assert_true(v->margin_n > v->compared * 9 / 10 && v->margin_n < v->compared);
  assert_true(v->margin_max < 0.5);
  tws_result_free(&r);
}

/* Runs the one scenario dir/name.json into *r. */
static void run_named(const char *dir, const char *name, tws_result *r)
{
  char path[512];
  snprintf(path, sizeof path, "%s/%s.json", dir, name);
  const char *p[] = {path};
  run(p, 1, r);
}

/* Issue 12's bar for nominal driving, on every shipped scenario with tyres
 * that grip and no fault, and on two runs of nominal.json where the machine
 * rides on two wheels (tests/score/data: docs/twin.md, the stance tilt above
 * the ground; their true margin runs low enough for a TIP_WARNING, which is
 * right): no DIVERGENCE, no TIP_IMMINENT, and the loaded wheels as the
 * truth's on at least 90 % of the samples; faults that do not endanger the
 * machine raise nothing; and the faults the system tests detect by
 * DIVERGENCE still raise it. */
static void test_nominal_is_quiet(void **state)
{
  (void)state;
  static const char *const nominal[] = {
    "paper_obstacle",     "paper_tilt_lift",  "paper_tilt_shorten", "paper_other_lift",
    "paper_other_shorten", "paper_steer_toward", "paper_steer_away",  "rough_ground",
    "drive_flat",         "side_slope",       "demo/obstacle",      "demo/idle",
    "../../tests/score/data/rough_slope_two_wheels", "../../tests/score/data/rough_stones_diagonal"};
  for (size_t i = 0; i < sizeof nominal / sizeof nominal[0]; i++) {
    tws_result r;
    run_named(SCEN, nominal[i], &r);
    const tws_vehicle *v = &r.v[0];
    if (v->raised[tiltwin_ALERT_DIVERGENCE] || v->raised[tiltwin_ALERT_TIP_IMMINENT] || tws_loaded_share(v) < 0.9 ||
        !(tws_margin_rms_same(v) < 0.06))
      print_error("%s: DIVERGENCE %u, TIP_IMMINENT %u, same loaded wheels %.3f, their margin error rms %.3f m\n",
                  nominal[i], v->raised[tiltwin_ALERT_DIVERGENCE], v->raised[tiltwin_ALERT_TIP_IMMINENT],
                  tws_loaded_share(v), tws_margin_rms_same(v));
    assert_int_equal(v->raised[tiltwin_ALERT_DIVERGENCE], 0);
    assert_int_equal(v->raised[tiltwin_ALERT_TIP_IMMINENT], 0);
    assert_true(tws_loaded_share(v) >= 0.9);
    /* with the truth's wheels the margin is the truth's polygon's (0.07-0.20
     * m while the twin published the force-angle critical edge's) */
    assert_true(tws_margin_rms_same(v) < 0.06);
    tws_result_free(&r);
  }
  /* a leg collapse or a puncture on level ground: the machine rocks onto
   * the lifted wheel, the true margin stays above 40 kJ: nothing to warn of */
  static const char *const harmless[] = {"leg_collapse_level", "tyre_loss_level"};
  for (size_t i = 0; i < sizeof harmless / sizeof harmless[0]; i++) {
    tws_result r;
    run_named(TILTWIN_SOURCE_DIR "/tests/score/data", harmless[i], &r);
    for (int k = 0; k < TWMON_NKINDS; k++)
      assert_int_equal(r.v[0].raised[k], 0);
    tws_result_free(&r);
  }
  static const char *const faulty[] = {"fault_payload_shift", "fault_gyro_bias"};
  for (size_t i = 0; i < sizeof faulty / sizeof faulty[0]; i++) {
    tws_result r;
    run_named(TILTWIN_SOURCE_DIR "/tests/system/scenarios", faulty[i], &r);
    assert_int_equal(r.v[0].raised[tiltwin_ALERT_DIVERGENCE], 1);
    assert_true(r.v[0].first_raise_t[tiltwin_ALERT_DIVERGENCE] > r.v[0].fault_start_t);
    tws_result_free(&r);
  }
}

/* The paper's runs on its ADAMS tyres (no cornering stiffness, no damping):
 * the strike throws the machine, it flies, lands and rocks from side to
 * side on its undamped tyres for the whole run without tipping. The twin,
 * told the tyres slide, predicts the machine as a free body on its tyres:
 * no TIP_IMMINENT in any of the seven (one, tilt shorten's, with the rigid
 * tilt), no DIVERGENCE in four (seven with the rigid tilt). The three left
 * (tilt shorten, other shorten, steering toward) are the strike itself,
 * which no twin without a ground map foresees, and the monitor's ground
 * plane through the rocking machine's loaded wheels (docs/twin.md). */
static void test_adams_tyres_quiet(void **state)
{
  (void)state;
  static const struct {
    const char *name;
    int diverges; /* DIVERGENCE left out of the bar */
  } adams[] = {{"paper_obstacle_adams", 0},      {"paper_tilt_lift_adams", 0},    {"paper_tilt_shorten_adams", 1},
               {"paper_other_lift_adams", 0},    {"paper_other_shorten_adams", 1}, {"paper_steer_toward_adams", 1},
               {"paper_steer_away_adams", 0}};
  for (size_t i = 0; i < sizeof adams / sizeof adams[0]; i++) {
    tws_result r;
    run_named(SCEN, adams[i].name, &r);
    const tws_vehicle *v = &r.v[0];
    if (v->raised[tiltwin_ALERT_TIP_IMMINENT] || (!adams[i].diverges && v->raised[tiltwin_ALERT_DIVERGENCE]))
      print_error("%s: TIP_IMMINENT %u DIVERGENCE %u\n", adams[i].name, v->raised[tiltwin_ALERT_TIP_IMMINENT],
                  v->raised[tiltwin_ALERT_DIVERGENCE]);
    assert_false(v->tipped);
    assert_int_equal(v->raised[tiltwin_ALERT_TIP_IMMINENT], 0);
    if (!adams[i].diverges)
      assert_int_equal(v->raised[tiltwin_ALERT_DIVERGENCE], 0);
    tws_result_free(&r);
  }
}

static void test_bad_file(void **state)
{
  (void)state;
  const char *p[] = {TILTWIN_SOURCE_DIR "/tests/score/no_such_scenario.json"};
  tws_opts o = {.scenarios = p, .n_scenarios = 1};
  tws_result r;
  char err[256] = "";
  assert_int_equal(tws_run(&o, &r, err, sizeof err), 2);
  assert_non_null(strstr(err, "no_such_scenario.json"));
  tws_result_free(&r);
}

/* One twin serves machines of one kind of tyre: a fleet mixing tyres that
 * grip with tyres that slide is refused with the vehicle that differs. */
static void test_mixed_tyres(void **state)
{
  (void)state;
  const char *p[] = {SCEN "paper_obstacle.json", TILTWIN_SOURCE_DIR "/tests/score/data/obstacle_adams_vehicle2.json"};
  tws_opts o = {.scenarios = p, .n_scenarios = 2};
  tws_result r;
  char err[256] = "";
  assert_int_equal(tws_run(&o, &r, err, sizeof err), 2);
  assert_non_null(strstr(err, "vehicle 2"));
  assert_non_null(strstr(err, "tyres slide"));
  tws_result_free(&r);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_idle_is_quiet),
    cmocka_unit_test(test_slope_tips),
    cmocka_unit_test(test_tilt_table_lead),
    cmocka_unit_test(test_margin_error_light),
    cmocka_unit_test(test_nominal_is_quiet),
    cmocka_unit_test(test_adams_tyres_quiet),
    cmocka_unit_test(test_margin_error_split),
    cmocka_unit_test(test_bad_file),
    cmocka_unit_test(test_mixed_tyres),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
