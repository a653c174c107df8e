/* test_model_margins: static margin, (N)ESM, force angle (with inertial
 * loads and moments), dynamic energy margin, SSF and LTR against the
 * rectangle of stability-measures.md and hand-worked cases. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "tw_test.h"

#include "model_fixture.h"
#include "twm_margins.h"

#define TOL 1e-12

/* Margins of the support polygon p[0..n-1] with CoM com; both steps must succeed. */
static void margins_of(const double (*p)[3], int n, const double com[3], const twm_margin_input *in,
                       twm_margins *m)
{
  twm_support s;
  assert_int_equal(twm_support_from_polygon(p, n, com, &s), TWB_OK);
  assert_int_equal(twm_margins_compute(&s, in, m), TWB_OK);
}

static void rect_margins(const twm_margin_input *in, twm_margins *m)
{
  margins_of(RECT, 4, RECT_COM, in, m);
}

/* stability-measures.md: lateral edges 1.3 m, 45 deg, NESM 0.5385 m, 45 deg;
 * the ends: b = 2, h = 1.3. beta = theta |d| |f| with |d| = 1.3 m. */
static void test_rectangle_sanity(void **state)
{
  (void)state;
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  in.mass = 1.0;
  rect_margins(&in, &m);
  for (int i = 1; i < 4; i += 2) {
    const twm_edge_margin *e = &m.edge[i];
    assert_double_equal(e->static_margin, 1.3, TOL);
    assert_double_equal(e->tip_angle, 45 * TWB_RAD_PER_DEG, TOL);
    assert_double_equal(e->nesm, sqrt(2 * 1.3 * 1.3) - 1.3, TOL);
    assert_double_equal(e->nesm, 0.5385, 5e-5);
    assert_double_equal(e->esm, 9.81 * (sqrt(2 * 1.3 * 1.3) - 1.3), TOL);
    assert_double_equal(e->force_angle, 45 * TWB_RAD_PER_DEG, TOL);
    assert_double_equal(e->force_angle_measure, 45 * TWB_RAD_PER_DEG * 1.3 * 9.81, 1e-10);
    assert_double_equal(e->ssf, 1.0, TOL); /* t / 2h = 2.6 / 2.6 */
  }
  assert_double_equal(m.edge[0].static_margin, 2.0, TOL);
  assert_double_equal(m.edge[0].nesm, sqrt(4 + 1.69) - 1.3, TOL);
  assert_double_equal(m.edge[0].tip_angle, atan2(2.0, 1.3), TOL);
  assert_double_equal(m.static_margin, 1.3, TOL);
  assert_true(m.critical_edge == 1 || m.critical_edge == 3);
  assert_true(isnan(m.ltr));
}

/* A lateral acceleration a toward +y (turning left) tilts the support force
 * f = m (g - a) by atan(a / g) toward -y: the outer (right) edge's force
 * angle drops and the inner one's rises by exactly that. */
static void test_lateral_acceleration(void **state)
{
  (void)state;
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  in.mass = 1.0;
  in.accel[1] = 3.0;
  rect_margins(&in, &m);
  double shift = atan(3.0 / 9.81);
  assert_double_equal(m.edge[1].force_angle, 45 * TWB_RAD_PER_DEG - shift, TOL);
  assert_double_equal(m.edge[3].force_angle, 45 * TWB_RAD_PER_DEG + shift, TOL);
  assert_int_equal(m.critical_edge, 1);
  /* the energy margins see gravity only */
  assert_double_equal(m.edge[1].nesm, m.edge[3].nesm, TOL);
  /* a = g tan(45 deg): the force line passes through the outer edge */
  in.accel[1] = 9.81;
  rect_margins(&in, &m);
  assert_double_equal(m.edge[1].force_angle, 0.0, 1e-12);
  in.accel[1] = 12.0;
  rect_margins(&in, &m);
  assert_true(m.edge[1].force_angle < 0.0 && m.force_angle_measure < 0.0);
}

