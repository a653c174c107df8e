#include <string.h>
/* tiltwin-campaign's scoring: the outcome line carries every number exactly,
 * malformed lines are refused, the expected alert kinds of docs/campaigns.md,
 * and the scores of hand-made outcomes (detection, latency, false alerts,
 * tip-over leads). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "tw_test.h"
#include "twc_dscore.h"
#include "twc_score.h"
#include "twmon_alert.h"

#define BIT(k) (1u << (k))

static twc_outcome clean_outcome(void)
{
  twc_outcome o;
  memset(&o, 0, sizeof o);
  for (int i = 0; i < TWC_NOUT; i++)
    o.f[i] = NAN;
  o.f[TWC_O_TIPPED] = 0;
  o.f[TWC_O_SIM_T] = 10.0;
  o.f[TWC_O_DEM_MIN] = 5e4;
  for (int k = 0; k < TWMON_NKINDS; k++)
    o.f[TWC_O_RAISED + k] = o.f[TWC_O_BEFORE + k] = 0;
  return o;
}

/* An alerts.jsonl in a new folder (dir, a mkdtemp template): one raise and,
 * when clear_s > 0, its clear, per row {vehicle, kind, raise_s, clear_s}. */
static void write_log(char *dir, const double rows[][4], int n)
{
  char path[512], line[1024];
  FILE *f;
  assert_non_null(mkdtemp(dir));
  snprintf(path, sizeof path, "%s/alerts.jsonl", dir);
  assert_non_null(f = fopen(path, "w"));
  for (int i = 0; i < n; i++) {
    tiltwin_Alert a = {.alert_id = (uint64_t)i + 1, .vehicle_id = (uint32_t)rows[i][0], .monitor_id = 1,
                       .kind = (tiltwin_AlertKind)rows[i][1], .severity = tiltwin_SEV_WARNING,
                       .state = tiltwin_ALERT_RAISED, .raise_t_ns = (int64_t)(rows[i][2] * 1e9)};
    snprintf(a.reason, sizeof a.reason, "test");
    assert_true(twmon_alert_to_json(&a, line, sizeof line) > 0);
    fprintf(f, "%s\n", line);
    if (rows[i][3] > 0) {
      a.state = tiltwin_ALERT_CLEARED;
      a.clear_t_ns = (int64_t)(rows[i][3] * 1e9);
      assert_true(twmon_alert_to_json(&a, line, sizeof line) > 0);
      fprintf(f, "%s\n", line);
    }
  }
  fclose(f);
}

static void remove_log(const char *dir)
{
  char path[512];
  snprintf(path, sizeof path, "%s/alerts.jsonl", dir);
  unlink(path);
  rmdir(dir);
}

/* A fault from 4 s for 2 s: of the alerts active at 4 s and cleared in
 * [4, 7) s, those the baseline clears too (same vehicle and kind, same
 * window) are not dropped by the fault; the others are; a clear after the
 * window or of a STALE kind never counts. */
