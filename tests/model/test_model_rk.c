/* test_model_rk: the Dormand-Prince pair (twm_rk) on the harmonic
 * oscillator y'' = -w^2 y, whose solution is known: its steps and its
 * interpolant keep the tolerance, a root is located where cos(w t) crosses
 * zero and only in its direction, a step ends exactly at its stop (one
 * within rounding is reached without a step), a root function given alone
 * locates the same crossings to the bit, and a bad problem or too few steps
 * are refused. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "twb_error.h"
#include "twm_rk.h"

#define W 3.0 /* rad/s */

/* y = (x, v), x(0) = 1, v(0) = 0: x = cos(W t), v = -W sin(W t); the roots
 * x (falls through 0 at t = pi/2W) and v (rises through 0 at t = pi/W). */
static int osc_fn(double t, const double *y, double *f, double *g, void *user)
{
  (void)t;
  (void)user;
  if (f) {
    f[0] = y[1];
    f[1] = -W * W * y[0];
  }
  if (g) {
    g[0] = y[0];
    g[1] = y[1];
  }
  return 0;
}

/* Root j alone, as osc_fn sets it; counts its calls in *user (an int). */
static int osc_root(double t, const double *y, int j, double *gj, void *user)
{
  (void)t;
  (*(int *)user)++;
  *gj = y[j];
  return 0;
}

static twm_rk_problem problem(int dir1)
{
  twm_rk_problem p = {.n = 2, .nroots = 2, .dir = {-1, dir1}, .fn = osc_fn, .user = NULL, .rtol = 1e-9,
                      .atol = {1e-12, 1e-12}, .hmax = 0.5, .max_steps = 10000};
  return p;
}

static void steps_and_interpolant_keep_the_tolerance(void **state)
{
  (void)state;
  twm_rk_problem p = problem(-1);
  p.nroots = 0;
  twm_rk r;
  const double y0[2] = {1.0, 0.0};
  assert_int_equal(twm_rk_start(&r, &p, 0.0, y0), TWB_OK);
  while (r.t < 4.0) {
    assert_int_equal(twm_rk_step(&r, 4.0, NULL), TWB_OK);
    assert_double_equal(r.y[0], cos(W * r.t), 1e-7);
    for (int i = 1; i < 4; i++) { /* inside the step, from its interpolant (order 4) */
      double t = r.t0 + i * (r.t - r.t0) / 4, y[2];
      twm_rk_dense(&r, t, y);
      assert_double_equal(y[0], cos(W * t), 1e-6);
      assert_double_equal(y[1], -W * sin(W * t), 3e-6);
    }
  }
  assert_double_equal(r.t, 4.0, 0.0); /* the last step ends at the stop exactly */
  assert_true(r.steps > 20 && r.steps < 400);
}

static void roots_are_located_in_their_direction(void **state)
{
  (void)state;
  twm_rk_problem p = problem(-1);
  twm_rk r;
  int fired[2];
  const double y0[2] = {1.0, 0.0};
  assert_int_equal(twm_rk_start(&r, &p, 0.0, y0), TWB_OK);
  do
    assert_int_equal(twm_rk_step(&r, 10.0, fired), TWB_OK);
  while (!fired[0] && !fired[1]);
  /* x falls through 0 first, at pi/2W; v's first crossing rises, not its direction */
  assert_true(fired[0] && !fired[1]);
  assert_double_equal(r.t, M_PI / (2 * W), 1e-9);
  assert_true(r.y[0] <= 0.0);
  do
    assert_int_equal(twm_rk_step(&r, 10.0, fired), TWB_OK);
  while (!fired[0] && !fired[1]);
  assert_true(fired[1]); /* v falls through 0 at 2 pi/W: the rise at pi/W was passed by */
  assert_double_equal(r.t, 2 * M_PI / W, 1e-9);
  /* either way: the rise of v at pi/W is a root too */
  p = problem(0);
  assert_int_equal(twm_rk_start(&r, &p, 0.0, y0), TWB_OK);
  int seen = 0;
  while (r.t < 1.2 * M_PI / W) {
    assert_int_equal(twm_rk_step(&r, 10.0, fired), TWB_OK);
    if (fired[1]) {
      assert_double_equal(r.t, M_PI / W, 1e-9);
      seen++;
    }
  }
  assert_int_equal(seen, 1);
}

