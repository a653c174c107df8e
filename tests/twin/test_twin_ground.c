/* test_twin_ground: where the twin on tyres that slide takes the ground to
 * be (twt__track_ground, twin/twt_bounce.c), against closed forms: on four
 * loaded wheels O stands the tyre's radius less its deflection over the
 * wheels' feet; in a flight O's height follows its measured velocity; on
 * landing the wheels pull it over TWT_GROUND_TAU; a wheel's weight in that pull
 * is its load. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "twb_math.h"
#include "twm_chassis.h"
#include "twm_mass.h"
#include "twt_internal.h"

typedef struct fixture {
  twm_chassis c;
  twt_engine *e;
  twt__vehicle v;
  twt__estimate x;
  tiltwin_ChassisState s;
} fixture;

static int setup(void **state)
{
  fixture *f = calloc(1, sizeof *f);
  twt_config cfg = twt_default_config();
  char err[256];
  if (f == NULL || twm_chassis_load(TILTWIN_SOURCE_CONFIG "/chassis/ecolog570d.json", &f->c, err, sizeof err)) {
    fprintf(stderr, "%s\n", f == NULL ? "out of memory" : err);
    goto fail;
  }
  cfg.tyres_slide = 1;
  if (twt_engine_create(&f->c, &cfg, &f->e) != 0)
    goto fail;
  /* a level machine, O's axes Gl's, its joints at the stance */
  for (int k = 0; k < TWM_NWHEELS; k++)
    f->x.j.theta[k] = f->c.leg_angle0;
  for (int i = 0; i < 3; i++)
    f->x.R[i][i] = 1.0;
  if (twm_mass_poses(&f->c, &f->x.j, &f->x.bodies) != 0)
    goto fail;
  *state = f;
  return 0;
fail:
  if (f != NULL)
    twt_engine_destroy(f->e);
  free(f);
  return -1;
}

static int teardown(void **state)
{
  fixture *f = *state;
  twt_engine_destroy(f->e);
  free(f);
  return 0;
}

/* Loads (N) on the wheels, in contact where above zero. */
static void set_loads(fixture *f, const double load[TWM_NWHEELS])
{
  f->x.loaded = 0;
  for (int k = 0; k < TWM_NWHEELS; k++) {
    f->x.load[k] = load[k];
    f->x.in_contact[k] = load[k] > 0.0;
    f->x.loaded += f->x.in_contact[k];
  }
}

/* O's height over level ground with wheel k down at deflection d (m). */
static double height_on(const fixture *f, int k, double d)
{
  return -f->x.bodies.wheel_centre[k][2] + f->c.r - d;
}

static void test_standing_then_flying_then_landing(void **state)
{
  fixture *f = *state;
  const double w = 44e3, still[4] = {w, w, w, w}, none[4] = {0, 0, 0, 0};
  double h0, d = w / f->c.tyre_kz, h;
  /* first sample: the wheels' measure, as it is */
  f->x.dt = 0.0;
  set_loads(f, still);
  twt__track_ground(f->e, &f->v, &f->s, &f->x);
  assert_true(f->v.ground_h_ok);
  h0 = height_on(f, TWM_FL, d);
  assert_double_equal(f->v.ground_h, h0, 1e-12);
  assert_double_equal(height_on(f, TWM_RR, d), h0, 1e-12); /* a level stance: every wheel says the same */
  /* thrown: 0.2 s of flight at 1.5 m/s up, then 0.1 s at -0.5 */
  set_loads(f, none);
  f->x.dt = 0.01;
  f->s.vel[2] = 1.5;
  for (int i = 0; i < 20; i++)
    twt__track_ground(f->e, &f->v, &f->s, &f->x);
  f->s.vel[2] = -0.5;
  for (int i = 0; i < 10; i++)
    twt__track_ground(f->e, &f->v, &f->s, &f->x);
  assert_double_equal(f->v.ground_h, h0 + 0.3 - 0.05, 1e-9);
  /* lands at rest: the wheels pull the height back over TWT_GROUND_TAU */
  f->s.vel[2] = 0.0;
  set_loads(f, still);
  h = f->v.ground_h;
  twt__track_ground(f->e, &f->v, &f->s, &f->x);
  assert_double_equal(f->v.ground_h, h + (h0 - h) * (1.0 - exp(-0.01 / TWT_GROUND_TAU)), 1e-12);
  for (int i = 0; i < 500; i++)
    twt__track_ground(f->e, &f->v, &f->s, &f->x);
  assert_double_equal(f->v.ground_h, h0, 1e-4); /* 5 s = 10 TWT_GROUND_TAU: e^-10 of 0.25 m */
}

/* Each loaded wheel says where the ground is by its own deflection, and
 * weighs in by its load (a wheel leaving the ground still reads a few kN
 * for a few samples: here 2 kN on the front right). */
static void test_wheels_weigh_by_load(void **state)
{
  fixture *f = *state;
  const double load[4] = {60e3, 2e3, 30e3, 0.0};
  double num = 0.0, den = 0.0;
  f->x.dt = 0.0;
  set_loads(f, load);
  for (int k = 0; k < TWM_NWHEELS; k++) {
    num += load[k] * height_on(f, k, load[k] / f->c.tyre_kz);
    den += load[k];
  }
  twt__track_ground(f->e, &f->v, &f->s, &f->x);
  assert_double_equal(f->v.ground_h, num / den, 1e-12);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test_setup_teardown(test_standing_then_flying_then_landing, setup, teardown),
    cmocka_unit_test_setup_teardown(test_wheels_weigh_by_load, setup, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
