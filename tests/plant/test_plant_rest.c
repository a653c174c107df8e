/* test_plant_rest: the machine at rest on flat ground: the tyre normal forces
 * carry m g, the CoM, the wheel centres and the cylinder-force wheel loads of
 * the ODE model agree with the model library for the same chassis file. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "twm_estimate.h"
#include "twm_kin.h"
#include "twm_mass.h"
#include "plant_test.h"

static const char *scenario_path;

typedef struct rest {
  int n;
  tiltwin_ChassisState st;
  tiltwin_PlantTruth tr;
  double com_O[3];          /* m, plant CoM in O at the last sample */
  double centre_O[4][3];    /* m, plant wheel centres in O */
  twm_joints j;
  twm_chassis c;
} rest;

static void on_sample(void *user, const tiltwin_ChassisState *st, const tiltwin_PlantTruth *tr, const twp_vehicle *v)
{
  rest *r = user;
  r->n++;
  if (st != NULL)
    r->st = *st;
  r->tr = *tr;
  twp_vehicle_com_O(v, r->com_O);
  twp_vehicle_wheel_centres_O(v, r->centre_O);
  twp_vehicle_joints(v, &r->j);
  r->c = *twp_vehicle_chassis(v);
}

static int setup(void **state)
{
  static rest r;
  twp_run_opts o = plant_test_opts(scenario_path, on_sample, &r);
  o.duration = 3.0;
  memset(&r, 0, sizeof r);
  if (plant_test_run(&o, NULL) != 0)
    return -1;
  *state = &r;
  return r.n > 0 ? 0 : -1;
}

static void normal_forces_carry_mg(void **state)
{
  rest *r = *state;
  twm_bodyset b;
  double m, sum = 0.0;
  assert_int_equal(twm_mass_bodies(&r->c, &r->j, &b), 0);
  twm_mass_total(&b, &m, NULL, NULL);
  for (int k = 0; k < 4; k++) {
    assert_true(r->tr.in_contact[k]);
    sum += r->tr.normal_force[k];
  }
  printf("normal forces %.1f N vs m g %.1f N (%.4f %%)\n", sum, m * r->c.gravity, 100.0 * (sum / (m * r->c.gravity) - 1.0));
  assert_true(fabs(sum - m * r->c.gravity) < 0.005 * m * r->c.gravity);
}

static void com_matches_the_file(void **state)
{
  rest *r = *state;
  twm_bodyset b;
  double com[3];
  assert_int_equal(twm_mass_bodies(&r->c, &r->j, &b), 0);
  twm_mass_total(&b, NULL, com, NULL);
  printf("CoM in O: plant (%.4f %.4f %.4f) m, model (%.4f %.4f %.4f) m\n", r->com_O[0], r->com_O[1], r->com_O[2], com[0],
         com[1], com[2]);
  for (int i = 0; i < 3; i++)
    assert_true(fabs(r->com_O[i] - com[i]) < 1e-3);
}

/* One source of truth: the ODE wheels sit where the screw-theory kinematics put them. */
static void wheel_centres_match_kinematics(void **state)
{
  rest *r = *state;
  double c[4][3];
  assert_int_equal(twm_kin_wheel_centres(&r->c, &r->j, c), 0);
  for (int k = 0; k < 4; k++)
    for (int i = 0; i < 3; i++)
      assert_true(fabs(r->centre_O[k][i] - c[k][i]) < 1e-3);
}

/* Sensor conventions: the legs held at leg_angle0, the IMU reads +g up, and
 * the cylinder forces (pushing positive) give the truth's wheel loads through
 * the model's static leg balance. */
static void sensors_agree_with_truth(void **state)
{
  rest *r = *state;
  double p[4][3], load[4];
  twm_est_sensors in = {.have_f = 1};
  int inc[4];
  for (int k = 0; k < 4; k++)
    assert_true(fabs(r->st.leg_angle[k] - r->c.leg_angle0) < 2e-3);
  /* the front tyres carry more, so the chassis pitches down by about 0.06 deg */
  assert_true(fabs(r->st.accel[2] - r->c.gravity) < 0.01 && fabs(r->st.accel[0]) < 0.05);
  for (int i = 0; i < 3; i++) {
    in.down_O[i] = -r->st.accel[i];
    in.f_O[i] = r->st.accel[i];
  }
  memcpy(in.cyl_force, r->st.leg_cyl_force, sizeof in.cyl_force);
  memcpy(in.drive_torque, r->st.drive_torque, sizeof in.drive_torque);
  assert_int_equal(twm_estimate_contacts(&r->c, &r->j, &in, p, inc, load, NULL), 0);
  for (int k = 0; k < 4; k++) {
    printf("wheel %d: cylinder %.0f N -> load %.0f N, truth %.0f N\n", k, r->st.leg_cyl_force[k], load[k],
           r->tr.normal_force[k]);
    assert_true(r->st.leg_cyl_force[k] > 0.0);
    assert_true(fabs(load[k] - r->tr.normal_force[k]) < 0.02 * r->tr.normal_force[k]);
  }
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(normal_forces_carry_mg),
    cmocka_unit_test(com_matches_the_file),
    cmocka_unit_test(wheel_centres_match_kinematics),
    cmocka_unit_test(sensors_agree_with_truth),
  };
  if (argc != 2) {
    fprintf(stderr, "usage: %s idle_flat.json\n", argv[0]);
    return 2;
  }
  scenario_path = argv[1];
  return cmocka_run_group_tests(tests, setup, NULL);
}