/* Moment term: a tipping moment about the right edge equal to the gravity
 * moment m g 1.3 turns f* onto l: force angle zero. */
static void test_moment_term(void **state)
{
  (void)state;
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  in.mass = 2.0;
  in.moment[0] = 2.0 * 9.81 * 1.3; /* about +x: tips over the right edge */
  rect_margins(&in, &m);
  assert_double_equal(m.edge[1].force_angle, 0.0, 1e-12);
  assert_true(m.edge[3].force_angle > 45 * TWB_RAD_PER_DEG);
}

/* Cross slope alpha (ground rotated about x, right side down): the right
 * edge's tip angle and force angle become 45 deg - alpha, NESM
 * rho (1 - cos(45 deg - alpha)), static margin rho sin(45 deg - alpha). */
static void test_slope(void **state)
{
  (void)state;
  double p[4][3], com[3] = {RECT_COM[0], RECT_COM[1], RECT_COM[2]}, alpha = 15 * TWB_RAD_PER_DEG;
  double rho = 1.3 * sqrt(2.0), b = 45 * TWB_RAD_PER_DEG - alpha;
  memcpy(p, RECT, sizeof p);
  rotate_x(p, 4, alpha); /* z' = sin(alpha) y + ...: the right (-y) side goes down */
  rotate_x((double(*)[3])com, 1, alpha);
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  in.mass = 1.0;
  margins_of(CP3(p), 4, com, &in, &m);
  assert_true(p[1][2] < 0.0); /* the right side is downhill */
  assert_double_equal(m.edge[1].tip_angle, b, 1e-12);
  assert_double_equal(m.edge[1].force_angle, b, 1e-12);
  assert_double_equal(m.edge[1].nesm, rho * (1 - cos(b)), 1e-12);
  assert_double_equal(m.edge[1].static_margin, rho * sin(b), 1e-12);
  assert_double_equal(m.edge[3].tip_angle, 45 * TWB_RAD_PER_DEG + alpha, 1e-12);
  assert_int_equal(m.critical_edge, 1);
}

/* Lifted front-right wheel: triangle FL, RR, RL with the CoM 0.5 m left of
 * the FL-RR diagonal line y = 0.65 x. Distance to that line:
 * |0.65 x0 - y0| / sqrt(1 + 0.65^2) for the CoM at (0, 0.5). */
static void test_lifted_wheel(void **state)
{
  (void)state;
  const double p[3][3] = {{2, 1.3, 0}, {-2, -1.3, 0}, {-2, 1.3, 0}};
  const double com[3] = {0.0, 0.5, 1.0};
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  in.mass = 10.0;
  margins_of(p, 3, com, &in, &m);
  double d = 0.5 / sqrt(1 + 0.65 * 0.65);
  assert_double_equal(m.edge[0].static_margin, d, 1e-12);
  assert_double_equal(m.edge[0].tip_angle, atan2(d, 1.0), 1e-12);
  assert_double_equal(m.edge[0].nesm, hypot(d, 1.0) - 1.0, 1e-12);
  assert_double_equal(m.edge[0].esm, 10 * 9.81 * (hypot(d, 1.0) - 1.0), 1e-9);
  assert_int_equal(m.critical_edge, 0);
  assert_double_equal(m.static_margin, d, 1e-12);
}

/* The tilt axis rule: the loaded pair's footprint edge on two wheels, else
 * the edge of least dynamic energy margin (the left one, with the CoM moved
 * left), also for a diagonal pair, which is no edge of the footprint. */
