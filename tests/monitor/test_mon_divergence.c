/* Unit tests of twmon_core's DIVERGENCE: timing, short or small residuals,
 * the low-pass, the gyro against the attitude, a silent twin, the residual
 * relative to the ground, and ground impacts. */
#include "mon_fixture.h"

/* ------------------------------------------------------------ DIVERGENCE */

/* The plant's roll as a function of data time. */
typedef double (*roll_fn)(int64_t t_ns);

/* e's points moved to the old trajectory member (old: room for them), as
 * older twins sent them (tw_traj.h). */
static void as_older_twin(tiltwin_TwinEstimate *e, tiltwin_TiltPoint *old)
{
  uint32_t n = tw_traj_length(e);
  for (uint32_t k = 0; k < n; k++)
    old[k] = tw_traj_point(e, k);
  e->trajectory._buffer = old;
  e->trajectory._length = e->trajectory._maximum = n;
  tw_traj_set_length(e, 0);
}

/* States and estimates at 100 Hz for t < t_end; the twin always predicts a
 * level chassis, the plant rolls roll(t) rad and its gyro reads gyro(t) rad/s
 * about x (NULL: 0); with older, the estimates as an older twin's. */
static void run_imu_as(twmon *m, roll_fn roll, roll_fn gyro, int64_t t_end, int older)
{
  tw_traj_store pts;
  tiltwin_TiltPoint old[21];
  uint64_t seq = 1;
  for (int64_t t = 0; t < t_end; t += 10 * MS, seq++) {
    tiltwin_ChassisState st = state_at(2, seq, t, roll(t));
    st.gyro[0] = gyro ? gyro(t) : 0.0;
    assert_int_equal(twmon_on_state(m, &st, t, NULL, NULL, 0), 0);
    tiltwin_TwinEstimate e = estimate_at(2, seq, t, 0.0, &pts, 21);
    if (older)
      as_older_twin(&e, old);
    assert_int_equal(twmon_on_estimate(m, &e, t, NULL, 0), 0);
  }
}

static void run_imu(twmon *m, roll_fn roll, roll_fn gyro, int64_t t_end)
{
  run_imu_as(m, roll, gyro, t_end, 0);
}

static void run_rolls(twmon *m, roll_fn roll, int64_t t_end)
{
  run_imu(m, roll, NULL, t_end);
}

static double step_0p1(int64_t t) /* 0.1 rad from 1 s to 3 s */
{
  return t >= 1000 * MS && t < 3000 * MS ? 0.1 : 0.0;
}

static double short_0p1(int64_t t) /* 0.1 rad from 1.0 s to 1.4 s */
{
  return t >= 1000 * MS && t < 1400 * MS ? 0.1 : 0.0;
}

static double small_step(int64_t t) /* 0.8 x div_angle from 1 s to 3 s */
{
  return t >= 1000 * MS && t < 3000 * MS ? 0.8 * 0.035 : 0.0;
}

/* The tyre roll mode (2.1-3.4 Hz) at 0.1 rad from t0, and what a true gyro reads of it. */
static double ring(double f, int64_t t0, int64_t t)
{
  return t >= t0 ? 0.1 * sin(2.0 * M_PI * f * (double)(t - t0) * 1e-9) : 0.0;
}

static double ring_rate(double f, int64_t t0, int64_t t)
{
  double w = 2.0 * M_PI * f;
  return t >= t0 ? 0.1 * w * cos(w * (double)(t - t0) * 1e-9) : 0.0;
}

static double ringing(int64_t t) /* 3.4 Hz from 1 s */
{
  return ring(3.4, 1000 * MS, t);
}

static double ringing_rate(int64_t t)
{
  return ring_rate(3.4, 1000 * MS, t);
}

static double ringing_slow(int64_t t) /* the same mode rolling about the ground line: 2.1 Hz */
{
  return ring(2.1, 1000 * MS, t);
}

static double ringing_slow_rate(int64_t t)
{
  return ring_rate(2.1, 1000 * MS, t);
}

static double ringing_on(int64_t t) /* 3.4 Hz from the start: its rate has no jump */
{
  return ring(3.4, 0, t);
}

static double ringing_on_rate(int64_t t)
{
  return ring_rate(3.4, 0, t);
}

static double level(int64_t t)
{
  (void)t;
  return 0.0;
}

static double gyro_bias_0p2(int64_t t) /* a gyro that reads 0.2 rad/s too much from 1 s */
{
  return t >= 1000 * MS ? 0.2 : 0.0;
}

