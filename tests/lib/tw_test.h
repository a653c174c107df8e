/* tw_test: a double-precision tolerance assert for the project's cmocka tests
 * (Debian 12's cmocka 1.1 assert_float_equal compares as float, which would
 * make a 1e-9 tolerance a 1e-7 one). Include after cmocka.h. */
#ifndef TW_TEST_H
#define TW_TEST_H

#include <math.h>

#ifndef assert_double_equal
static inline void tw_assert_near(double a, double b, double tol, const char *file, int line)
{
  if (!(fabs(a - b) <= tol)) {
    print_error("%.17g != %.17g (tolerance %g)\n", a, b, tol);
    _fail(file, line);
  }
}
#define assert_double_equal(a, b, tol) tw_assert_near((double)(a), (double)(b), (double)(tol), __FILE__, __LINE__)
#endif

#endif