static void test_tip_axis(void **state)
{
  (void)state;
  const double com[3] = {0.0, 0.5, 1.3};
  const int all[4] = {1, 1, 1, 1}, front[4] = {1, 1, 0, 0}, right[4] = {0, 1, 1, 0};
  const int diagonal[4] = {1, 0, 1, 0}, three[4] = {1, 1, 1, 0};
  twm_margin_input in = twm_margin_input_default();
  twm_support s;
  twm_margins m;
  int on_pair = -1;
  in.mass = 1.0;
  assert_int_equal(twm_support_from_polygon(RECT, 4, com, &s), TWB_OK);
  assert_int_equal(twm_margins_compute(&s, &in, &m), TWB_OK);
  assert_int_equal(twm_margins_tip_edge(&s, &m), 3);
  assert_int_equal(twm_margins_tip_axis(&s, &m, all, &on_pair), 3);
  assert_int_equal(on_pair, 0);
  assert_int_equal(twm_margins_tip_axis(&s, &m, front, &on_pair), 0);
  assert_int_equal(on_pair, 1);
  assert_int_equal(twm_margins_tip_axis(&s, &m, right, &on_pair), 1);
  assert_int_equal(on_pair, 1);
  assert_int_equal(twm_margins_tip_axis(&s, &m, diagonal, &on_pair), 3);
  assert_int_equal(on_pair, 0);
  assert_int_equal(twm_margins_tip_axis(&s, &m, three, NULL), 3);
}

/* CoM outside the polygon: negative static, energy and force-angle margins. */
static void test_outside_is_negative(void **state)
{
  (void)state;
  const double com[3] = {0.0, -1.8, 1.0};
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  in.mass = 1.0;
  margins_of(RECT, 4, com, &in, &m);
  assert_double_equal(m.edge[1].static_margin, -0.5, TOL);
  assert_true(m.edge[1].nesm < 0 && m.edge[1].force_angle < 0 && m.edge[1].tip_angle < 0);
  assert_double_equal(m.edge[1].tip_angle, -atan2(0.5, 1.0), TOL);
}

/* Rotating about the right edge at w (rad/s): L = I_a w, dynamic margin
 * ESM - I_a w^2 / 2 with I_a = I_xx + m (1.3^2 + 1.3^2). Rotating away
 * from the edge does not lower that edge's margin. */
static void test_dynamic_energy_margin(void **state)
{
  (void)state;
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  double w = 0.8;
  in.mass = 3.0;
  in.inertia[0][0] = 2.0;
  in.inertia[1][1] = 5.0;
  in.inertia[2][2] = 6.0;
  in.omega[0] = w; /* about +x: tipping over the right edge */
  in.vel[1] = -w * 1.3; /* v = w x (x_c - p), p = (0, -1.3, 0) */
  in.vel[2] = w * 1.3;
  rect_margins(&in, &m);
  double Ia = 2.0 + 3.0 * 2 * 1.3 * 1.3;
  assert_double_equal(m.edge[1].axis_inertia, Ia, 1e-12);
  assert_double_equal(m.edge[1].axis_momentum, Ia * w, 1e-12);
  assert_double_equal(m.edge[1].dyn_energy, m.edge[1].esm - 0.5 * Ia * w * w, 1e-12);
  assert_double_equal(m.edge[3].dyn_energy, m.edge[3].esm, 1e-12);
  assert_true(m.edge[3].axis_momentum < 0.0);
}

/* A machine sliding sideways at 1 m/s toward the right edge (r = (0, 1.3,
 * 1.3) from it): on tyres that grip, the landing trips it, L = m r_z v = 3.9;
 * on tyres that make no lateral force (edge_slides) it slides on, L = 0 and
 * the margin is the ESM. A fall onto the edge (v_z) and a rotation about it
 * are tilting momentum either way, with a slide added or not. */
