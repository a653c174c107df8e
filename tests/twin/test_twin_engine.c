/* Tests of twt_engine, the twin's per-vehicle pipeline (no DDS): estimates at
 * rest and while tipping, rejection counting and logging, skipped samples,
 * the vehicle table under churn, a polluted or restarted clock, eviction of
 * silent vehicles. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "twb_math.h"
#include "twm_attitude.h"
#include "twm_chassis.h"
#include "twm_tilt.h"
#include "tw_traj.h"
#include "twt_engine.h"

#define CHASSIS_FILE TILTWIN_SOURCE_CONFIG "/chassis/ecolog570d.json"

typedef struct fixture {
  twm_chassis c;
  twt_engine *e;
  FILE *log;
  tw_traj_store traj;
  tiltwin_TwinEstimate est;
} fixture;

static int setup(void **state)
{
  static fixture f;
  char err[256];
  twt_config cfg = twt_default_config();
  memset(&f, 0, sizeof f);
  if (twm_chassis_load(CHASSIS_FILE, &f.c, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  f.log = tmpfile();
  cfg.log = f.log;
  if (f.log == NULL || twt_engine_create(&f.c, &cfg, &f.e) != 0)
    return -1;
  tw_traj_attach(&f.est, &f.traj);
  *state = &f;
  return 0;
}

static int teardown(void **state)
{
  fixture *f = *state;
  twt_engine_destroy(f->e);
  fclose(f->log);
  return 0;
}

/* Cylinder force that holds a wheel-leg in the air: its own weight moment
 * about the pivot (arm CoM and wheel centre levers from the chassis file). */
static double lifted_force(const fixture *f)
{
  double cth = cos(f->c.leg_angle0);
  double arm = f->c.leg.mass * f->c.leg.com[0] * cth, wheel = f->c.wheel.mass * f->c.L1 * cth;
  return -(arm + wheel) * f->c.gravity / f->c.leg_cyl_lever;
}

/* A level machine at rest in its nominal stance, every wheel carrying a
 * quarter of the weight (cylinder force from the leg's moment balance). */
static tiltwin_ChassisState level_state(const fixture *f, uint32_t id, uint64_t seq)
{
  tiltwin_ChassisState s;
  double load = 18100.0 * f->c.gravity / 4.0;
  memset(&s, 0, sizeof s);
  s.vehicle_id = id;
  s.seq = seq;
  s.t_ns = (int64_t)seq * 10000000;
  s.att_q[0] = 1.0;
  s.accel[2] = f->c.gravity; /* specific force at rest: -g, i.e. +g up */
  for (int k = 0; k < 4; k++) {
    s.leg_angle[k] = f->c.leg_angle0;
    s.leg_length[k] = f->c.L1;
    s.leg_cyl_force[k] = load * f->c.L1 * cos(f->c.leg_angle0) / f->c.leg_cyl_lever;
  }
  return s;
}

/* Attitude rolled by roll (rad) about x: a right-hand roll raises the left (+y) side. */
static void set_roll(tiltwin_ChassisState *s, double roll)
{
  s->att_q[0] = cos(roll / 2);
  s->att_q[1] = sin(roll / 2);
}

/* s rolled by roll (rad, set_roll) with the specific force of rest turned
 * with it, balancing on its right wheels: the left legs held in the air. */
static void on_right_wheels(const fixture *f, tiltwin_ChassisState *s, double roll)
{
  set_roll(s, roll);
  s->accel[1] = f->c.gravity * sin(roll);
  s->accel[2] = f->c.gravity * cos(roll);
  s->leg_cyl_force[TWM_FL] = s->leg_cyl_force[TWM_RL] = lifted_force(f);
}

/* O's velocity in s when the chassis pivots on its tilt axis at its gyro
 * rate, v = w x (O - p) for p on the axis (the twin's axis for s, asked of a
 * vehicle of its own): what a machine really rolling over an edge shows, and
 * what the twin's start rate (the angular momentum about the axis) reads. */
