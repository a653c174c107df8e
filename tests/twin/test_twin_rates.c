/* Unit tests of twt__rate_change: the accelerations the contact estimate
 * balances the legs with are those at the sample's time. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "tw_test.h"
#include "twt_internal.h"

/* A rate w(t) = c t^2 sampled at t: its acceleration 2 c t. */
static double quadratic(double t)
{
  return 3.0 * t * t;
}

/* Feeds the rates of quadratic() at the times ts (uneven, within 0.1 s of
 * each other) and checks every acceleration from the third sample on is
 * the one at the sample's time, 2 c t; the first is 0 and the second the
 * interval's difference (first order: its middle). The difference alone
 * would lag by c (t_k - t_k-1), 0.02 to 0.06 here. */
static void at_the_sample_time(void **state)
{
  (void)state;
  const double ts[] = {1.00, 1.01, 1.03, 1.04, 1.06, 1.07};
  double last = 0.0, change = 0.0, change_dt = 0.0, acc;
  for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++) {
    double now = quadratic(ts[k]), dt = k == 0 ? 0.0 : ts[k] - ts[k - 1];
    twt__rate_change(&now, &last, &change, 1, dt, change_dt, &acc);
    if (k == 0)
      assert_double_equal(acc, 0.0, 0.0);
    else if (k == 1)
      assert_double_equal(acc, 6.0 * (ts[1] + ts[0]) / 2.0, 1e-9);
    else
      assert_double_equal(acc, 6.0 * ts[k], 1e-9);
    last = now;
    change_dt = dt;
  }
}

/* After a gap of over 0.1 s nothing is known of the rate's change: 0, then
 * first order again (the interval before the gap is not used). */
static void after_a_gap(void **state)
{
  (void)state;
  double last = quadratic(1.0), change = 6.0, acc, now = quadratic(1.2);
  twt__rate_change(&now, &last, &change, 1, 0.2, 0.01, &acc);
  assert_double_equal(acc, 0.0, 0.0);
  assert_double_equal(change, 0.0, 0.0);
  last = now;
  now = quadratic(1.21);
  twt__rate_change(&now, &last, &change, 1, 0.01, 0.0, &acc);
  assert_double_equal(acc, (quadratic(1.21) - quadratic(1.2)) / 0.01, 1e-9);
}

/* Each of the n rates on its own. */
static void vectors(void **state)
{
  (void)state;
  double last[3] = {0.0, 1.0, 2.0}, change[3] = {1.0, 0.0, -1.0}, now[3] = {0.02, 1.0, 1.97}, acc[3];
  twt__rate_change(now, last, change, 3, 0.01, 0.01, acc);
  assert_double_equal(acc[0], 2.0 + (2.0 - 1.0) * 0.5, 1e-9);
  assert_double_equal(acc[1], 0.0, 1e-9);
  assert_double_equal(acc[2], -3.0 + (-3.0 + 1.0) * 0.5, 1e-9);
  assert_double_equal(change[0], 2.0, 1e-9);
  assert_double_equal(change[2], -3.0, 1e-9);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(at_the_sample_time),
    cmocka_unit_test(after_a_gap),
    cmocka_unit_test(vectors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