static void test_dynamic_energy_slide(void **state)
{
  (void)state;
  twm_margin_input in = twm_margin_input_default();
  twm_margins grip, slide;
  double w = 0.8, Ia = 2.0 + 3.0 * 2 * 1.3 * 1.3;
  in.mass = 3.0;
  in.inertia[0][0] = 2.0;
  in.inertia[1][1] = 5.0;
  in.inertia[2][2] = 6.0;
  in.vel[1] = -1.0;
  rect_margins(&in, &grip);
  in.edge_slides = 1;
  rect_margins(&in, &slide);
  assert_double_equal(grip.edge[1].axis_momentum, 3.0 * 1.3, TOL);
  assert_double_equal(grip.edge[1].dyn_energy, grip.edge[1].esm - 3.9 * 3.9 / (2.0 * Ia), 1e-9);
  assert_double_equal(slide.edge[1].axis_momentum, 0.0, TOL);
  assert_double_equal(slide.edge[1].dyn_energy, slide.edge[1].esm, TOL);
  in.vel[1] = 0.0;
  in.vel[2] = -1.0; /* falling: the edge's landing stops it whatever the tyres */
  rect_margins(&in, &slide);
  assert_double_equal(slide.edge[1].axis_momentum, -3.0 * 1.3, TOL);
  in.omega[0] = w; /* rotating about the right edge, sliding at 1 m/s besides */
  in.vel[1] = -w * 1.3 - 1.0;
  in.vel[2] = w * 1.3;
  rect_margins(&in, &slide);
  assert_double_equal(slide.edge[1].axis_momentum, Ia * w, 1e-12);
  in.edge_slides = 0;
  rect_margins(&in, &grip);
  assert_double_equal(grip.edge[1].axis_momentum, Ia * w + 3.0 * 1.3, 1e-12);
}

/* Where the ground holds a yawing edge: the rectangle spinning about its
 * CoM at 0.5 rad/s, its right edge's front end (vertex 1) sliding inward at
 * 1 m/s, its rear end (vertex 2) outward. Tyres that slide, the front end
 * loaded: relative to it the CoM moves outward, L = m r_z 1 = +3.9; the rear
 * end loaded: -3.9; both: their centre of pressure (here the middle, which
 * does not slide: L = 0); neither loaded: the lower end (the rectangle
 * pitched nose down: the front). Tyres that grip: L = 0 (no rotation about
 * the edge, the CoM at rest). */
static void test_dynamic_energy_slide_yaw(void **state)
{
  (void)state;
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  double p[4][3];
  in.mass = 3.0;
  in.inertia[0][0] = 2.0;
  in.inertia[1][1] = 5.0;
  in.inertia[2][2] = 6.0;
  in.omega[2] = 0.5;
  rect_margins(&in, &m);
  assert_double_equal(m.edge[1].axis_momentum, 0.0, TOL);
  in.edge_slides = 1;
  in.has_wheel_loads = 1;
  const double loads[3][4] = {{0, 10, 0, 0}, {0, 0, 10, 0}, {0, 10, 10, 0}}, expect[3] = {3.9, -3.9, 0.0};
  for (int c = 0; c < 3; c++) {
    memcpy(in.wheel_load, loads[c], sizeof in.wheel_load);
    rect_margins(&in, &m);
    assert_double_equal(m.edge[1].axis_momentum, expect[c], 1e-12);
  }
  memset(in.wheel_load, 0, sizeof in.wheel_load);
  memcpy(p, RECT, sizeof p);
  p[0][2] = p[1][2] = -0.1; /* nose down: the front end lower */
  margins_of((const double(*)[3])p, 4, RECT_COM, &in, &m);
  assert_true(m.edge[1].axis_momentum > 3.0 && m.edge[1].axis_momentum < 4.5);
}

/* A steady lateral acceleration a_y = g toward +y (a left turn's
 * centripetal acceleration): the effective load m (g - a) points 45 deg down
 * to the right, exactly through the right edge from the CoM at (0, 0, 1.3),
 * so the right edge has no barrier left and the left one m g' (|R| - R . u)
 * = 2.6 m g; the static ESM does not see it. At a_y = g / 2 the closed form
 * m (|f_n| |R| - R . f_n) with f_n = (0, a_y, g). */