static void pivot_on_axis(fixture *f, tiltwin_ChassisState *s)
{
  tiltwin_ChassisState probe = *s;
  double R[3][3], w[3], r[3], v[3];
  probe.vehicle_id = s->vehicle_id + 900000;
  assert_int_equal(twt_engine_process(f->e, &probe, &f->est, NULL), 0);
  assert_int_equal(twm_attitude_frame(s->att_q, R), 0);
  twb_mv(TWB_CM33(R), s->gyro, w);
  for (int i = 0; i < 3; i++)
    r[i] = -f->est.axis_point[i]; /* Gl's origin is O */
  twb_cross(w, r, v);
  twb_mtv(TWB_CM33(R), v, s->vel);
}

static void level_rest_is_stable(void **state)
{
  fixture *f = *state;
  tiltwin_ChassisState s = level_state(f, 1, 1);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  assert_int_equal(f->est.polygon_n, 4);
  for (int k = 0; k < 4; k++)
    assert_true(f->est.in_contact[k]);
  /* Lateral edges are the critical ones: half track a plus nothing else. */
  assert_true(f->est.static_margin > 0.5 && f->est.static_margin <= f->c.a + 1e-9);
  assert_true(f->est.esm > 0.0 && f->est.fa_measure > 0.0 && f->est.dyn_energy_margin > 0.0);
  assert_false(f->est.tips_over);
  assert_true(f->est.time_to_tip < 0.0);
  assert_double_equal(f->est.tilt_angle, 0.0, 1e-12);
  assert_int_equal(tw_traj_length(&f->est), 31);
  assert_double_equal(tw_traj_point(&f->est, 30).t, 3.0, 1e-6);
  /* axis direction is a unit vector in the horizontal plane */
  double n = sqrt(f->est.axis_dir[0] * f->est.axis_dir[0] + f->est.axis_dir[1] * f->est.axis_dir[1] +
                  f->est.axis_dir[2] * f->est.axis_dir[2]);
  assert_double_equal(n, 1.0, 1e-9);
}

/* Balancing on the right wheels with a fast outward roll rate: the
 * prediction must tip over, and quickly. */
static void fast_roll_on_two_wheels_tips(void **state)
{
  fixture *f = *state;
  tiltwin_ChassisState s = level_state(f, 2, 1);
  on_right_wheels(f, &s, 0.35);
  s.leg_cyl_force[1] *= 2.0;
  s.leg_cyl_force[3] *= 2.0;
  s.gyro[0] = 1.5; /* rad/s, rolling further right */
  pivot_on_axis(f, &s);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  assert_false(f->est.in_contact[0]);
  assert_true(f->est.in_contact[1] && f->est.in_contact[3]);
  assert_true(f->est.tilt_rate > 1.0);
  assert_true(f->est.tips_over);
  assert_true(f->est.time_to_tip > 0.0 && f->est.time_to_tip < 1.0);
}

/* The same two-wheel stance rolling back toward the ground does not tip. */
static void slow_roll_back_does_not_tip(void **state)
{
  fixture *f = *state;
  tiltwin_ChassisState s = level_state(f, 3, 1);
  on_right_wheels(f, &s, 0.10);
  s.gyro[0] = -0.2; /* back toward level */
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  assert_false(f->est.tips_over);
  assert_true(f->est.peak_tilt < 0.5);
}

/* On its right wheels, at rest but for a sideways slide toward them at
 * 1.5 m/s: on tyres that grip a landing on that edge trips the machine, so
 * the slide is tilting energy (the dynamic energy margin below the ESM, a
 * rising prediction); told its tyres slide (twt_config.tyres_slide) the twin
 * takes none (the margin is the ESM, the tilt does not rise). */
