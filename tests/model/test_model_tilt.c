/* test_model_tilt: the one-degree-of-freedom tilt dynamics, each test once
 * on CVODE and once on the Dormand-Prince pair (TWM_TILT_RK), against the
 * fixed-step iteration where they compare: energy conservation, the
 * energy-balance peak, the tip-over root, touchdown symmetry, momentum
 * exchange with prescribed motion (and a kink at a break), tyre rebound,
 * solver reuse. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "tw_test.h"

#include "model_fixture.h"
#include "twm_predict.h"
#include "twm_tilt.h"

/* A 1000 kg block on the rectangle, tilting about the right edge (u = +x):
 * rho = 1.3 sqrt(2), alpha0 = 45 deg, J = Ixx + m rho^2. */
#define M 1000.0
#define IXX 800.0
#define G 9.81

static const double INERTIA[3][3] = {{IXX, 0, 0}, {0, 2000, 0}, {0, 0, 2400}};

static double rho(void) { return 1.3 * sqrt(2.0); }
static double J_axis(void) { return IXX + M * rho() * rho(); }

/* Largest tilt of a free tilt from rate w: 1/2 J w^2 = m g rho (cos(a0 - p) - cos a0). */
static double peak_closed_form(double w)
{
  double a0 = 45 * TWB_RAD_PER_DEG;
  return a0 - acos(cos(a0) + J_axis() * w * w / (2 * M * G * rho()));
}

typedef struct fixture {
  twm_tilt_solver *sol;
  twm_support s;
  int method; /* TWM_TILT_CVODE or TWM_TILT_RK */
} fixture;

static int setup_method(void **state, int method)
{
  fixture *f = calloc(1, sizeof *f);
  if (!f || twm_tilt_create(&f->sol) != TWB_OK ||
      twm_support_from_polygon(RECT, 4, RECT_COM, &f->s) != TWB_OK)
    return -1;
  f->method = method;
  *state = f;
  return 0;
}

static int setup_cvode(void **state) { return setup_method(state, TWM_TILT_CVODE); }
static int setup_rk(void **state) { return setup_method(state, TWM_TILT_RK); }

/* The defaults, on the fixture's method. */
static twm_tilt_config base_cfg(const fixture *f)
{
  twm_tilt_config c = twm_tilt_default_config();
  c.method = f->method;
  return c;
}

static int teardown(void **state)
{
  fixture *f = *state;
  twm_tilt_destroy(f->sol);
  free(f);
  return 0;
}

static void predict(fixture *f, int edge, double w, const twm_tilt_config *cfg, twm_prediction *p)
{
  twm_tilt_config base = base_cfg(f);
  cfg = cfg ? cfg : &base;
  assert_int_equal(twm_predict_rigid(f->sol, &f->s, edge, M, INERTIA, NULL, G, 0.0, w, 3.0, 64, cfg, p),
                   TWB_OK);
}

static void test_energy_conserved(void **state)
{
  fixture *f = *state;
  twm_prediction p;
  predict(f, 1, 20 * TWB_RAD_PER_DEG, NULL, &p); /* up and back down to touchdown */
  double E0 = p.run.sample[0].energy, scale = M * G * rho();
  for (int i = 0; i < p.run.n; i++)
    assert_double_equal(p.run.sample[i].energy, E0, 1e-7 * scale);
  assert_true(p.run.n >= 2);
}

static void test_peak_matches_energy_balance(void **state)
{
  fixture *f = *state;
  twm_prediction p;
  for (double w = 5 * TWB_RAD_PER_DEG; w < 40 * TWB_RAD_PER_DEG; w += 10 * TWB_RAD_PER_DEG) {
    predict(f, 1, w, NULL, &p);
    assert_false(p.tips_over);
    assert_double_equal(p.peak_tilt, peak_closed_form(w), 1e-7);
    /* no damping: it comes back to the ground after twice the rise time */
    assert_true(p.run.touched);
    assert_double_equal(p.run.t_touch, 2 * p.time_to_peak, 1e-6);
    assert_double_equal(p.run.phi_dot_end, -w, 1e-6);
  }
}