static void test_dynamic_energy_effective_gravity(void **state)
{
  (void)state;
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  double g = in.gravity, r = 1.3 * sqrt(2.0);
  in.mass = 2.0;
  in.accel[1] = g;
  rect_margins(&in, &m);
  assert_double_equal(m.edge[1].dyn_energy, 0.0, 1e-9);
  assert_double_equal(m.edge[3].dyn_energy, 2.0 * 2.6 * g, 1e-9);
  assert_double_equal(m.edge[1].esm, 2.0 * g * (r - 1.3), 1e-9);
  {
    twm_support sup;
    assert_int_equal(twm_support_from_polygon(RECT, 4, RECT_COM, &sup), TWB_OK);
    assert_int_equal(twm_margins_tip_edge(&sup, &m), 1);
  }
  in.accel[1] = 0.5 * g;
  rect_margins(&in, &m);
  double fn = sqrt(0.25 * g * g + g * g);
  assert_double_equal(m.edge[1].dyn_energy, 2.0 * (fn * r - 1.3 * (0.5 * g + g)), 1e-9);
  assert_double_equal(m.edge[3].dyn_energy, 2.0 * (fn * r - 1.3 * (g - 0.5 * g)), 1e-9);
  in.accel[1] = 1.5 * g; /* past the edge: negative, like the static margins */
  rect_margins(&in, &m);
  assert_true(m.edge[1].dyn_energy < 0.0 && m.edge[3].dyn_energy > 0.0);
}

/* twm_margins_dynamic gives twm_margins_compute's dynamic fields, bit for
 * bit, under a turning, rolling load, and the same errors; given those
 * margins as the motion, the same bits under gravity alone as computing the
 * motion again. */
static void test_dynamic_only(void **state)
{
  (void)state;
  twm_support s;
  twm_margin_input in = twm_margin_input_default();
  twm_margins full, dyn;
  in.mass = 3.0;
  in.inertia[0][0] = 2.0;
  in.inertia[1][1] = 5.0;
  in.inertia[2][2] = 6.0;
  in.accel[0] = 1.1;
  in.accel[1] = -2.3;
  in.omega[0] = 0.7;
  in.omega[2] = -0.2;
  in.vel[1] = 0.4;
  assert_int_equal(twm_support_from_polygon(RECT, 4, RECT_COM, &s), TWB_OK);
  assert_int_equal(twm_margins_compute(&s, &in, &full), TWB_OK);
  assert_int_equal(twm_margins_dynamic(&s, &in, NULL, &dyn), TWB_OK);
  assert_int_equal(dyn.n, full.n);
  for (int i = 0; i < full.n; i++) {
    assert_memory_equal(&dyn.edge[i].axis_inertia, &full.edge[i].axis_inertia, sizeof(double));
    assert_memory_equal(&dyn.edge[i].axis_momentum, &full.edge[i].axis_momentum, sizeof(double));
    assert_memory_equal(&dyn.edge[i].dyn_energy, &full.edge[i].dyn_energy, sizeof(double));
    assert_true(dyn.edge[i].force_angle == 0.0 && dyn.edge[i].nesm == 0.0);
  }
  assert_int_equal(twm_margins_tip_edge(&s, &dyn), twm_margins_tip_edge(&s, &full));
  twm_margin_input g = in;
  twm_margins reused, fresh;
  memset(g.accel, 0, sizeof g.accel);
  assert_int_equal(twm_margins_dynamic(&s, &g, &full, &reused), TWB_OK);
  assert_int_equal(twm_margins_dynamic(&s, &g, NULL, &fresh), TWB_OK);
  assert_memory_equal(&reused, &fresh, sizeof reused);
  int moved = 0;
  for (int i = 0; i < full.n; i++)
    moved |= reused.edge[i].dyn_energy != full.edge[i].dyn_energy; /* the load changed, not the motion */
  assert_true(moved);
  assert_int_equal(twm_margins_dynamic(&s, &g, &reused, &reused), TWB_EINVAL);
  full.n = 3;
  assert_int_equal(twm_margins_dynamic(&s, &g, &full, &reused), TWB_EINVAL);
  in.accel[2] = -9.81;
  in.accel[0] = in.accel[1] = 0.0; /* free fall */
  assert_int_equal(twm_margins_dynamic(&s, &in, NULL, &dyn), TWB_EPHYS);
  assert_int_equal(twm_margins_dynamic(NULL, &in, NULL, &dyn), TWB_EINVAL);
  assert_int_equal(twm_margins_dynamic(&s, &in, NULL, NULL), TWB_EINVAL);
}