static void test_dropped_vs_baseline(void **state)
{
  (void)state;
  enum { DIV = tiltwin_ALERT_DIVERGENCE, WARN = tiltwin_ALERT_TIP_WARNING, STALE = tiltwin_ALERT_STALE_TWIN };
  static const double run[][4] = {{1, DIV, 2.0, 6.05}, {2, WARN, 2.0, 4.5}, {3, DIV, 2.0, 7.5},
                                  {4, STALE, 2.0, 5.0}, {5, DIV, 2.0, 5.0}};
  static const double base[][4] = {{1, DIV, 2.0, 6.06}, {2, WARN, 2.0, 0}, {3, DIV, 2.0, 7.5},
                                   {4, STALE, 2.0, 5.0}, {5, WARN, 2.0, 5.0}}; /* 5: another kind */
  char rdir[] = "/tmp/twc_drop_run.XXXXXX", bdir[] = "/tmp/twc_drop_base.XXXXXX", err[256];
  twc_spec s;
  twc_run r = {.sweep = -1, .dist = 0};
  twc_outcome o = clean_outcome();
  memset(&s, 0, sizeof s);
  write_log(rdir, run, 5);
  write_log(bdir, base, 5);
  o.f[TWC_O_DIST_START] = 4.0;
  o.f[TWC_O_DIST_END] = 6.0;
  assert_int_equal(twc_dscore_dropped_vs(&s, &r, rdir, rdir, &o, err, sizeof err), 0);
  assert_double_equal(o.f[TWC_O_DROPPED], 0.0, 0.0); /* its own log as the baseline: every clear shared */
  assert_int_equal(twc_dscore_dropped_vs(&s, &r, rdir, bdir, &o, err, sizeof err), 0);
  assert_double_equal(o.f[TWC_O_DROPPED], 2.0, 0.0); /* of 1, 2 and 5 in the window: the baseline cleared 1 too */
  o.f[TWC_O_DIST_START] = NAN; /* no fault: nothing to compare, the count stays */
  assert_int_equal(twc_dscore_dropped_vs(&s, &r, rdir, bdir, &o, err, sizeof err), 0);
  assert_double_equal(o.f[TWC_O_DROPPED], 2.0, 0.0);
  o.f[TWC_O_DIST_START] = 4.0;
  assert_int_equal(twc_dscore_dropped_vs(&s, &r, rdir, "/nonexistent", &o, err, sizeof err), TWB_EIO);
  assert_non_null(strstr(err, "/nonexistent/alerts.jsonl"));
  assert_double_equal(o.f[TWC_O_DROPPED], 2.0, 0.0);
  remove_log(rdir);
  remove_log(bdir);
}

static void test_line_round_trip(void **state)
{
  (void)state;
  twc_outcome o = clean_outcome(), back;
  char line[TWC_LINE_MAX];
  size_t run;
  o.f[TWC_O_FAULT_START] = 0.1 + 0.2; /* not a short decimal: must come back bit for bit */
  o.f[TWC_O_PEAK_TILT] = 1.0 / 3.0;
  snprintf(o.error, sizeof o.error, "vehicle 1: the ODE step failed");
  assert_int_equal(twc_outcome_format(41, &o, line, sizeof line), 0);
  assert_int_equal(twc_outcome_parse(line, &run, &back), 0);
  assert_int_equal(run, 41);
  assert_int_equal(back.status, TWC_OK);
  for (int i = 0; i < TWC_NOUT; i++)
    if (isnan(o.f[i]))
      assert_true(isnan(back.f[i]));
    else
      assert_memory_equal(&o.f[i], &back.f[i], sizeof(double));
  assert_string_equal(back.error, o.error);
  assert_int_equal(twc_outcome_format(1, &o, line, 40), -1); /* does not fit: refused, not cut */
}

/* The time to tip over a tip-over's alert reaches the outcome when it was
 * scored (inproc mode); without estimates (dds mode) it is blank, not 0. */
static void test_outcome_alert(void **state)
{
  (void)state;
  tws_vehicle v;
  tws_result r = {.n = 1, .v = &v, .sim_time = 3.0};
  twc_outcome o;
  memset(&v, 0, sizeof v);
  v.tipped = 1;
  v.alert_n = 45;
  v.alert_tips = 45;
  v.alert_within = 3;
  v.alert_err_median = -0.8;
  twc_outcome_from(&o, 0, &v, &r, "");
  assert_int_equal(o.status, TWC_OK);
  assert_double_equal(o.f[TWC_O_ALERT_N], 45.0, 0.0);
  assert_double_equal(o.f[TWC_O_ALERT_WITHIN], 3.0, 0.0);
  assert_double_equal(o.f[TWC_O_ALERT_ERR], -0.8, 0.0);
  assert_string_equal(twc_out_name(TWC_O_ALERT_N), "alert_estimates");
  v.alert_n = v.alert_tips = v.alert_within = 0;
  v.alert_err_median = NAN;
  twc_outcome_from(&o, 0, &v, &r, "");
  assert_true(isnan(o.f[TWC_O_ALERT_N]) && isnan(o.f[TWC_O_ALERT_WITHIN]) && isnan(o.f[TWC_O_ALERT_ERR]));
}