static double gyro_noise_1p5(int64_t t) /* from 1 s, white noise of 1.5 rad/s (a fixed LCG, uniform) */
{
  static uint64_t x = 88172645463325252ull;
  if (t < 1000 * MS)
    return 0.0;
  x = x * 6364136223846793005ull + 1442695040888963407ull;
  double u = (double)(x >> 11) / 9007199254740992.0; /* [0, 1) */
  return 1.5 * sqrt(12.0) * (u - 0.5);
}

static double bias_0p05(int64_t t) /* a lasting 0.05 rad offset from 1 s */
{
  return t >= 1000 * MS ? 0.05 : 0.0;
}

/* The tilt residual alone, low-passed with tau (its steps are jumps of the
 * attitude no gyro follows, which the gyro-attitude check would see). */
static twmon *make_tilt_only(sink *s, twmon_config *c, double tau)
{
  memset(s, 0, sizeof *s);
  *c = twmon_config_default();
  c->div_tau = tau;
  c->div_rate = 100.0;
  twmon *m = twmon_create(c, sink_emit, s);
  assert_non_null(m);
  return m;
}

static twmon *make_raw(sink *s, twmon_config *c) /* no low-pass: exact timing */
{
  return make_tilt_only(s, c, 0.0);
}

static void divergence_timing(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make_raw(&s, &c);
  run_rolls(m, step_0p1, 5000 * MS);
  const tiltwin_Alert *r = find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED);
  const tiltwin_Alert *cl = find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_CLEARED);
  assert_non_null(r);
  assert_non_null(cl);
  assert_int_equal(r->raise_t_ns, 1000 * MS + 500 * MS);  /* div_time after the residual appears */
  assert_int_equal(cl->clear_t_ns, 3000 * MS + 1000 * MS); /* div_clear_time after it vanishes */
  assert_double_equal(r->value, 0.1, 1e-6);
  assert_double_equal(r->threshold, c.div_angle, 1e-12);
  assert_int_equal(s.n, 2);
  const twmon_stats *st = twmon_get_stats(m);
  assert_double_equal(st->res_angle.max_abs, 0.1, 1e-6);
  twmon_destroy(m);
}

/* An older twin's estimates (their points in the trajectory member) give
 * the same DIVERGENCE, at the same times, as today's: a monitor upgraded
 * before its twins loses no alert. */
static void divergence_from_an_older_twin(void **state)
{
  (void)state;
  sink s[2];
  twmon_config c;
  for (int older = 0; older < 2; older++) {
    twmon *m = make_raw(&s[older], &c);
    run_imu_as(m, step_0p1, NULL, 5000 * MS, older);
    twmon_destroy(m);
  }
  assert_int_equal(s[1].n, 2);
  assert_int_equal(s[1].n, s[0].n);
  for (int k = 0; k < s[0].n; k++) {
    assert_int_equal(s[1].rec[k].kind, tiltwin_ALERT_DIVERGENCE);
    assert_int_equal(s[1].rec[k].state, s[0].rec[k].state);
    assert_int_equal(s[1].rec[k].raise_t_ns, s[0].rec[k].raise_t_ns);
    assert_int_equal(s[1].rec[k].clear_t_ns, s[0].rec[k].clear_t_ns);
    assert_true(s[1].rec[k].value == s[0].rec[k].value);
  }
}

/* A DIVERGENCE raised by the tilt residual is not cleared by a twin that
 * falls silent: once its predictions run out (their 2 s horizon), there is
 * no new evidence either way, and the states alone (with a gyro that agrees
 * with them) must neither clear it nor raise another. */
static void divergence_kept_when_the_twin_is_silent(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make_raw(&s, &c);
  run_rolls(m, bias_0p05, 2000 * MS);
  assert_non_null(find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED));
  uint64_t seq = 1000;
  for (int64_t t = 2000 * MS; t < 7000 * MS; t += 10 * MS, seq++) {
    tiltwin_ChassisState st = state_at(2, seq, t, bias_0p05(t));
    assert_int_equal(twmon_on_state(m, &st, t, NULL, NULL, 0), 0);
  }
  assert_null(find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_CLEARED));
  assert_int_equal(twmon_active_count(m, tiltwin_ALERT_DIVERGENCE), 1);
  twmon_destroy(m);
}

