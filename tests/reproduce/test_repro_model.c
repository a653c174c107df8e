/* test_repro_model: trp_model_side on hand-made states of the 570D-class
 * chassis: start tilt and rate from the attitude, mirror symmetry of the
 * left and right tilts, no rise when the tilt moves inward, bad input. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "trp_model.h"
#include "twm_chassis.h"
#include "twb_math.h"

typedef struct fixture {
  twm_chassis chassis;
  twm_tilt_solver *sol;
} fixture;

static int setup(void **state)
{
  static fixture f;
  char err[256];
  if (twm_chassis_load(TILTWIN_SOURCE_CONFIG "/chassis/ecolog570d.json", &f.chassis, err, sizeof err) != 0)
    return -1;
  if (twm_tilt_create(&f.sol) != 0)
    return -1;
  *state = &f;
  return 0;
}

static int teardown(void **state)
{
  fixture *f = *state;
  twm_tilt_destroy(f->sol);
  return 0;
}

/* Level machine on its default legs, rolled by roll (rad, about O's x:
 * positive = left side up) and rolling at roll_rate (rad/s). */
static tiltwin_ChassisState rolled(const twm_chassis *c, double roll, double roll_rate)
{
  tiltwin_ChassisState s;
  memset(&s, 0, sizeof s);
  s.vehicle_id = 1;
  s.seq = 1;
  s.att_q[0] = cos(0.5 * roll);
  s.att_q[1] = sin(0.5 * roll);
  s.gyro[0] = roll_rate;
  for (int k = 0; k < 4; k++)
    s.leg_angle[k] = c->leg_angle0;
  return s;
}

static trp_model_in input(const fixture *f, const tiltwin_ChassisState *s, int side)
{
  trp_model_in in;
  memset(&in, 0, sizeof in);
  in.chassis = &f->chassis;
  in.state = s;
  in.side = side;
  in.method = TWM_TILT_CVODE;
  in.horizon = 2.0;
  in.nout = 41;
  return in;
}

static void test_start_from_attitude(void **state)
{
  fixture *f = *state;
  /* tilting left: left side down (negative roll), rolling further left */
  tiltwin_ChassisState s = rolled(&f->chassis, -2.0 * TWB_RAD_PER_DEG, -30.0 * TWB_RAD_PER_DEG);
  trp_model_in in = input(f, &s, 1);
  trp_model_out out;
  assert_int_equal(trp_model_side(f->sol, &in, &out), 0);
  assert_int_equal(out.wheel_a, TWM_FL);
  assert_int_equal(out.wheel_b, TWM_RL);
  /* outward over the left edge: the roll and rate with their sign flipped */
  assert_double_equal(out.phi0, 2.0 * TWB_RAD_PER_DEG, 1e-9);
  assert_double_equal(out.rate0, 30.0 * TWB_RAD_PER_DEG, 1e-9);
  /* gravity slows the tilt: it rises, peaks, and a 30 deg/s strike cannot
   * carry the CoM over the edge (static tip angle ~ 40 deg) */
  assert_true(out.peak > out.phi0 + 1.0 * TWB_RAD_PER_DEG);
  assert_true(out.t_peak > 0.0 && out.t_peak < 1.0);
  assert_false(out.tips);
}

static void test_mirror_symmetry(void **state)
{
  fixture *f = *state;
  tiltwin_ChassisState sl = rolled(&f->chassis, -2.0 * TWB_RAD_PER_DEG, -30.0 * TWB_RAD_PER_DEG);
  tiltwin_ChassisState sr = rolled(&f->chassis, 2.0 * TWB_RAD_PER_DEG, 30.0 * TWB_RAD_PER_DEG);
  trp_model_in il = input(f, &sl, 1), ir = input(f, &sr, -1);
  trp_model_out l, r;
  /* the same prescribed lift of the tilting side's legs on both sides */
  il.leg_acc[TWM_FL] = il.leg_acc[TWM_RL] = 60.0 * TWB_RAD_PER_DEG;
  ir.leg_acc[TWM_FR] = ir.leg_acc[TWM_RR] = 60.0 * TWB_RAD_PER_DEG;
  assert_int_equal(trp_model_side(f->sol, &il, &l), 0);
  assert_int_equal(trp_model_side(f->sol, &ir, &r), 0);
  assert_int_equal(r.wheel_a, TWM_FR);
  assert_int_equal(r.wheel_b, TWM_RR);
  assert_double_equal(l.phi0, r.phi0, 1e-12);
  assert_double_equal(l.rate0, r.rate0, 1e-12);
  assert_double_equal(l.peak, r.peak, 1e-8);
  assert_double_equal(l.t_peak, r.t_peak, 1e-8);
}

static void test_inward_motion_does_not_rise(void **state)
{
  fixture *f = *state;
  /* left side down but rolling back to the right: about the left edge the
   * tilt only falls, so the peak is the start */
  tiltwin_ChassisState s = rolled(&f->chassis, -2.0 * TWB_RAD_PER_DEG, 10.0 * TWB_RAD_PER_DEG);
  trp_model_in in = input(f, &s, 1);
  trp_model_out out;
  assert_int_equal(trp_model_side(f->sol, &in, &out), 0);
  assert_true(out.rate0 < 0.0);
  assert_double_equal(out.peak, out.phi0, 1e-12);
  assert_double_equal(out.t_peak, 0.0, 1e-12);
}

static void test_bad_input(void **state)
{
  fixture *f = *state;
  tiltwin_ChassisState s = rolled(&f->chassis, 0.0, 0.0);
  trp_model_in in = input(f, &s, 0);
  trp_model_out out;
  assert_int_equal(trp_model_side(f->sol, &in, &out), TWB_EINVAL);
  in.side = 1;
  assert_int_equal(trp_model_side(NULL, &in, &out), TWB_EINVAL);
  in.state = NULL;
  assert_int_equal(trp_model_side(f->sol, &in, &out), TWB_EINVAL);
  in.state = &s;
  s.att_q[0] = 0.0; /* degenerate quaternion */
  assert_int_equal(trp_model_side(f->sol, &in, &out), TWB_EINVAL);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_start_from_attitude),
    cmocka_unit_test(test_mirror_symmetry),
    cmocka_unit_test(test_inward_motion_does_not_rise),
    cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