static void test_line_malformed(void **state)
{
  (void)state;
  twc_outcome o;
  size_t run;
  assert_int_equal(twc_outcome_parse("", &run, &o), -1);
  assert_int_equal(twc_outcome_parse("x 0 1", &run, &o), -1);
  assert_int_equal(twc_outcome_parse("3 7 1 2", &run, &o), -1); /* unknown status */
  assert_int_equal(twc_outcome_parse("3 0 1 2 3", &run, &o), -1); /* too few numbers */
}

static void test_expected(void **state)
{
  (void)state;
  twc_fault gyro = {.kind = TWP_FAULT_SENSOR_BIAS, .sensor = TWP_SENS_GYRO, .index = 0};
  twc_fault yaw = {.kind = TWP_FAULT_SENSOR_BIAS, .sensor = TWP_SENS_GYRO, .index = 2};
  twc_fault att = {.kind = TWP_FAULT_SENSOR_BIAS, .sensor = TWP_SENS_ATTITUDE, .index = 0};
  twc_fault pay = {.kind = TWP_FAULT_PAYLOAD_SHIFT, .sensor = -1, .index = -1};
  twc_fault drop = {.kind = TWP_FAULT_DROP_SAMPLES, .sensor = -1, .index = -1};
  twc_fault tyre = {.kind = TWP_FAULT_TYRE_LOSS, .sensor = -1, .index = 1};
  twc_fault none = {.kind = TWC_NOFAULT, .sensor = -1, .index = -1};
  assert_int_equal(twc_expected(&gyro), BIT(tiltwin_ALERT_DIVERGENCE));
  assert_int_equal(twc_expected(&yaw), BIT(tiltwin_ALERT_DIVERGENCE)); /* the gyro is checked against the attitude */
  assert_int_equal(twc_expected(&att), 0);
  assert_int_equal(twc_expected(&pay), BIT(tiltwin_ALERT_DIVERGENCE));
  assert_int_equal(twc_expected(&drop), BIT(tiltwin_ALERT_STALE_PLANT));
  assert_int_equal(twc_expected(&tyre), 0);
  assert_int_equal(twc_expected(&none), 0);
}

/* A spec of one scenario and the given fault; r its first run. */
static void one(twc_spec *s, twc_run *r, twc_fault ft)
{
  memset(s, 0, sizeof *s);
  s->n_scen = 1;
  s->n_fault = 1;
  s->fault[0] = ft;
  s->sweep.param = -1;
  memset(r, 0, sizeof *r);
  r->sweep = -1;
}

static void test_scores_detection(void **state)
{
  (void)state;
  twc_spec s;
  twc_run r;
  twc_scores sc;
  twc_outcome o = clean_outcome();
  one(&s, &r, (twc_fault){.kind = TWP_FAULT_PAYLOAD_SHIFT, .sensor = -1, .index = -1, .n_mag = 1, .mag = {4000},
                         .n_onset = 1, .onset = {2.0}, .duration = INFINITY});
  o.f[TWC_O_FAULT_START] = 2.01;
  o.f[TWC_O_BEFORE + tiltwin_ALERT_TIP_WARNING] = 1; /* a warning before onset without a low true margin */
  o.f[TWC_O_AFTER + tiltwin_ALERT_TIP_WARNING] = 2.5; /* not an expected kind: no detection */
  twc_score_run(&s, &r, &o, &sc);
  assert_int_equal(sc.detected, 0);
  assert_true(isnan(sc.latency));
  assert_int_equal(sc.false_alerts[tiltwin_ALERT_TIP_WARNING], 1);
  assert_double_equal(sc.nominal_time, 2.01, 1e-12);
  o.f[TWC_O_AFTER + tiltwin_ALERT_DIVERGENCE] = 3.31;
  o.f[TWC_O_DEM_MIN] = 1e4; /* below dem_warn (19 kJ): the warning was right */
  twc_score_run(&s, &r, &o, &sc);
  assert_int_equal(sc.detected, 1);
  assert_double_equal(sc.latency, 1.30, 1e-9);
  assert_int_equal(sc.false_alerts[tiltwin_ALERT_TIP_WARNING], 0);
  o.f[TWC_O_FAULT_START] = NAN; /* the run ended before the onset: nothing to detect */
  twc_score_run(&s, &r, &o, &sc);
  assert_int_equal(sc.detected, -1);
  assert_double_equal(sc.nominal_time, 10.0, 0.0);
}