/* A residual shorter than div_time, or below the threshold, raises nothing. */
static void divergence_short_or_small(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make_raw(&s, &c);
  run_rolls(m, short_0p1, 3000 * MS);
  assert_int_equal(s.n, 0);
  twmon_destroy(m);
  m = make_raw(&s, &c);
  run_rolls(m, small_step, 4000 * MS);
  assert_int_equal(s.n, 0);
  twmon_destroy(m);
}

/* With the default low-pass (0.5 s): the tyre roll mode ringing (3.4 or 2.1 Hz,
 * the gyro reading its rate) at three times the threshold raises nothing; a lasting 0.05 rad bias raises when the
 * filtered residual has passed 0.035 rad (n = 61 samples: 0.05 (1 - e^(-0.02 n))
 * > 0.035) and held for div_time. */
static void divergence_low_pass(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m;
  roll_fn modes[2] = {ringing, ringing_slow}, rates[2] = {ringing_rate, ringing_slow_rate};
  for (int k = 0; k < 2; k++) {
    m = make(&s, &c);
    run_imu(m, modes[k], rates[k], 4000 * MS);
    assert_int_equal(s.n, 0);
    assert_true(twmon_get_stats(m)->res_angle.max_abs > 0.09);
    assert_true(twmon_get_stats(m)->res_angle_lp.max_abs < c.div_angle);
    twmon_destroy(m);
  }
  m = make_tilt_only(&s, &c, twmon_config_default().div_tau);
  run_rolls(m, bias_0p05, 3000 * MS);
  const tiltwin_Alert *r = find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED);
  assert_non_null(r);
  assert_int_equal(r->raise_t_ns, 1000 * MS + 600 * MS + 500 * MS);
  twmon_destroy(m);
}

/* The gyro checked against the attitude: a true gyro over the tyre roll
 * mode leaves almost no residual (the trapezoid rule's error at 3.4 Hz and
 * 100 Hz: (2 pi 3.4 0.01)^2 / 12 of 2.1 rad/s, 8e-3 rad/s at its peaks),
 * though the prediction's rate residual swings by 2.1 rad/s; a 0.2 rad/s
 * bias on a machine standing still raises when the RMS has passed 0.15
 * rad/s (0.04 (1 - e^(-t/0.5)) > 0.0225: t = 0.5 ln(1 / 0.4375) = 0.41 s,
 * the first sample's mean reading being half) and held for div_time: 1 +
 * 0.42 + 0.5 s, within a sample; white noise of 1.5 rad/s on one axis, which
 * the low-pass of the residual itself would leave at 0.15 rad/s, shows as
 * its RMS, about 1.5 / sqrt 2 (the mean of two readings). */
static void divergence_gyro_against_attitude(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  run_imu(m, ringing_on, ringing_on_rate, 4000 * MS);
  assert_int_equal(s.n, 0);
  assert_true(twmon_get_stats(m)->res_rate.max_abs > 2.0);
  assert_true(twmon_get_stats(m)->res_kin_lp.max_abs < 0.01);
  twmon_destroy(m);
  m = make(&s, &c);
  run_imu(m, level, gyro_bias_0p2, 4000 * MS);
  const tiltwin_Alert *r = find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED);
  assert_non_null(r);
  assert_true(r->raise_t_ns >= 1910 * MS && r->raise_t_ns <= 1940 * MS);
  assert_double_equal(r->threshold, c.div_rate, 1e-12);
  assert_true(r->value > c.div_rate && r->value < 0.2);
  assert_true(twmon_get_stats(m)->res_kin_lp.max_abs < 0.2 + 1e-9);
  twmon_destroy(m);
  m = make(&s, &c);
  run_imu(m, level, gyro_noise_1p5, 4000 * MS);
  r = find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED);
  assert_non_null(r);
  assert_true(r->raise_t_ns >= 1500 * MS && r->raise_t_ns <= 1700 * MS);
  assert_true(twmon_get_stats(m)->res_kin_lp.max_abs > 0.8 && twmon_get_stats(m)->res_kin_lp.max_abs < 1.4);
  twmon_destroy(m);
}

static double ramp_0p3(int64_t t) /* rolls at 0.3 rad/s from 1 s to 2 s */
{
  double s = (double)(t - 1000 * MS) * 1e-9;
  return s <= 0.0 ? 0.0 : 0.3 * fmin(s, 1.0);
}

static double ramp_0p3_rate(int64_t t)
{
  return t >= 1000 * MS && t < 2000 * MS ? 0.3 : 0.0;
}

