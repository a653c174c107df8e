/* mon_test: a double-precision tolerance assert for the monitor's cmocka tests
 * (the cmocka of Debian 12 only compares floats). Include after cmocka.h. */
#ifndef MON_TEST_H
#define MON_TEST_H

#include <math.h>

#ifndef assert_double_equal
static inline void mon_assert_near(double a, double b, double tol, const char *file, int line)
{
  if (!(fabs(a - b) <= tol)) {
    print_error("%.17g != %.17g (tolerance %g)\n", a, b, tol);
    _fail(file, line);
  }
}
#define assert_double_equal(a, b, tol) mon_assert_near((double)(a), (double)(b), (double)(tol), __FILE__, __LINE__)
#endif

#endif