static void sliding_machine_tilts_only_on_grip(void **state)
{
  fixture *f = *state;
  twt_config cfg = twt_default_config();
  twt_engine *slide;
  tiltwin_ChassisState s = level_state(f, 11, 1);
  on_right_wheels(f, &s, 0.10);
  s.vel[1] = -1.5; /* body y is left: toward the right wheels */
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  assert_true(f->est.dyn_energy_margin < f->est.esm - 1e3);
  assert_true(f->est.peak_tilt > f->est.tilt_angle + 0.01);
  cfg.log = f->log;
  cfg.tyres_slide = 1;
  assert_int_equal(twt_engine_create(&f->c, &cfg, &slide), 0);
  assert_int_equal(twt_engine_process(slide, &s, &f->est, NULL), 0);
  assert_double_equal(f->est.dyn_energy_margin, f->est.esm, 1e-6 * f->est.esm);
  assert_true(f->est.peak_tilt <= f->est.tilt_angle + 1e-3);
  twt_engine_destroy(slide);
}

/* Told the tyres slide, the twin predicts the machine as a free body on
 * its tyres (twm_bounce). Pivoting fast on its right wheels, the rigid
 * tilt tips it; the free body starts from the same tilt and rate, and its
 * tilt slows faster: its wheels cannot pull the CoM sideways, so the whole
 * of their load turns the machine about its CoM (about 6 rad/s^2 here: m g
 * times the CoM's 0.6 m lever over the 1.7e4 kg m^2 roll inertia), where
 * the rigid tilt turns the whole machine about the edge (inertia 5e4).
 * Rolling slowly back it does not tip and lands. Each is a new prediction. */
static void free_body_on_tyres_that_slide(void **state)
{
  fixture *f = *state;
  twt_config cfg = twt_default_config();
  twt_engine *slide;
  twt_counters c;
  tiltwin_ChassisState s = level_state(f, 12, 1);
  double rigid_rate, tilt;
  on_right_wheels(f, &s, 0.35);
  s.leg_cyl_force[1] *= 2.0;
  s.leg_cyl_force[3] *= 2.0;
  s.gyro[0] = 1.5;
  pivot_on_axis(f, &s);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  assert_true(f->est.tips_over);
  rigid_rate = tw_traj_point(&f->est, 1).rate; /* 0.1 s on */
  tilt = f->est.tilt_angle;
  cfg.log = f->log;
  cfg.tyres_slide = 1;
  cfg.tyre_damping = 0.0;
  assert_int_equal(twt_engine_create(&f->c, &cfg, &slide), 0);
  assert_int_equal(twt_engine_process(slide, &s, &f->est, NULL), 0);
  assert_double_equal(tw_traj_point(&f->est, 0).angle, tilt, 1e-6);
  assert_double_equal(tw_traj_point(&f->est, 0).rate, f->est.tilt_rate, 1e-6);
  assert_true(tw_traj_point(&f->est, 1).rate < rigid_rate - 0.2);
  assert_true(tw_traj_point(&f->est, 1).rate > 0.0);
  s = level_state(f, 13, 1);
  on_right_wheels(f, &s, 0.10);
  s.gyro[0] = -0.2; /* back toward level */
  assert_int_equal(twt_engine_process(slide, &s, &f->est, NULL), 0);
  assert_false(f->est.tips_over);
  assert_true(f->est.peak_tilt < 0.15);
  twt_engine_counters(slide, &c, NULL);
  assert_int_equal(c.predictions, 2);
  twt_engine_destroy(slide);
}

/* The twin's prediction tolerances (twt_config.pred_rtol, pred_atol) move a
 * prediction by at most 1e-5 rad and 1e-5 s from one solved 10^4 times
 * tighter: on the right wheels at 0.05 to 0.4 rad, rolling back at 0.3 rad/s
 * to outward at 2 rad/s, tipping or not, the same verdict, time to tip, peak
 * and trajectory. Each start is a fresh vehicle: every estimate is solved. */