/* States and estimates at 100 Hz of a machine in its stance, four wheels
 * loaded (the estimates before shown_from show none: a machine settling on
 * its wheels at the start): it rolls roll(t) (its gyro reading the true
 * rate), on ground that rolls with it (ground_follows: the contacts turn
 * with the chassis) or stays level; the twin predicts no motion from each
 * estimate's tilt, as it does for a machine standing. */
static void run_on_ground(twmon *m, roll_fn roll, roll_fn rate, int ground_follows, int64_t shown_from,
                          int64_t t_end)
{
  tw_traj_store pts;
  uint64_t seq = 1;
  for (int64_t t = 0; t < t_end; t += 10 * MS, seq++) {
    double th = roll(t), g = ground_follows ? th : 0.0;
    tiltwin_ChassisState st = state_at(2, seq, t, th);
    st.gyro[0] = rate(t);
    assert_int_equal(twmon_on_state(m, &st, t, NULL, NULL, 0), 0);
    tiltwin_TwinEstimate e = estimate_at(2, seq, t, th, &pts, 21);
    for (int k = 0; k < 4; k++) {
      e.contact[k][1] = wheel_y[k] * cos(g);
      e.contact[k][2] = wheel_y[k] * sin(g);
      e.in_contact[k] = t >= shown_from;
    }
    assert_int_equal(twmon_on_estimate(m, &e, t, NULL, 0), 0);
  }
}

/* Driving onto a 0.3 rad bank: the ground under the wheels turns with the
 * machine, which no twin without a ground map predicts; the residual is
 * taken relative to the ground, so nothing is raised (the raw one stays at
 * what the ground turns in a sample, 0.003 rad: a state meets the ground of
 * the estimate before it, its own comes after). The same roll with the contacts level (the
 * machine leaning on its own ground: the model is wrong) is 0.075-0.093 rad
 * at 0.25-0.31 s lead for a second and raises. */
static void divergence_relative_to_ground(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  run_on_ground(m, ramp_0p3, ramp_0p3_rate, 1, 0, 4000 * MS);
  assert_int_equal(s.n, 0);
  assert_true(twmon_get_stats(m)->res_angle.max_abs < 0.0031);
  twmon_destroy(m);
  m = make(&s, &c);
  run_on_ground(m, ramp_0p3, ramp_0p3_rate, 0, 0, 4000 * MS);
  const tiltwin_Alert *r = find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED);
  assert_non_null(r);
  assert_double_equal(r->threshold, c.div_angle, 1e-12);
  assert_true(twmon_get_stats(m)->res_angle.max_abs > 0.07 && twmon_get_stats(m)->res_angle.max_abs < 0.1);
  twmon_destroy(m);
}

static double bank_0p2(int64_t t)
{
  (void)t;
  return 0.2;
}

static double no_rate(int64_t t)
{
  (void)t;
  return 0.0;
}

/* A machine standing on a 0.2 rad bank whose first estimates (0.3 s) show
 * no wheel loaded: a prediction made then cannot be read relative to its
 * ground, so none is kept until the ground is known (kept with level ground,
 * as before, its residual held the bank's whole 0.2 rad and raised). */
static void divergence_needs_the_ground(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make(&s, &c);
  run_on_ground(m, bank_0p2, no_rate, 1, 300 * MS, 3000 * MS);
  assert_int_equal(s.n, 0);
  assert_true(twmon_get_stats(m)->res_angle.max_abs < 0.0031);
  assert_true(twmon_get_stats(m)->res_angle.n > 200); /* compared from 0.55 s on */
  twmon_destroy(m);
}

/* A strike: the plant thrown to 0.15 rad from 1.0 s to 1.5 s. run_struck:
 * states rolling roll(t), the accelerometer jumping by `jump` m/s^2 for one
 * sample at `from` and then every `period` (0: once; an impact when jump /
 * 10 ms exceeds div_impact); the twin predicts a level chassis throughout,
 * as one that cannot know the ground would. */
static double thrown(int64_t t)
{
  return t >= 1000 * MS && t < 1500 * MS ? 0.15 : 0.0;
}

