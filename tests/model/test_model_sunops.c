/* test_model_sunops: twm_sunops's operations give SUNDIALS's results bit for
 * bit: the serial vector's on every case N_VLinearSum and N_VScale tell apart
 * (coefficients 1, -1, equal, opposite, other; results in place or not). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>
#include <nvector/nvector_serial.h>

#include "twm_sunops.h"

#define LEN 5

typedef struct pair {
  SUNContext ctx;
  N_Vector ref[3], fast[3]; /* x, y, z: SUNDIALS's own operations, and ours */
} pair;

static const double X0[LEN] = {0.1, -2.5e-3, 3.0, 1e-300, -7.25};
static const double Y0[LEN] = {1.0 / 3.0, 4.0e8, -0.2, 2.0, 1e-17};

static int setup(void **state)
{
  static pair p;
  if (SUNContext_Create(NULL, &p.ctx) != 0)
    return -1;
  for (int i = 0; i < 3; i++) {
    p.ref[i] = N_VNew_Serial(LEN, p.ctx);
    p.fast[i] = N_VNew_Serial(LEN, p.ctx);
    if (p.ref[i] == NULL || p.fast[i] == NULL)
      return -1;
    twm__sunops_vector(p.fast[i]);
  }
  *state = &p;
  return 0;
}

static int teardown(void **state)
{
  pair *p = *state;
  for (int i = 0; i < 3; i++) {
    N_VDestroy(p->ref[i]);
    N_VDestroy(p->fast[i]);
  }
  SUNContext_Free(&p->ctx);
  return 0;
}

static void reset(pair *p)
{
  for (int s = 0; s < 2; s++) {
    N_Vector *v = s ? p->fast : p->ref;
    memcpy(N_VGetArrayPointer(v[0]), X0, sizeof X0);
    memcpy(N_VGetArrayPointer(v[1]), Y0, sizeof Y0);
    N_VConst(0.5, v[2]);
  }
}

static void assert_same(const pair *p)
{
  for (int i = 0; i < 3; i++)
    assert_memory_equal(N_VGetArrayPointer(p->ref[i]), N_VGetArrayPointer(p->fast[i]), LEN * sizeof(double));
}

/* The operations really are replaced (a test that could not fail otherwise). */
static void test_ops_replaced(void **state)
{
  pair *p = *state;
  assert_ptr_not_equal(p->fast[0]->ops->nvlinearsum, p->ref[0]->ops->nvlinearsum);
  assert_ptr_not_equal(p->fast[0]->ops->nvwrmsnorm, p->ref[0]->ops->nvwrmsnorm);
  N_Vector c = N_VClone(p->fast[0]);
  assert_non_null(c);
  assert_ptr_equal(c->ops->nvlinearsum, p->fast[0]->ops->nvlinearsum);
  N_VDestroy(c);
}

static void test_linear_sum(void **state)
{
  pair *p = *state;
  const double coef[] = {1.0, -1.0, 0.0, 0.75, -0.75, 3.1e-5, -2.0};
  const int n = (int)(sizeof coef / sizeof coef[0]);
  for (int ia = 0; ia < n; ia++)
    for (int ib = 0; ib < n; ib++)
      for (int out = 0; out < 3; out++) { /* z, x or y receives the result */
        reset(p);
        N_VLinearSum(coef[ia], p->ref[0], coef[ib], p->ref[1], p->ref[out]);
        N_VLinearSum(coef[ia], p->fast[0], coef[ib], p->fast[1], p->fast[out]);
        assert_same(p);
      }
}

static void test_scale_and_the_rest(void **state)
{
  pair *p = *state;
  const double coef[] = {1.0, -1.0, 0.0, 0.3, -1e10};
  for (int ic = 0; ic < 5; ic++)
    for (int out = 0; out < 3; out += 2) { /* in place or into z */
      reset(p);
      N_VScale(coef[ic], p->ref[0], p->ref[out]);
      N_VScale(coef[ic], p->fast[0], p->fast[out]);
      assert_same(p);
    }
  reset(p);
  N_VAbs(p->ref[0], p->ref[2]);
  N_VAbs(p->fast[0], p->fast[2]);
  assert_same(p);
  N_VInv(p->ref[1], p->ref[2]);
  N_VInv(p->fast[1], p->fast[2]);
  assert_same(p);
  N_VConst(-4.5, p->ref[2]);
  N_VConst(-4.5, p->fast[2]);
  assert_same(p);
  double r = N_VWrmsNorm(p->ref[0], p->ref[1]), f = N_VWrmsNorm(p->fast[0], p->fast[1]);
  assert_memory_equal(&r, &f, sizeof r);
  r = N_VWSqrSumLocal(p->ref[1], p->ref[0]);
  f = N_VWSqrSumLocal(p->fast[1], p->fast[0]);
  assert_memory_equal(&r, &f, sizeof r);
  N_VConst(0.0, p->ref[2]); /* a zero norm: SUNRsqrt's branch */
  N_VConst(0.0, p->fast[2]);
  r = N_VWrmsNorm(p->ref[2], p->ref[1]);
  f = N_VWrmsNorm(p->fast[2], p->fast[1]);
  assert_memory_equal(&r, &f, sizeof r);
}

/* The vector-array operations (with fused operations set, N_VLinearCombination
 * and the others call ours instead of composing scale and linear sum). */
static void test_vector_arrays(void **state)
{
  pair *p = *state;
  double c[3] = {1.0, -0.4, 2.5}, out[2][LEN];
  assert_non_null(p->fast[0]->ops->nvlinearcombination);
  for (int s = 0; s < 2; s++) {
    N_Vector *v = s ? p->fast : p->ref, X[2] = {v[0], v[1]};
    reset(p);
    assert_int_equal(N_VLinearCombination(2, c + 1, X, v[2]), 0);
    memcpy(out[s], N_VGetArrayPointer(v[2]), sizeof out[s]);
  }
  assert_memory_equal(out[0], out[1], sizeof out[0]);
  reset(p);
  for (int s = 0; s < 2; s++) {
    N_Vector *v = s ? p->fast : p->ref, Y[2] = {v[1], v[2]}, Z[2] = {v[2], v[1]};
    assert_int_equal(N_VScaleAddMulti(2, c + 1, v[0], Y, Z), 0);
  }
  assert_same(p);
  reset(p);
  for (int s = 0; s < 2; s++) {
    N_Vector *v = s ? p->fast : p->ref, X[2] = {v[0], v[1]}, Z[2] = {v[2], v[1]};
    assert_int_equal(N_VScaleVectorArray(2, c, X, Z), 0);
  }
  assert_same(p);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ops_replaced),
      cmocka_unit_test(test_linear_sum),
      cmocka_unit_test(test_scale_and_the_rest),
      cmocka_unit_test(test_vector_arrays),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