static void prediction_within_its_tolerance_bound(void **state)
{
  fixture *f = *state;
  static tw_traj_store traj;
  tiltwin_TwinEstimate ref = f->est;
  twt_config cfg = twt_default_config();
  twt_engine *tight;
  twt_counters c;
  int tipped = 0, n = 0;
  uint32_t id = 500;
  tw_traj_attach(&ref, &traj);
  cfg.log = f->log;
  cfg.method = TWM_TILT_CVODE; /* another method, 10^4 times tighter */
  cfg.pred_rtol *= 1e-4;
  cfg.pred_atol *= 1e-4;
  assert_int_equal(twt_engine_create(&f->c, &cfg, &tight), 0);
  for (double roll = 0.05; roll < 0.41; roll += 0.05)
    for (double rate = -0.3; rate < 2.01; rate += 0.23, n++) {
      tiltwin_ChassisState s = level_state(f, id++, 1);
      on_right_wheels(f, &s, roll);
      s.gyro[0] = rate;
      pivot_on_axis(f, &s);
      assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
      assert_int_equal(twt_engine_process(tight, &s, &ref, NULL), 0);
      assert_int_equal(f->est.tips_over, ref.tips_over);
      tipped += ref.tips_over;
      assert_double_equal(f->est.time_to_tip, ref.time_to_tip, 1e-5);
      assert_double_equal(f->est.peak_tilt, ref.peak_tilt, 1e-5);
      assert_double_equal(f->est.time_to_peak, ref.time_to_peak, 1e-5);
      assert_int_equal(tw_traj_length(&f->est), tw_traj_length(&ref));
      for (uint32_t k = 0; k < tw_traj_length(&ref); k++) {
        assert_double_equal(tw_traj_point(&f->est, k).angle, tw_traj_point(&ref, k).angle, 1e-5);
        assert_double_equal(tw_traj_point(&f->est, k).rate, tw_traj_point(&ref, k).rate, 1e-4);
      }
    }
  twt_engine_counters(tight, &c, NULL);
  assert_int_equal(c.predictions, (uint64_t)n); /* none stood in its stance */
  assert_true(tipped > n / 4 && tipped < n);    /* both verdicts covered */
  twt_engine_destroy(tight);
}

/* Standing on a diagonal pair (front left and rear right loaded, the other
 * two in the air), rolled 0.03 rad from the level ground it stood on and
 * rocking slowly either way: the machine stands on the pair's wheel off the
 * published edge (front right - rear right), so the prediction rests at the
 * tilt it has. It had taken the other off-edge wheel, in the air, for the
 * one to land on, and predicted a fall back to the ground last seen under
 * three wheels within 0.3 s (a false DIVERGENCE on generated rough ground). */
static void diagonal_pair_rests_where_it_stands(void **state)
{
  fixture *f = *state;
  const double roll = 0.03, rate[2] = {-0.05, 0.05};
  for (int r = 0; r < 2; r++) {
    tiltwin_ChassisState s = level_state(f, 14 + r, 1);
    s.gyro[0] = rate[r]; /* the same on both samples: no roll acceleration in the loads */
    assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0); /* the ground: level */
    s.seq = 2;
    s.t_ns += 10000000;
    for (int k = 0; k < 4; k++)
      s.leg_cyl_force[k] *= 2.0;
    s.leg_cyl_force[TWM_FR] = s.leg_cyl_force[TWM_RL] = lifted_force(f);
    set_roll(&s, roll);
    s.accel[1] = f->c.gravity * sin(roll);
    s.accel[2] = f->c.gravity * cos(roll);
    assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
    assert_true(f->est.in_contact[TWM_FL] && f->est.in_contact[TWM_RR]);
    assert_false(f->est.in_contact[TWM_FR] || f->est.in_contact[TWM_RL]);
    assert_int_equal(f->est.axis_wheels[0], TWM_FR);
    assert_int_equal(f->est.axis_wheels[1], TWM_RR);
    assert_double_equal(f->est.tilt_angle, roll, 1e-9);
    assert_false(f->est.tips_over);
    assert_int_equal(tw_traj_length(&f->est), 31);
    for (uint32_t k = 0; k < tw_traj_length(&f->est); k++)
      assert_double_equal(tw_traj_point(&f->est, k).angle, roll, 1e-3);
  }
}

/* One wheel lifted: the support is a triangle, but the published tilt axis
 * is an edge of the four-wheel footprint (over the triangle's diagonal the
 * chassis only rocks onto the lifted wheel). */