/* Above the critical rate w_c^2 = 2 m g rho (1 - cos a0) / J the root fires
 * exactly where the CoM is above the edge: phi = 45 deg. */
static void test_tip_root_at_axis_crossing(void **state)
{
  fixture *f = *state;
  twm_prediction p;
  double wc = sqrt(2 * M * G * rho() * (1 - cos(45 * TWB_RAD_PER_DEG)) / J_axis());
  predict(f, 1, 1.02 * wc, NULL, &p);
  assert_true(p.tips_over);
  assert_double_equal(p.run.phi_end, 45 * TWB_RAD_PER_DEG, 1e-9);
  assert_double_equal(p.run.t_end, p.time_to_tip, 0.0);
  /* energy at the crossing: 1/2 J w^2 = 1/2 J (1.02 wc)^2 - m g rho (1 - cos a0) */
  double w2 = (1.02 * 1.02 - 1.0) * wc * wc;
  assert_double_equal(p.run.phi_dot_end, sqrt(w2), 1e-6);
  predict(f, 1, 0.98 * wc, NULL, &p);
  assert_false(p.tips_over);
  assert_true(isnan(p.time_to_tip));
}

/* The rectangle is mirror-symmetric about y = 0: right and left edges give
 * the same prediction, also with a mirrored lateral acceleration. */
static void test_mirror_symmetry(void **state)
{
  fixture *f = *state;
  twm_prediction r, l;
  const double ar[3] = {0, 2.0, 0}, al[3] = {0, -2.0, 0};
  twm_tilt_config c = base_cfg(f);
  assert_int_equal(twm_predict_rigid(f->sol, &f->s, 1, M, INERTIA, ar, G, 0.0, 0.3, 3.0, 64, &c, &r), 0);
  assert_int_equal(twm_predict_rigid(f->sol, &f->s, 3, M, INERTIA, al, G, 0.0, 0.3, 3.0, 64, &c, &l), 0);
  assert_double_equal(r.peak_tilt, l.peak_tilt, 1e-12);
  assert_double_equal(r.time_to_peak, l.time_to_peak, 1e-12);
  assert_int_equal(r.run.n, l.run.n);
  for (int i = 0; i < r.run.n; i++)
    assert_double_equal(r.run.sample[i].phi, l.run.sample[i].phi, 1e-12);
  /* and the outer-edge acceleration tilts further than none */
  twm_prediction n;
  predict(f, 1, 0.3, NULL, &n);
  assert_true(r.peak_tilt > n.peak_tilt);
}

/* The method and a fine fixed step (1e-4 s) agree; the paper's 0.1 s step
 * is first order: its error shrinks about tenfold per tenfold smaller step. */
static void test_cvode_vs_fixed_step(void **state)
{
  fixture *f = *state;
  twm_prediction c, x;
  twm_tilt_config cfg = base_cfg(f);
  predict(f, 1, 25 * TWB_RAD_PER_DEG, NULL, &c);
  cfg.method = TWM_TILT_FIXED;
  cfg.dt_fixed = 1e-4;
  predict(f, 1, 25 * TWB_RAD_PER_DEG, &cfg, &x);
  /* semi-implicit Euler lags by about dt w / 2 in phi: allow dt w */
  assert_double_equal(x.peak_tilt, c.peak_tilt, cfg.dt_fixed * 25 * TWB_RAD_PER_DEG);
  assert_double_equal(x.run.t_touch, c.run.t_touch, 1e-3);
  for (int i = 0; i < x.run.n && i < c.run.n; i++)
    assert_double_equal(x.run.sample[i].phi, c.run.sample[i].phi, 1e-4);
  double err[2];
  for (int k = 0; k < 2; k++) {
    cfg.dt_fixed = k == 0 ? 0.01 : 0.001;
    predict(f, 1, 25 * TWB_RAD_PER_DEG, &cfg, &x);
    err[k] = fabs(x.run.t_touch - c.run.t_touch);
  }
  assert_true(err[1] < 0.3 * err[0]);
}