/* twb_atan2_nonneg (the dynamic margin's sign) says what atan2 >= 0 says:
 * signed zeros, infinities, NaN, tiny ratios, and a sweep of both signs. */
static void test_atan2_sign(void **state)
{
  (void)state;
  const double v[] = {0.0, -0.0, 1.0, -1.0, 1e-310, -1e-310, 1e300, -1e300, INFINITY, -INFINITY, NAN,
                      3.7, -2.2e-5, 0x1p-1020, -0x1p-1060};
  const int n = (int)(sizeof v / sizeof v[0]);
  for (int i = 0; i < n; i++)
    for (int k = 0; k < n; k++)
      assert_int_equal(twb_atan2_nonneg(v[i], v[k]), atan2(v[i], v[k]) >= 0.0);
  for (int i = -50; i <= 50; i++)
    for (int k = -50; k <= 50; k++) {
      double y = 0.37 * i * (i < 0 ? -i : i), x = 1.3 * k;
      assert_int_equal(twb_atan2_nonneg(y, x), atan2(y, x) >= 0.0);
    }
}

static void test_load_transfer_ratio(void **state)
{
  (void)state;
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  in.mass = 1.0;
  in.has_wheel_loads = 1;
  const double load[4] = {1000, 3000, 2000, 4000}; /* FL FR RL RR: L 3000, R 7000 */
  memcpy(in.wheel_load, load, sizeof load);
  rect_margins(&in, &m);
  assert_double_equal(m.ltr, 0.4, TOL);
}

static void test_bad_input(void **state)
{
  (void)state;
  twm_support s;
  twm_margin_input in = twm_margin_input_default();
  twm_margins m;
  assert_int_equal(twm_support_from_polygon(RECT, 4, RECT_COM, &s), TWB_OK);
  assert_int_equal(twm_margins_compute(&s, &in, &m), TWB_EPHYS); /* mass 0 */
  in.mass = -1;
  assert_int_equal(twm_margins_compute(&s, &in, &m), TWB_EPHYS);
  in.mass = 1;
  in.accel[2] = -9.81; /* free fall: no support force */
  assert_int_equal(twm_margins_compute(&s, &in, &m), TWB_EPHYS);
  in.accel[2] = NAN;
  assert_int_equal(twm_margins_compute(&s, &in, &m), TWB_EINVAL);
  assert_int_equal(twm_margins_compute(NULL, &in, &m), TWB_EINVAL);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rectangle_sanity),     cmocka_unit_test(test_lateral_acceleration),
      cmocka_unit_test(test_moment_term),          cmocka_unit_test(test_slope),
      cmocka_unit_test(test_lifted_wheel),         cmocka_unit_test(test_outside_is_negative),
      cmocka_unit_test(test_dynamic_energy_margin), cmocka_unit_test(test_dynamic_energy_effective_gravity),
      cmocka_unit_test(test_dynamic_energy_slide),     cmocka_unit_test(test_dynamic_energy_slide_yaw),
      cmocka_unit_test(test_load_transfer_ratio),  cmocka_unit_test(test_dynamic_only),
      cmocka_unit_test(test_atan2_sign),
      cmocka_unit_test(test_bad_input),            cmocka_unit_test(test_tip_axis),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
