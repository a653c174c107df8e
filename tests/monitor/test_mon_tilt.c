/* Unit tests of the monitor's building blocks outside its core: twmon_tilt (measured tilt and
 * rate about an axis; contract: right-handed about axis_dir, heading-free frame Gl; world-to-level
 * frame change, line geometry, in closed form), twmon_hyst (hold times, retry) and twmon_opts. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "mon_test.h"
#include "twmon_hyst.h"
#include "twmon_opts.h"
#include "twmon_tilt.h"

#define TOL 1e-12
#define MS 1000000LL

/* Quaternion (w, x, y, z) of a rotation by angle about the unit axis (ax, ay, az). */
static void axis_angle(double ax, double ay, double az, double angle, double q[4])
{
  q[0] = cos(angle / 2);
  q[1] = ax * sin(angle / 2);
  q[2] = ay * sin(angle / 2);
  q[3] = az * sin(angle / 2);
}

/* q = a * b (apply b first). */
static void qmul(const double a[4], const double b[4], double q[4])
{
  q[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  q[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  q[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  q[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

static double tilt_of(const double q[4], const double a[3])
{
  double t = 99.0;
  assert_int_equal(twmon_measured_tilt(q, a, &t), 0);
  return t;
}

static void level_is_zero(void **state)
{
  (void)state;
  const double id[4] = {1, 0, 0, 0};
  const double axes[][3] = {{1, 0, 0}, {0, -1, 0}, {0.6, 0.8, 0}, {-0.6, 0.8, 0}};
  for (size_t i = 0; i < 4; i++)
    assert_double_equal(tilt_of(id, axes[i]), 0.0, TOL);
}

/* The right edge's tip axis is +x (tipping right turns the top toward -y). */
static void roll_about_edge_is_tilt(void **state)
{
  (void)state;
  const double a[3] = {1, 0, 0};
  double q[4];
  for (double th = -1.2; th <= 1.2; th += 0.3) {
    axis_angle(1, 0, 0, th, q);
    assert_double_equal(tilt_of(q, a), th, TOL);
  }
  /* the front edge: tipping forward (top toward +x) is right-handed about +y */
  const double front[3] = {0, 1, 0};
  axis_angle(0, 1, 0, 0.4, q);
  assert_double_equal(tilt_of(q, front), 0.4, TOL);
  const double left[3] = {-1, 0, 0}; /* and the same roll seen from the left edge */
  axis_angle(1, 0, 0, 0.3, q);
  assert_double_equal(tilt_of(q, left), -0.3, TOL);
}

/* Gl is heading-free: a yaw changes nothing, before or after a roll. */
static void yaw_does_not_tilt(void **state)
{
  (void)state;
  const double a[3] = {0.6, -0.8, 0}, ex[3] = {1, 0, 0};
  double q[4], yaw[4], roll[4];
  for (double psi = -3.0; psi <= 3.0; psi += 0.5) {
    axis_angle(0, 0, 1, psi, q);
    assert_double_equal(tilt_of(q, a), 0.0, TOL);
    axis_angle(1, 0, 0, 0.25, roll);
    axis_angle(0, 0, 1, psi, yaw);
    qmul(yaw, roll, q);
    assert_double_equal(tilt_of(q, ex), 0.25, TOL);
  }
}

/* Axis at 45 deg in the horizontal plane, roll by th about x: tan(phi) = tan(th) / sqrt(2). */
static void oblique_axis_closed_form(void **state)
{
  (void)state;
  const double c = sqrt(0.5);
  const double a[3] = {c, c, 0};
  double q[4];
  for (double th = -0.9; th <= 0.9; th += 0.15) {
    axis_angle(1, 0, 0, th, q);
    assert_double_equal(tilt_of(q, a), atan(tan(th) * c), TOL);
  }
  /* roll about an axis normal to the edge leaves the edge tilt at zero */
  const double ey[3] = {0, 1, 0};
  axis_angle(1, 0, 0, 0.5, q);
  assert_double_equal(tilt_of(q, ey), 0.0, TOL);
}

static void unnormalised_quaternion(void **state)
{
  (void)state;
  const double a[3] = {2, 0, 0}; /* not unit either */
  double q[4];
  axis_angle(1, 0, 0, 0.3, q);
  for (int i = 0; i < 4; i++)
    q[i] *= 3.0;
  assert_double_equal(tilt_of(q, a), 0.3, TOL);
}

static void rate_projection(void **state)
{
  (void)state;
  const double id[4] = {1, 0, 0, 0}, a[3] = {1, 0, 0}, g[3] = {0.2, 0.05, -0.3};
  double r = 0, q[4];
  assert_int_equal(twmon_measured_tilt_rate(id, g, a, &r), 0);
  assert_double_equal(r, 0.2, TOL);
  /* yawed 90 deg: in Gl the body x axis is still x */
  const double gx[3] = {0.2, 0, 0};
  axis_angle(0, 0, 1, M_PI / 2, q);
  assert_int_equal(twmon_measured_tilt_rate(q, gx, a, &r), 0);
  assert_double_equal(r, 0.2, TOL);
}

/* World vectors into Gl: the heading drops out, vertical stays vertical. */
static void world_to_level(void **state)
{
  (void)state;
  const double psi = 0.7, th = 0.2;
  double q[4], yaw[4], roll[4], out[3];
  axis_angle(0, 0, 1, psi, yaw);
  axis_angle(1, 0, 0, th, roll);
  qmul(yaw, roll, q);
  const double heading[3] = {cos(psi), sin(psi), 0}, up[3] = {0, 0, 1};
  assert_int_equal(twmon_world_to_level(q, heading, out), 0);
  assert_double_equal(out[0], 1.0, TOL);
  assert_double_equal(out[1], 0.0, TOL);
  assert_double_equal(out[2], 0.0, TOL);
  assert_int_equal(twmon_world_to_level(q, up, out), 0);
  assert_double_equal(out[2], 1.0, TOL);
  const double zero[4] = {0, 0, 0, 0};
  assert_int_equal(twmon_world_to_level(zero, up, out), TWB_EINVAL);
}

static void degenerate_input(void **state)
{
  (void)state;
  const double id[4] = {1, 0, 0, 0}, zero[3] = {0, 0, 0}, a[3] = {1, 0, 0};
  const double nanq[4] = {NAN, 0, 0, 0}, g[3] = {0, NAN, 0};
  double t = 7.0;
  assert_int_equal(twmon_measured_tilt(id, zero, &t), TWB_EINVAL);
  assert_int_equal(twmon_measured_tilt(nanq, a, &t), TWB_EINVAL);
  assert_int_equal(twmon_measured_tilt_rate(id, g, a, &t), TWB_EINVAL);
  assert_double_equal(t, 7.0, 0.0);
  assert_double_equal(twmon_angle_between(zero, a), -1.0, 0.0);
}

static void line_geometry(void **state)
{
  (void)state;
  const double o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 2, 0}, nx[3] = {-3, 0, 0};
  const double p[3] = {5, 1, 2}, q[3] = {0, 3, 4};
  assert_double_equal(twmon_angle_between(x, y), M_PI / 2, TOL);
  assert_double_equal(twmon_angle_between(x, x), 0.0, TOL);
  assert_double_equal(twmon_angle_between(x, nx), M_PI, TOL);
  assert_double_equal(twmon_line_distance(o, x, p, y), 2.0, TOL); /* skew: the z gap */
  assert_double_equal(twmon_line_distance(o, x, q, nx), 5.0, TOL); /* parallel */
  assert_double_equal(twmon_line_distance(o, x, o, y), 0.0, TOL);  /* crossing */
}

/* ------------------------------------------------------------ hysteresis */

/* Four contacts of a 2.2 m by 3 m stance on a plane rolled by th about x (in
 * Gl), lifted by dz: the loaded ones give that plane's normal whatever the
 * offset; its tilt about +x is th, about -x is -th, about y 0; fewer than
 * three loaded, or a plane steeper than 45 deg, shows no ground. */
static void ground_plane(void **state)
{
  (void)state;
  const double xs[4] = {1.5, 1.5, -1.5, -1.5}, ys[4] = {1.1, -1.1, 1.1, -1.1};
  const double ex[3] = {1, 0, 0}, mx[3] = {-1, 0, 0}, ey[3] = {0, 1, 0};
  for (double th = -0.6; th <= 0.6; th += 0.2) {
    tiltwin_TwinEstimate e;
    memset(&e, 0, sizeof e);
    for (int k = 0; k < 4; k++) {
      e.contact[k][0] = xs[k];
      e.contact[k][1] = ys[k] * cos(th);
      e.contact[k][2] = ys[k] * sin(th) - 0.3;
      e.in_contact[k] = true;
    }
    for (int lifted = -1; lifted < 4; lifted++) {
      double n[3] = {9, 9, 9};
      if (lifted >= 0)
        e.in_contact[lifted] = false;
      assert_int_equal(twmon_ground_normal(&e, n), 1);
      assert_double_equal(n[0], 0.0, TOL);
      assert_double_equal(n[1], -sin(th), TOL);
      assert_double_equal(n[2], cos(th), TOL);
      assert_double_equal(twmon_plane_tilt(n, ex), th, TOL);
      assert_double_equal(twmon_plane_tilt(n, mx), -th, TOL);
      assert_double_equal(twmon_plane_tilt(n, ey), 0.0, TOL);
      if (lifted >= 0)
        e.in_contact[lifted] = true;
    }
    double n[3] = {9, 9, 9};
    e.in_contact[0] = e.in_contact[3] = false;
    assert_int_equal(twmon_ground_normal(&e, n), 0);
    assert_double_equal(n[0], 9.0, 0.0);
  }
  tiltwin_TwinEstimate e;
  memset(&e, 0, sizeof e);
  for (int k = 0; k < 4; k++) { /* rolled by 50 deg */
    e.contact[k][0] = xs[k];
    e.contact[k][1] = ys[k] * cos(0.87);
    e.contact[k][2] = ys[k] * sin(0.87);
    e.in_contact[k] = true;
  }
  double n[3];
  assert_int_equal(twmon_ground_normal(&e, n), 0);
}

static void hyst_hold_and_retry(void **state)
{
  (void)state;
  twmon_hyst h = {0};
  twmon_hyst_cfg c = {100 * MS, 300 * MS};
  for (int64_t t = 0; t < 100 * MS; t += 10 * MS)
    assert_int_equal(twmon_hyst_step(&h, &c, true, false, t), TWMON_HYST_NONE);
  assert_int_equal(twmon_hyst_step(&h, &c, true, false, 100 * MS), TWMON_HYST_RAISE);
  /* not recorded: due again on the next sample */
  assert_int_equal(twmon_hyst_step(&h, &c, true, false, 110 * MS), TWMON_HYST_RAISE);
  twmon_hyst_set(&h, true);
  assert_int_equal(twmon_hyst_step(&h, &c, false, true, 120 * MS), TWMON_HYST_NONE);
  assert_int_equal(twmon_hyst_step(&h, &c, false, false, 130 * MS), TWMON_HYST_NONE); /* resets the timer */
  assert_int_equal(twmon_hyst_step(&h, &c, false, true, 140 * MS), TWMON_HYST_NONE);
  assert_int_equal(twmon_hyst_step(&h, &c, false, true, 439 * MS), TWMON_HYST_NONE);
  assert_int_equal(twmon_hyst_step(&h, &c, false, true, 440 * MS), TWMON_HYST_CLEAR);
}

/* ------------------------------------------------------------ options */

static void options(void **state)
{
  (void)state;
  twmon_opts o;
  char err[256];
  char *good[] = {"m", "--monitor-id", "9", "--log", "x.jsonl", "--div-angle", "0.05", "--json", "--domain", "3"};
  assert_int_equal(twmon_opts_parse(&o, 10, good, err, sizeof err), 0);
  assert_int_equal(o.cfg.monitor_id, 9);
  assert_string_equal(o.log, "x.jsonl");
  assert_double_equal(o.cfg.div_angle, 0.05, 0.0);
  assert_true(o.json);
  assert_int_equal(o.dds.domain_id, 3);
  char *bad1[] = {"m", "--fa-warn", "abc"};
  assert_int_equal(twmon_opts_parse(&o, 3, bad1, err, sizeof err), TWB_EINVAL);
  assert_non_null(strstr(err, "--fa-warn"));
  char *bad2[] = {"m", "--dem-clear", "10"};
  assert_int_equal(twmon_opts_parse(&o, 3, bad2, err, sizeof err), TWB_EINVAL);
  assert_non_null(strstr(err, "--dem-clear"));
  char *bad3[] = {"m", "--monitor-id", "-1"};
  assert_int_equal(twmon_opts_parse(&o, 3, bad3, err, sizeof err), TWB_EINVAL);
  char *bad4[] = {"m", "--bogus"};
  assert_int_equal(twmon_opts_parse(&o, 2, bad4, err, sizeof err), TWB_EINVAL);
  char *bad5[] = {"m", "--div-time"};
  assert_int_equal(twmon_opts_parse(&o, 2, bad5, err, sizeof err), TWB_EINVAL);
  char *bad6[] = {"m", "--div-angle", "nan"};
  assert_int_equal(twmon_opts_parse(&o, 3, bad6, err, sizeof err), TWB_EINVAL);
  char *evict[] = {"m", "--evict-after", "5"};
  assert_int_equal(twmon_opts_parse(&o, 3, evict, err, sizeof err), 0);
  assert_double_equal(o.cfg.evict_after, 5.0, 0.0);
  char *bad7[] = {"m", "--stale-twin", "10", "--evict-after", "5"};
  assert_int_equal(twmon_opts_parse(&o, 5, bad7, err, sizeof err), TWB_EINVAL);
  assert_non_null(strstr(err, "--evict-after"));
  assert_int_equal(o.cfg.shard.count, 0); /* every vehicle unless --shard */
  char *shard[] = {"m", "--shard", "1/3"};
  assert_int_equal(twmon_opts_parse(&o, 3, shard, err, sizeof err), 0);
  assert_int_equal(o.cfg.shard.index, 1);
  assert_int_equal(o.cfg.shard.count, 3);
  char *bad8[] = {"m", "--shard", "3/3"};
  assert_int_equal(twmon_opts_parse(&o, 3, bad8, err, sizeof err), TWB_EINVAL);
  assert_non_null(strstr(err, "--shard"));
  twmon_config d = twmon_config_default();
  assert_int_equal(twmon_config_check(&d, err, sizeof err), 0);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(level_is_zero),        cmocka_unit_test(roll_about_edge_is_tilt),
    cmocka_unit_test(yaw_does_not_tilt),    cmocka_unit_test(oblique_axis_closed_form),
    cmocka_unit_test(unnormalised_quaternion), cmocka_unit_test(rate_projection),
    cmocka_unit_test(world_to_level),
    cmocka_unit_test(degenerate_input),     cmocka_unit_test(line_geometry),
    cmocka_unit_test(ground_plane),         cmocka_unit_test(hyst_hold_and_retry),  cmocka_unit_test(options),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