/* Root crossings and the steps after them, with the root function alone and
 * without it. */
static void run_roots(const twm_rk_problem *p, double t_end, double *t_root, int *nroot, long *steps)
{
  twm_rk r;
  int fired[2];
  const double y0[2] = {1.0, 0.0};
  *nroot = 0;
  assert_int_equal(twm_rk_start(&r, p, 0.0, y0), TWB_OK);
  while (r.t < t_end) {
    assert_int_equal(twm_rk_step(&r, t_end, fired), TWB_OK);
    if ((fired[0] || fired[1]) && *nroot < 8)
      t_root[(*nroot)++] = r.t;
  }
  *steps = r.steps;
}

static void one_root_alone_locates_the_same(void **state)
{
  (void)state;
  int calls = 0, n_all, n_one;
  double t_all[8], t_one[8];
  long s_all, s_one;
  twm_rk_problem p = problem(0);
  run_roots(&p, 5.0, t_all, &n_all, &s_all);
  p.root = osc_root;
  p.user = &calls;
  run_roots(&p, 5.0, t_one, &n_one, &s_one);
  assert_int_equal(n_one, n_all);
  assert_int_equal(n_all, 7); /* by 5 s: x falls through 0 3 times, v crosses it 4 times */
  assert_memory_equal(t_one, t_all, sizeof(double) * (size_t)n_all);
  assert_int_equal(s_one, s_all);
  assert_true(calls > n_all); /* several iterations a root, each through it */
}

static void bad_problems_and_step_limits(void **state)
{
  (void)state;
  twm_rk_problem p = problem(-1);
  twm_rk r;
  const double y0[2] = {1.0, 0.0};
  twm_rk_problem bad = p;
  bad.n = 0;
  assert_int_equal(twm_rk_start(&r, &bad, 0.0, y0), TWB_EINVAL);
  bad = p;
  bad.atol[1] = 0.0;
  assert_int_equal(twm_rk_start(&r, &bad, 0.0, y0), TWB_EINVAL);
  bad = p;
  bad.nroots = TWM_RK_MAXROOTS + 1;
  assert_int_equal(twm_rk_start(&r, &bad, 0.0, y0), TWB_EINVAL);
  assert_int_equal(twm_rk_start(&r, &p, NAN, y0), TWB_EINVAL);
  /* a stop within rounding of the present (a root cut the last step just
   * before it) is reached without a step, not refused as too small a one */
  assert_int_equal(twm_rk_start(&r, &p, 1.0, y0), TWB_OK);
  assert_int_equal(twm_rk_step(&r, 1.0 + 2 * DBL_EPSILON, NULL), TWB_OK);
  assert_double_equal(r.t, 1.0 + 2 * DBL_EPSILON, 0.0);
  assert_int_equal(r.steps, 0);
  p.max_steps = 3;
  assert_int_equal(twm_rk_start(&r, &p, 0.0, y0), TWB_OK);
  int rc = TWB_OK;
  for (int i = 0; i < 10 && rc == TWB_OK; i++)
    rc = twm_rk_step(&r, 100.0, NULL);
  assert_int_equal(rc, TWB_ESOLVER);
  assert_int_equal(r.steps, 3);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(steps_and_interpolant_keep_the_tolerance),
      cmocka_unit_test(roots_are_located_in_their_direction),
      cmocka_unit_test(one_root_alone_locates_the_same),
      cmocka_unit_test(bad_problems_and_step_limits),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