static void lifted_wheel_axis_is_a_footprint_edge(void **state)
{
  fixture *f = *state;
  tiltwin_ChassisState s = level_state(f, 7, 1);
  s.leg_cyl_force[TWM_FR] = lifted_force(f);
  s.gyro[0] = 0.3;
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  assert_int_equal(f->est.polygon_n, 3);
  assert_false(f->est.in_contact[TWM_FR]);
  assert_true(fabs(f->est.axis_dir[0]) > 0.999 || fabs(f->est.axis_dir[1]) > 0.999);
  assert_false(f->est.tips_over);
}

/* A prediction is re-based on a later sample that it predicted right, and
 * solved afresh when the sample departs from it. */
static void predictions_are_rebased_while_they_hold(void **state)
{
  fixture *f = *state;
  twt_counters c0, c1, c2;
  tiltwin_ChassisState s = level_state(f, 6, 1);
  on_right_wheels(f, &s, 0.35);
  s.gyro[0] = 1.5;
  pivot_on_axis(f, &s);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  double ttt = f->est.time_to_tip, a1 = tw_traj_point(&f->est, 1).angle;
  double r1 = tw_traj_point(&f->est, 1).rate;
  assert_true(f->est.tips_over);
  twt_engine_counters(f->e, &c0, NULL);
  /* 0.1 s later (one trajectory spacing), where the prediction said it would be */
  s.seq = 2;
  s.t_ns += 100000000 - 1; /* just under predict_every */
  set_roll(&s, a1);
  s.gyro[0] = r1;
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  twt_engine_counters(f->e, &c1, NULL);
  assert_int_equal(c1.reused - c0.reused, 1);
  assert_int_equal(c1.predictions, c0.predictions);
  assert_double_equal(f->est.time_to_tip, ttt - 0.1, 1e-6);
  /* a sample the prediction did not foresee: solved again */
  s.seq = 3;
  s.t_ns += 10000000;
  s.gyro[0] = r1 + 0.5;
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  twt_engine_counters(f->e, &c2, NULL);
  assert_int_equal(c2.predictions - c1.predictions, 1);
}

/* s is refused by the validator for reason want, and the estimate is untouched. */
static void assert_rejected(fixture *f, const tiltwin_ChassisState *s, tw_val_result want)
{
  uint64_t seq = f->est.seq, state_seq = f->est.state_seq;
  tw_val_result why = TW_VAL_OK;
  assert_int_equal(twt_engine_process(f->e, s, &f->est, &why), TWB_EREJECTED);
  assert_int_equal(why, want);
  assert_int_equal(f->est.seq, seq);
  assert_int_equal(f->est.state_seq, state_seq);
}

static void rejections_are_counted_and_logged_once(void **state)
{
  fixture *f = *state;
  twt_counters c0, c1;
  char line[512];
  int lines = 0;
  twt_engine_counters(f->e, &c0, NULL);
  for (uint64_t k = 1; k <= 5; k++) {
    tiltwin_ChassisState s = level_state(f, 4, k);
    s.gyro[2] = NAN;
    assert_rejected(f, &s, TW_VAL_NONFINITE);
  }
  tiltwin_ChassisState s = level_state(f, 4, 10);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  s = level_state(f, 4, 9); /* time going backwards */
  assert_rejected(f, &s, TW_VAL_TIME_BACKWARDS);
  twt_engine_counters(f->e, &c1, NULL);
  assert_int_equal(c1.rejected - c0.rejected, 6);
  assert_int_equal(c1.rejected_by[TW_VAL_NONFINITE] - c0.rejected_by[TW_VAL_NONFINITE], 5);
  rewind(f->log);
  while (fgets(line, sizeof line, f->log))
    lines += strstr(line, "vehicle 4:") != NULL;
  assert_int_equal(lines, 2); /* one per kind */
}

