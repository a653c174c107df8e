/* Touchdown on rigid ground when a run starts at or below the lifted side's
 * touchdown angle (a fourth wheel below the stance plane on uneven ground):
 * the side is on the ground, so the tilt lands again where it started
 * instead of falling through the ground and "tipping" the other way. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "twm_tilt.h"

typedef struct block {
  double phi_touch; /* rad */
} block;

/* A 100 kg block, CoM 1 m inside and 1 m above the axis (x): gravity pulls
 * it back, so a small outward rate rises a little and falls back. */
static int block_coeffs(double t, void *user, twm_tilt_coeffs *k)
{
  const block *b = user;
  (void)t;
  memset(k, 0, sizeof *k);
  k->J = 250.0;
  k->mass = 100.0;
  k->r_c[1] = 1.0;
  k->r_c[2] = 1.0;
  k->phi_touch = b->phi_touch;
  return TWB_OK;
}

static void run_block(double phi_touch, int method, twm_tilt_result *res)
{
  twm_tilt_solver *sol;
  block b = {phi_touch};
  twm_tilt_config cfg = twm_tilt_default_config();
  cfg.axis[0] = 1.0;
  cfg.gravity[2] = -9.81;
  cfg.coeffs = block_coeffs;
  cfg.user = &b;
  cfg.method = method;
  cfg.dt_fixed = 0.01;
  assert_int_equal(twm_tilt_create(&sol), TWB_OK);
  assert_int_equal(twm_tilt_run(sol, &cfg, 0.0, 0.05, 3.0, 31, res), TWB_OK);
  twm_tilt_destroy(sol);
}

static void lands_where_it_started(void **state)
{
  (void)state;
  for (int method = TWM_TILT_CVODE; method <= TWM_TILT_FIXED; method++) {
    twm_tilt_result flat, below;
    run_block(0.0, method, &flat);    /* touchdown angle at the start angle */
    run_block(0.05, method, &below);  /* the far side is below the stance plane */
    assert_true(flat.touched);
    assert_false(flat.tipped);
    assert_true(below.touched);
    assert_false(below.tipped);
    assert_double_equal(below.t_touch, flat.t_touch, 1e-6);
    assert_true(below.peak_phi < 0.01);
  }
}

int main(void)
{
  const struct CMUnitTest tests[] = {cmocka_unit_test(lands_where_it_started)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