/* Same state, same solver, twice: a reused solver gives identical results. */
static void test_solver_reuse(void **state)
{
  fixture *f = *state;
  twm_prediction a, b, other;
  predict(f, 1, 0.2, NULL, &a);
  predict(f, 0, 0.5, NULL, &other);
  predict(f, 1, 0.2, NULL, &b);
  assert_memory_equal(&a.run.sample, &b.run.sample, sizeof a.run.sample);
  assert_double_equal(a.peak_tilt, b.peak_tilt, 0.0);
}

/* An elastic tyre (no damping): the tilt rebounds to the same peak; with
 * damping the second peak is lower. */
static void test_tyre_rebound(void **state)
{
  fixture *f = *state;
  twm_tilt_config cfg = base_cfg(f);
  twm_prediction p;
  cfg.tyre_k = 5e6; /* N m/rad: a soft tyre (two 1.9e6 N/m tyres at 2.6 m give 2.6e7) so the
                       rebound spans several samples */
  predict(f, 1, 0.3, &cfg, &p);
  assert_true(p.run.touched);
  assert_double_equal(p.run.t_end, 3.0, 1e-12);
  double second = -INFINITY;
  for (int i = 0; i < p.run.n; i++)
    if (p.run.sample[i].t > p.run.t_touch + 0.05)
      second = fmax(second, p.run.sample[i].phi);
  assert_double_equal(p.peak_tilt, peak_closed_form(0.3), 1e-7);
  assert_true(second > 0.9 * p.peak_tilt && second <= p.peak_tilt + 1e-7);
  double E0 = p.run.sample[0].energy;
  for (int i = 0; i < p.run.n; i++)
    if (p.run.sample[i].phi >= 0.0)
      assert_double_equal(p.run.sample[i].energy, E0, 1e-6 * M * G * rho());
  cfg.tyre_c = 2e5;
  twm_prediction d;
  predict(f, 1, 0.3, &cfg, &d);
  double E_end = d.run.sample[d.run.n - 1].energy;
  assert_true(E_end < E0 - 1e-3 * M * G * rho());
}

/* Prescribed motion only, gravity along the axis (no gravity torque):
 * p_phi = J phi_dot + B(t) is conserved, so with B = beta t,
 * phi(t) = w0 t - beta t^2 / (2 J). */
typedef struct ramp {
  double J, beta;
} ramp;

static int ramp_coeffs(double t, void *user, twm_tilt_coeffs *k)
{
  const ramp *r = user;
  memset(k, 0, sizeof *k);
  k->J = r->J;
  k->B = r->beta * t;
  k->mass = 100.0;
  k->r_c[1] = 1.0;
  k->r_c[2] = 1.0;
  return TWB_OK;
}

/* The fixture's method with gravity along the axis x (no gravity torque,
 * no tip-over) and coefficients fn(user). */
static twm_tilt_config exchange_cfg(const fixture *f, twm_tilt_coeffs_fn fn, void *user)
{
  twm_tilt_config cfg = base_cfg(f);
  cfg.axis[0] = 1.0;
  cfg.gravity[0] = -9.81;
  cfg.coeffs = fn;
  cfg.user = user;
  cfg.stop_at_tip = 0;
  return cfg;
}