static void seq_gaps_count_as_skipped(void **state)
{
  fixture *f = *state;
  uint64_t sk0, sk1;
  twt_counters c;
  twt_engine_counters(f->e, &c, &sk0);
  tiltwin_ChassisState s = level_state(f, 5, 1);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  s = level_state(f, 5, 8);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  twt_engine_counters(f->e, &c, &sk1);
  assert_int_equal(sk1 - sk0, 6);
  /* a rejected sample was seen: it is no gap */
  s = level_state(f, 5, 9);
  s.gyro[0] = NAN;
  assert_rejected(f, &s, TW_VAL_NONFINITE);
  s = level_state(f, 5, 10);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  twt_engine_counters(f->e, &c, &sk0);
  assert_int_equal(sk0, sk1);
}

/* A rejected sample with a huge seq (garbage) does not move the vehicle's
 * seq: the gap to the next accepted one is not counted as skipped. */
static void rejected_seq_is_not_skipped(void **state)
{
  fixture *f = *state;
  uint64_t sk0, sk1;
  twt_counters c;
  tiltwin_ChassisState s = level_state(f, 8, 1);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  twt_engine_counters(f->e, &c, &sk0);
  s = level_state(f, 8, 2);
  s.seq = UINT64_MAX / 2;
  s.status = 1;
  assert_rejected(f, &s, TW_VAL_STATUS);
  s = level_state(f, 8, 2);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  twt_engine_counters(f->e, &c, &sk1);
  assert_int_equal(sk1, sk0);
  s = level_state(f, 8, 6); /* 3, 4 and 5 never came */
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  twt_engine_counters(f->e, &c, &sk1);
  assert_int_equal(sk1 - sk0, 3);
}

/* A sample from the far future is rejected without moving the vehicle's
 * clock; its next real sample is taken. */
static void future_sample_does_not_lock_out(void **state)
{
  fixture *f = *state;
  tiltwin_ChassisState s = level_state(f, 9, 1);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  s = level_state(f, 9, 2);
  s.t_ns = INT64_MAX;
  assert_rejected(f, &s, TW_VAL_TIME_JUMP);
  s = level_state(f, 9, 3);
  s.drive_torque[1] = 3e5;
  assert_rejected(f, &s, TW_VAL_DRIVE_RANGE);
  s = level_state(f, 9, 4);
  assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  assert_int_equal(f->est.state_seq, 4);
}

/* An engine of its own, with a clock from 0 (the receiver's). */
static twt_engine *clocked_engine(const fixture *f, double evict_after)
{
  twt_config cfg = twt_default_config();
  twt_engine *e;
  cfg.evict_after = evict_after;
  assert_int_equal(twt_engine_create(&f->c, &cfg, &e), 0);
  assert_int_equal(twt_engine_evict(e, 0, NULL, NULL), 0);
  return e;
}

/* With a receiver clock: a sample running 2 s ahead of it is rejected, the
 * next is taken; a plant restarted under the same id (time far back) is
 * taken after time_resync, as a first sample. */
static void clock_ahead_and_restart(void **state)
{
  fixture *f = *state;
  twt_engine *e = clocked_engine(f, 60.0);
  twt_counters c;
  int64_t rx = 0;
  for (uint64_t k = 1001; k <= 1050; k++, rx += 10000000) { /* 10.01 s to 10.5 s of a long run */
    tiltwin_ChassisState s = level_state(f, 1, k);
    twt_engine_evict(e, rx, NULL, NULL);
    if (k == 1020)
      s.t_ns += 2000000000;
    assert_int_equal(twt_engine_process(e, &s, &f->est, NULL), k == 1020 ? TWB_EREJECTED : 0);
  }
  for (uint64_t r = 1; rx < 2000000000; r++, rx += 10000000) { /* the new run from 0.01 s */
    tiltwin_ChassisState s = level_state(f, 1, r);
    twt_engine_evict(e, rx, NULL, NULL);
    assert_int_equal(twt_engine_process(e, &s, &f->est, NULL), rx < 1500000000 ? TWB_EREJECTED : 0);
  }
  assert_int_equal(f->est.state_seq, 150);
  twt_engine_counters(e, &c, NULL);
  assert_int_equal(c.rejected_by[TW_VAL_TIME_AHEAD], 1);
  assert_int_equal(c.rejected_by[TW_VAL_TIME_BACKWARDS], 100);
  assert_int_equal(c.model_errors, 0);
  twt_engine_destroy(e);
}

