/* test_plant_soft: the spring-damper to ERP/CFM conversion against its closed form. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "twb_error.h"
#include "twp_soft.h"

/* The paper's tyre (1.9e6 N/m) with 1.48e4 N s/m at 1 ms: h kp + kd = 16700 N s/m. */
static void paper_tyre(void **state)
{
  twp_soft s;
  (void)state;
  assert_int_equal(twp_soft_from_spring(1e-3, 1.9e6, 1.48e4, &s), 0);
  assert_true(fabs(s.erp - 1900.0 / 16700.0) < 1e-15);
  assert_true(fabs(s.cfm - 1.0 / 16700.0) < 1e-18);
}

/* Implicit spring: at rest the constraint force ERP depth / (h CFM) is kp depth. */
static void static_force_is_kp_depth(void **state)
{
  double h = 2e-3, kp = 5e5, kd = 3e3, depth = 0.01;
  twp_soft s;
  (void)state;
  assert_int_equal(twp_soft_from_spring(h, kp, kd, &s), 0);
  assert_true(fabs(s.erp * depth / (h * s.cfm) - kp * depth) < 1e-9 * kp * depth);
}

/* Limits: no damping gives ERP 1 (a stiff spring corrects fully), no stiffness ERP 0. */
static void limits(void **state)
{
  twp_soft s;
  (void)state;
  assert_int_equal(twp_soft_from_spring(1e-3, 1e6, 0.0, &s), 0);
  assert_true(fabs(s.erp - 1.0) < 1e-15 && fabs(s.cfm - 1e-3) < 1e-18);
  assert_int_equal(twp_soft_from_spring(1e-3, 0.0, 100.0, &s), 0);
  assert_true(s.erp == 0.0 && fabs(s.cfm - 0.01) < 1e-18);
}

static void rejects_bad_input(void **state)
{
  twp_soft s = {0.5, 0.5};
  (void)state;
  assert_int_equal(twp_soft_from_spring(0.0, 1e6, 1e3, &s), TWB_EINVAL);
  assert_int_equal(twp_soft_from_spring(-1e-3, 1e6, 1e3, &s), TWB_EINVAL);
  assert_int_equal(twp_soft_from_spring(1e-3, -1.0, 1e3, &s), TWB_EINVAL);
  assert_int_equal(twp_soft_from_spring(1e-3, 1e6, -1.0, &s), TWB_EINVAL);
  assert_int_equal(twp_soft_from_spring(1e-3, 0.0, 0.0, &s), TWB_EINVAL);
  assert_int_equal(twp_soft_from_spring(1e-3, NAN, 1e3, &s), TWB_EINVAL);
  assert_int_equal(twp_soft_from_spring(INFINITY, 1e6, 1e3, &s), -1);
  assert_int_equal(twp_soft_from_spring(1e-3, 1e6, 1e3, NULL), -1);
  assert_true(s.erp == 0.5 && s.cfm == 0.5);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(paper_tyre),
    cmocka_unit_test(static_force_is_kp_depth),
    cmocka_unit_test(limits),
    cmocka_unit_test(rejects_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
