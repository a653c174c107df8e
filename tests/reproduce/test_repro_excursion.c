/* test_repro_excursion: trp_excursion_find against hand-worked tilt
 * histories (a strike ramp then constant deceleration) and its errors. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "trp_excursion.h"
#include "twb_math.h"

#define DT 0.001     /* s, sample spacing (the plant's 1 kHz) */
#define N 2000       /* 2 s */
#define T_HIT 0.3    /* s, strike begins */
#define T_FREE 0.4   /* s, strike ends: free tilt from here */
#define W0 (30 * TWB_RAD_PER_DEG) /* rad/s, rate at the end of the strike */
#define DECEL (100 * TWB_RAD_PER_DEG) /* rad/s^2, constant deceleration of the free tilt */

/* Outward rate and tilt of the hand-worked history at t: at rest, then the
 * rate ramps linearly to W0 over the strike, then falls at DECEL. The tilt
 * is the exact integral. */
static void history(double t, double *tilt, double *rate)
{
  double ramp = W0 / (T_FREE - T_HIT), tau;
  if (t <= T_HIT) {
    *tilt = 0.0;
    *rate = 0.0;
  } else if (t <= T_FREE) {
    tau = t - T_HIT;
    *rate = ramp * tau;
    *tilt = 0.5 * ramp * tau * tau;
  } else {
    tau = t - T_FREE;
    *rate = W0 - DECEL * tau;
    *tilt = 0.5 * W0 * (T_FREE - T_HIT) + W0 * tau - 0.5 * DECEL * tau * tau;
  }
}

static trp_sample *make_history(void)
{
  trp_sample *s = calloc(N, sizeof *s);
  assert_non_null(s);
  for (int i = 0; i < N; i++) {
    s[i].t = i * DT;
    history(s[i].t, &s[i].tilt, &s[i].rate);
  }
  return s;
}

static void test_constant_deceleration(void **state)
{
  (void)state;
  trp_sample *s = make_history();
  trp_excursion x;
  double t_peak = T_FREE + W0 / DECEL, peak, r;
  history(t_peak, &peak, &r);
  assert_int_equal(trp_excursion_find(s, N, 1.0 * TWB_RAD_PER_DEG, &x), 0);
  /* rate passes 1 deg/s at 0.3 + 0.1/30 s = 0.30333 s: first sample after */
  assert_int_equal(x.contact, 304);
  assert_int_equal(x.start, 400);
  assert_double_equal(x.t_start, T_FREE, 1e-12);
  assert_double_equal(x.w0, W0, 1e-12);
  assert_double_equal(x.start_tilt, 0.5 * W0 * (T_FREE - T_HIT), 1e-12);
  /* the rate is linear, so the interpolated zero crossing is exact */
  assert_double_equal(x.t_peak, t_peak, 1e-9);
  assert_double_equal(x.avg_accel, DECEL, 1e-6);
  /* the largest sample lies within half a step of the peak: error <= DECEL (DT/2)^2 / 2 */
  assert_true(x.peak_tilt <= peak + 1e-12);
  assert_true(x.peak_tilt >= peak - 0.5 * DECEL * 0.25 * DT * DT - 1e-12);
  free(s);
}

static void test_first_excursion_only(void **state)
{
  (void)state;
  trp_sample *s = make_history();
  trp_excursion x;
  /* a second, larger push at 1.5 s must not count */
  for (int i = 1500; i < N; i++) {
    s[i].rate = 80 * TWB_RAD_PER_DEG;
    s[i].tilt = 1.0 + (s[i].t - 1.5) * s[i].rate;
  }
  assert_int_equal(trp_excursion_find(s, N, 1.0 * TWB_RAD_PER_DEG, &x), 0);
  assert_double_equal(x.w0, W0, 1e-12);
  assert_double_equal(x.t_peak, T_FREE + W0 / DECEL, 1e-9);
  free(s);
}

static void test_errors_leave_output(void **state)
{
  (void)state;
  trp_sample *s = make_history();
  trp_excursion x, orig;
  memset(&x, 0x5a, sizeof x);
  orig = x;
  /* never above the onset */
  assert_int_equal(trp_excursion_find(s, N, 40 * TWB_RAD_PER_DEG, &x), TWB_ENOONSET);
  /* history cut before the rate turns */
  assert_int_equal(trp_excursion_find(s, 500, 1.0 * TWB_RAD_PER_DEG, &x), TWB_ENOPEAK);
  assert_int_equal(trp_excursion_find(NULL, N, 1.0 * TWB_RAD_PER_DEG, &x), TWB_EINVAL);
  assert_int_equal(trp_excursion_find(s, 1, 1.0 * TWB_RAD_PER_DEG, &x), TWB_EINVAL);
  assert_int_equal(trp_excursion_find(s, N, 0.0, &x), TWB_EINVAL);
  assert_int_equal(trp_excursion_find(s, N, NAN, &x), TWB_EINVAL);
  s[700].tilt = NAN;
  assert_int_equal(trp_excursion_find(s, N, 1.0 * TWB_RAD_PER_DEG, &x), TWB_EDATA);
  s[700].tilt = 0.0;
  s[900].t = s[899].t;
  assert_int_equal(trp_excursion_find(s, N, 1.0 * TWB_RAD_PER_DEG, &x), TWB_EDATA);
  assert_memory_equal(&x, &orig, sizeof x);
  assert_string_equal(twb_strerror(TWB_ENOPEAK), "no tilt peak before the end of the run");
  free(s);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_constant_deceleration),
    cmocka_unit_test(test_first_excursion_only),
    cmocka_unit_test(test_errors_leave_output),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