static void run_struck(twmon *m, roll_fn roll, double jump, int64_t from, int64_t period, int64_t t_end)
{
  tw_traj_store pts;
  uint64_t seq = 1;
  for (int64_t t = 0; t < t_end; t += 10 * MS, seq++) {
    tiltwin_ChassisState st = state_at(2, seq, t, roll(t));
    bool struck = t == from || (period > 0 && t > from && (t - from) % period == 0);
    st.accel[2] += struck ? jump : 0.0;
    assert_int_equal(twmon_on_state(m, &st, t, NULL, NULL, 0), 0);
    tiltwin_TwinEstimate e = estimate_at(2, seq, t, 0.0, &pts, 21);
    assert_int_equal(twmon_on_estimate(m, &e, t, NULL, 0), 0);
  }
}

/* The predictions made before a strike could not know of it: with the
 * impact seen (9.81 m/s^2 within a sample, twice: up and back) they are not
 * compared, and what the predictions made after it see (0.25 s of the 0.5 s
 * excursion) does not last div_time. Unseen (no jump, a jump of 3 m/s^2 in a
 * sample: 300 m/s^3, the machine's own motion; or div_impact 0) the same
 * excursion holds the low-passed residual over div_angle for 0.86 s and
 * raises. */
static void divergence_impact_restarts_the_residual(void **state)
{
  (void)state;
  const struct {
    double jump, div_impact;
    int raised;
    uint64_t impacts;
  } cases[] = {{9.81, 400.0, 0, 2}, {0.0, 400.0, 1, 0}, {3.0, 400.0, 1, 0}, {9.81, 0.0, 1, 0}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    sink s = {0};
    twmon_config c = twmon_config_default();
    c.div_rate = 100.0; /* the tilt residual alone: the thrown attitude has no gyro to follow it */
    c.div_impact = cases[i].div_impact;
    twmon *m = twmon_create(&c, sink_emit, &s);
    assert_non_null(m);
    run_struck(m, thrown, cases[i].jump, 1000 * MS, 0, 4000 * MS);
    assert_int_equal(count(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED), cases[i].raised);
    assert_int_equal(twmon_get_stats(m)->impacts, cases[i].impacts);
    twmon_destroy(m);
  }
}

/* A lasting divergence that begins with an impact (a payload dropped on the
 * machine) is still raised: by the predictions made after it, at most one
 * lead and the low-pass's restart later than were the impact not seen. */
static void divergence_after_an_impact_still_raised(void **state)
{
  (void)state;
  int64_t raised[2];
  for (int seen = 0; seen < 2; seen++) {
    sink s;
    twmon_config c;
    twmon *m = make_tilt_only(&s, &c, twmon_config_default().div_tau);
    run_struck(m, step_0p1, seen ? 9.81 : 0.0, 1000 * MS, 0, 4000 * MS);
    const tiltwin_Alert *r = find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED);
    assert_non_null(r);
    raised[seen] = r->raise_t_ns;
    twmon_destroy(m);
  }
  assert_true(raised[1] > raised[0]);
  assert_true(raised[1] <= raised[0] + 400 * MS);
}

/* Impacts that come faster than div_lead (every 0.2 s from 2.5 s: rough
 * ground at speed) leave the tilt residual without evidence: a DIVERGENCE
 * raised before them by a lasting 0.05 rad offset is held, not cleared
 * (with the residual counted as zero in the gaps, it cleared in them). */
static void divergence_held_through_impacts(void **state)
{
  (void)state;
  sink s;
  twmon_config c;
  twmon *m = make_tilt_only(&s, &c, twmon_config_default().div_tau);
  run_struck(m, bias_0p05, 9.81, 2500 * MS, 200 * MS, 5000 * MS);
  const tiltwin_Alert *r = find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_RAISED);
  assert_non_null(r);
  assert_true(r->raise_t_ns < 2500 * MS);
  assert_null(find(&s, tiltwin_ALERT_DIVERGENCE, tiltwin_ALERT_CLEARED));
  assert_true(twmon_get_stats(m)->impacts >= 24);
  twmon_destroy(m);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(divergence_timing),       cmocka_unit_test(divergence_short_or_small),
    cmocka_unit_test(divergence_from_an_older_twin),
    cmocka_unit_test(divergence_low_pass),
    cmocka_unit_test(divergence_gyro_against_attitude),
    cmocka_unit_test(divergence_kept_when_the_twin_is_silent),
    cmocka_unit_test(divergence_relative_to_ground),
    cmocka_unit_test(divergence_needs_the_ground),
    cmocka_unit_test(divergence_impact_restarts_the_residual),
    cmocka_unit_test(divergence_after_an_impact_still_raised),
    cmocka_unit_test(divergence_held_through_impacts),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