static void test_scores_tipover(void **state)
{
  (void)state;
  twc_spec s;
  twc_run r;
  twc_scores sc;
  twc_outcome o = clean_outcome();
  one(&s, &r, (twc_fault){.kind = TWC_NOFAULT, .sensor = -1, .index = -1, .n_mag = 1, .mag = {NAN}, .n_onset = 1,
                         .onset = {NAN}, .duration = INFINITY});
  o.f[TWC_O_TIPPED] = 1;
  o.f[TWC_O_TIP_T] = 2.8;
  o.f[TWC_O_CROSS_T] = 2.2;
  o.f[TWC_O_INEVITABLE_T] = 1.9;
  o.f[TWC_O_IMMINENT_T] = 1.6;
  o.f[TWC_O_IMMINENT_LAST_T] = 1.7;
  o.f[TWC_O_BEFORE + tiltwin_ALERT_TIP_IMMINENT] = 2; /* in a run that tipped: not false */
  twc_score_run(&s, &r, &o, &sc);
  assert_int_equal(sc.detected, -1);
  assert_int_equal(sc.imminent_caught, 1);
  assert_double_equal(sc.lead_cross, 0.5, 1e-12);
  assert_double_equal(sc.lead_inevitable, 0.3, 1e-12);
  assert_true(isnan(sc.ttt_error)); /* no predicted time recorded */
  assert_int_equal(sc.false_alerts[tiltwin_ALERT_TIP_IMMINENT], 0);
  assert_double_equal(sc.nominal_time, 2.8, 0.0);
  o.f[TWC_O_IMMINENT_TTT] = 0.75; /* 0.6 s from the first TIP_IMMINENT to the crossing */
  twc_score_run(&s, &r, &o, &sc);
  assert_double_equal(sc.ttt_error, 0.25, 1e-12);
  o.f[TWC_O_IMMINENT_TTT] = 0.45;
  twc_score_run(&s, &r, &o, &sc);
  assert_double_equal(sc.ttt_error, -0.25, 1e-12);
  o.f[TWC_O_IMMINENT_LAST_T] = NAN; /* raised only after the crossing */
  o.f[TWC_O_IMMINENT_T] = 2.4;
  twc_score_run(&s, &r, &o, &sc);
  assert_int_equal(sc.imminent_caught, 0);
  assert_double_equal(sc.lead_inevitable, -0.5, 1e-12);
  assert_true(isnan(sc.ttt_error)); /* the crossing came first: nothing left to predict */
  o.status = TWC_CRASHED; /* a lost run scores nothing */
  twc_score_run(&s, &r, &o, &sc);
  assert_int_equal(sc.imminent_caught, -1);
  assert_double_equal(sc.nominal_time, 0.0, 0.0);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_line_round_trip), cmocka_unit_test(test_line_malformed),
    cmocka_unit_test(test_expected),        cmocka_unit_test(test_scores_detection),
    cmocka_unit_test(test_scores_tipover),  cmocka_unit_test(test_outcome_alert),
    cmocka_unit_test(test_dropped_vs_baseline),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