static void test_momentum_exchange(void **state)
{
  fixture *f = *state;
  ramp r = {50.0, 20.0};
  twm_tilt_config cfg = exchange_cfg(f, ramp_coeffs, &r);
  twm_tilt_result res;
  double w0 = 1.0;
  assert_int_equal(twm_tilt_run(f->sol, &cfg, 0.0, w0, 2.0, 21, &res), TWB_OK);
  /* rises until t = w0 J / beta = 2.5 s: no touchdown within 2 s */
  assert_int_equal(res.n, 21);
  for (int i = 0; i < res.n; i++) {
    double t = res.sample[i].t;
    assert_double_equal(res.sample[i].phi, w0 * t - r.beta * t * t / (2 * r.J), 1e-7);
    assert_double_equal(res.sample[i].phi_dot, w0 - r.beta * t / r.J, 1e-7);
  }
  cfg.method = TWM_TILT_FIXED;
  cfg.dt_fixed = 0.1;
  assert_int_equal(twm_tilt_run(f->sol, &cfg, 0.0, w0, 2.0, 21, &res), TWB_OK);
  assert_double_equal(res.sample[20].phi_dot, w0 - r.beta * 2.0 / r.J, 1e-12);
}

/* The same exchange with the joints starting at t1 = 0.55 s (between
 * samples and steps), declared as a break: B = beta max(0, t - t1), so
 * phi = w0 t - beta (t - t1)^2 / (2 J) after t1, to the tolerance (without
 * the break either method steps over the kink and misses this). */
typedef struct late_ramp {
  ramp r;
  double t1;
} late_ramp;

static int late_ramp_coeffs(double t, void *user, twm_tilt_coeffs *k)
{
  const late_ramp *lr = user;
  int rc = ramp_coeffs(t, (void *)&lr->r, k);
  k->B = lr->r.beta * fmax(0.0, t - lr->t1);
  return rc;
}

static void test_kink_at_a_break(void **state)
{
  fixture *f = *state;
  late_ramp lr = {{50.0, 20.0}, 0.55};
  twm_tilt_config cfg = exchange_cfg(f, late_ramp_coeffs, &lr);
  twm_tilt_result res;
  cfg.n_breaks = 1;
  cfg.breaks[0] = lr.t1;
  double w0 = 1.0;
  assert_int_equal(twm_tilt_run(f->sol, &cfg, 0.0, w0, 2.0, 21, &res), TWB_OK);
  assert_int_equal(res.n, 21);
  for (int i = 0; i < res.n; i++) {
    double t = res.sample[i].t, d = fmax(0.0, t - lr.t1);
    assert_double_equal(res.sample[i].phi, w0 * t - lr.r.beta * d * d / (2 * lr.r.J), 1e-8);
    assert_double_equal(res.sample[i].phi_dot, w0 - lr.r.beta * d / lr.r.J, 1e-8);
  }
  assert_double_equal(res.t_end, 2.0, 0.0);
}

/* The block split into two halves (same total mass, CoM and inertia about
 * the CoM) predicts exactly what the single rigid body does. */
static void test_bodies_equal_rigid(void **state)
{
  fixture *f = *state;
  twm_bodyset b;
  twm_prediction pb, pr;
  memset(&b, 0, sizeof b);
  b.n = 2;
  for (int k = 0; k < 2; k++) {
    double dx = k == 0 ? 0.5 : -0.5; /* halves at +-0.5 m along x */
    b.body[k].mass = M / 2;
    b.body[k].com[0] = dx;
    b.body[k].com[2] = 1.3;
    b.body[k].inertia[0][0] = IXX / 2;
    b.body[k].inertia[1][1] = (2000 - M * 0.25) / 2; /* parallel axes: 2 (m/2) 0.5^2 */
    b.body[k].inertia[2][2] = (2400 - M * 0.25) / 2;
  }
  const double p[3] = {2.0, -1.3, 0.0}, u[3] = {1, 0, 0}, g[3] = {0, 0, -G};
  twm_tilt_config c = base_cfg(f);
  assert_int_equal(twm_predict_bodies(f->sol, &b, p, u, g, 0.0, 0.3, 3.0, 64, &c, &pb), TWB_OK);
  predict(f, 1, 0.3, NULL, &pr);
  assert_double_equal(pb.peak_tilt, pr.peak_tilt, 1e-12);
  assert_double_equal(pb.run.t_touch, pr.run.t_touch, 1e-12);
  assert_int_equal(twm_predict_bodies(f->sol, &b, p, u, g, 0.0, 0.3, 3.0, 1, NULL, &pb), TWB_EINVAL);
}