/* twt_evicted_fn: counts the vehicles told and adds up their ids. */
static void count_evicted(void *user, uint32_t vehicle_id)
{
  uint64_t *n_sum = user;
  n_sum[0]++;
  n_sum[1] += vehicle_id;
}

/* A spray of 10 000 vehicle ids, one sample each, then silence: after
 * evict_after the table is empty again, and its memory does not grow over
 * repeated sprays. */
static void silent_vehicles_are_evicted(void **state)
{
  fixture *f = *state;
  twt_engine *e = clocked_engine(f, 60.0);
  size_t cap = 0;
  int64_t t0 = 0;
  for (int round = 0; round < 3; round++, t0 += 100000000000LL) {
    twt_engine_evict(e, t0, NULL, NULL);
    for (uint32_t id = 0; id < 10000; id++) {
      tiltwin_ChassisState s = level_state(f, 100000 + id * 7, 1);
      assert_int_equal(twt_engine_process(e, &s, &f->est, NULL), 0);
    }
    assert_int_equal(twt_engine_active(e), 10000);
    assert_int_equal(twt_engine_evict(e, t0 + 59000000000LL, NULL, NULL), 0);
    assert_int_equal(twt_engine_active(e), 10000);
    uint64_t told[2] = {0, 0};
    assert_int_equal(twt_engine_evict(e, t0 + 61000000000LL, count_evicted, told), 10000);
    assert_int_equal(told[0], 10000); /* each evicted vehicle told once: its ids 100000 + 7 k */
    assert_int_equal(told[1], 10000ull * 100000 + 7ull * 9999 * 10000 / 2);
    assert_int_equal(twt_engine_active(e), 0);
    if (round == 0)
      cap = twt_engine_capacity(e);
    assert_int_equal(twt_engine_capacity(e), cap);
  }
  assert_true(cap >= 10000 && cap <= 32768);
  twt_counters c;
  twt_engine_counters(e, &c, NULL);
  assert_int_equal(c.evicted, 30000);
  twt_engine_destroy(e);
}

static void fleet_table_churn(void **state)
{
  fixture *f = *state;
  for (uint32_t id = 1000; id < 3000; id++) {
    tiltwin_ChassisState s = level_state(f, id, 1);
    assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
  }
  for (uint32_t id = 1000; id < 3000; id += 2)
    twt_engine_forget(f->e, id);
  /* Kept vehicles still know their time (backwards is caught), forgotten ones start afresh. */
  for (uint32_t id = 1000; id < 3000; id++) {
    tiltwin_ChassisState s = level_state(f, id, 1);
    if (id % 2 == 0)
      assert_int_equal(twt_engine_process(f->e, &s, &f->est, NULL), 0);
    else
      assert_rejected(f, &s, TW_VAL_TIME_REPEATED);
  }
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(level_rest_is_stable),
    cmocka_unit_test(fast_roll_on_two_wheels_tips),
    cmocka_unit_test(slow_roll_back_does_not_tip),
    cmocka_unit_test(sliding_machine_tilts_only_on_grip),
    cmocka_unit_test(free_body_on_tyres_that_slide),
    cmocka_unit_test(prediction_within_its_tolerance_bound),
    cmocka_unit_test(diagonal_pair_rests_where_it_stands),
    cmocka_unit_test(lifted_wheel_axis_is_a_footprint_edge),
    cmocka_unit_test(predictions_are_rebased_while_they_hold),
    cmocka_unit_test(rejections_are_counted_and_logged_once),
    cmocka_unit_test(seq_gaps_count_as_skipped),
    cmocka_unit_test(fleet_table_churn),
    cmocka_unit_test(rejected_seq_is_not_skipped),
    cmocka_unit_test(future_sample_does_not_lock_out),
    cmocka_unit_test(clock_ahead_and_restart),
    cmocka_unit_test(silent_vehicles_are_evicted),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