static void test_coeffs_from_bodies(void **state)
{
  (void)state;
  twm_bodyset b;
  memset(&b, 0, sizeof b);
  b.n = 2;
  b.body[0] = (twm_body_state){2.0, {0, 1, 1}, {{1, 0, 0}, {0, 2, 0}, {0, 0, 3}}, {0, 0, 1}, {0.5, 0, 0}};
  b.body[1] = (twm_body_state){1.0, {3, 0, -2}, {{4, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 1, 0}, {0, 0, 0}};
  const double p[3] = {0, 0, 0}, u[3] = {1, 0, 0};
  twm_tilt_coeffs k;
  twm_tilt_coeffs_from_bodies(&b, p, u, &k);
  /* J = (1 + 2 * 2) + (4 + 1 * 4); B = (0.5 + 2 * (1*1 - 1*0)) + (0 + 1 * (0*0 - (-2)*1)) */
  assert_double_equal(k.J, 13.0, 1e-12);
  assert_double_equal(k.B, 2.5 + 2.0, 1e-12);
  assert_double_equal(k.mass, 3.0, 0.0);
  assert_double_equal(k.r_c[0], 1.0, 1e-12);
  assert_double_equal(k.r_c[2], 0.0, 1e-12);
}

static void test_bad_arguments(void **state)
{
  fixture *f = *state;
  twm_tilt_config cfg = base_cfg(f);
  twm_tilt_result res;
  ramp r = {0.0, 0.0};
  cfg.axis[0] = 1.0;
  cfg.gravity[2] = -9.81;
  cfg.coeffs = ramp_coeffs;
  cfg.user = &r;
  assert_int_equal(twm_tilt_run(f->sol, &cfg, 0.0, 1.0, 2.0, 21, &res), TWB_EPHYS); /* J = 0 */
  r.J = 1.0;
  assert_int_equal(twm_tilt_run(f->sol, &cfg, 0.0, 1.0, 2.0, 1, &res), TWB_EINVAL);
  assert_int_equal(twm_tilt_run(f->sol, &cfg, 0.0, 1.0, 2.0, 65, &res), TWB_EINVAL);
  assert_int_equal(twm_tilt_run(f->sol, &cfg, 0.0, 1.0, -1.0, 21, &res), TWB_EINVAL);
  assert_int_equal(twm_tilt_run(f->sol, &cfg, NAN, 1.0, 1.0, 21, &res), TWB_EINVAL);
  cfg.axis[0] = 2.0;
  assert_int_equal(twm_tilt_run(f->sol, &cfg, 0.0, 1.0, 1.0, 21, &res), TWB_EINVAL);
  twm_prediction p;
  assert_int_equal(twm_predict_rigid(f->sol, &f->s, 4, M, INERTIA, NULL, G, 0, 0.1, 1, 8, NULL, &p),
                   TWB_EINVAL);
  assert_int_equal(twm_predict_rigid(f->sol, &f->s, 1, 0.0, INERTIA, NULL, G, 0, 0.1, 1, 8, NULL, &p),
                   TWB_EPHYS);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_energy_conserved),
      cmocka_unit_test(test_peak_matches_energy_balance),
      cmocka_unit_test(test_tip_root_at_axis_crossing),
      cmocka_unit_test(test_mirror_symmetry),
      cmocka_unit_test(test_cvode_vs_fixed_step),
      cmocka_unit_test(test_solver_reuse),
      cmocka_unit_test(test_tyre_rebound),
      cmocka_unit_test(test_momentum_exchange),
      cmocka_unit_test(test_kink_at_a_break),
      cmocka_unit_test(test_bodies_equal_rigid),
      cmocka_unit_test(test_coeffs_from_bodies),
      cmocka_unit_test(test_bad_arguments),
  };
  int failed = cmocka_run_group_tests_name("cvode", tests, setup_cvode, teardown);
  return failed + cmocka_run_group_tests_name("rk", tests, setup_rk, teardown);
}
