/* test_kin_ground: ground heights and normals (plane, slope, block, bump)
 * and wheel contacts from pose and joints against closed forms. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tw_test.h"

#include "kin_fixture.h"
#include "twm_ground.h"
#include "twm_kin.h"

#define TOL 1e-12

static void test_flat(void **state)
{
  (void)state;
  twm_ground g;
  double n[3];
  twm_ground_flat(&g);
  assert_double_equal(twm_ground_height(&g, 12.0, -3.0), 0.0, TOL);
  twm_ground_normal(&g, 12.0, -3.0, n);
  assert_v3(n, 0, 0, 1, TOL);
}

/* Rising 10 deg along +x: z = x tan 10, n = (-sin 10, 0, cos 10); heading
 * 90 deg: rising along +y. */
static void test_slope(void **state)
{
  (void)state;
  twm_ground g;
  double n[3], a = 10 * TWB_RAD_PER_DEG;
  twm_ground_flat(&g);
  twm_ground_set_slope(&g, a, 0.0);
  assert_double_equal(twm_ground_height(&g, 2.0, 5.0), 2.0 * tan(a), TOL);
  twm_ground_normal(&g, 2.0, 5.0, n);
  assert_v3(n, -sin(a), 0, cos(a), TOL);
  twm_ground_set_slope(&g, a, M_PI / 2);
  assert_double_equal(twm_ground_height(&g, 2.0, 5.0), 5.0 * tan(a), TOL);
  twm_ground_normal(&g, 2.0, 5.0, n);
  assert_v3(n, 0, -sin(a), cos(a), TOL);
}

/* A 0.3 m block on a 5 deg slope: plane + 0.3 on the footprint (edges
 * included), plane outside; the top is parallel to the plane. */
static void test_block(void **state)
{
  (void)state;
  twm_ground g;
  double n[3], a = 5 * TWB_RAD_PER_DEG, t = tan(a);
  twm_ground_flat(&g);
  twm_ground_set_slope(&g, a, 0.0);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BLOCK, 4.0, 1.0, 0.5, 0.25, 0.3), TWB_OK);
  assert_double_equal(twm_ground_height(&g, 4.2, 1.1), 4.2 * t + 0.3, TOL);
  assert_double_equal(twm_ground_height(&g, 4.5, 1.25), 4.5 * t + 0.3, TOL);
  assert_double_equal(twm_ground_height(&g, 4.6, 1.0), 4.6 * t, TOL);
  assert_double_equal(twm_ground_height(&g, 4.0, 1.3), 4.0 * t, TOL);
  twm_ground_normal(&g, 4.2, 1.1, n);
  assert_v3(n, -sin(a), 0, cos(a), TOL);
}

/* Raised cosine bump of height 0.2 m, radius 1 m at (0, 0): h(0) = 0.2,
 * h(0.5) = 0.1 with slope -0.2 pi / 2 along the radius, h(1) = 0. */
static void test_bump(void **state)
{
  (void)state;
  twm_ground g;
  double n[3];
  twm_ground_flat(&g);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BUMP, 0.0, 0.0, 1.0, 0.0, 0.2), TWB_OK);
  assert_double_equal(twm_ground_height(&g, 0, 0), 0.2, TOL);
  twm_ground_normal(&g, 0, 0, n);
  assert_v3(n, 0, 0, 1, TOL);
  double d = 0.5 / sqrt(2.0); /* distance 0.5 along the diagonal */
  assert_double_equal(twm_ground_height(&g, d, d), 0.1, TOL);
  double s = -0.1 * M_PI, gx = s / sqrt(2.0), len = sqrt(s * s + 1.0);
  twm_ground_normal(&g, d, d, n);
  assert_v3(n, -gx / len, -gx / len, 1.0 / len, TOL);
  assert_double_equal(twm_ground_height(&g, 1.0, 0.0), 0.0, TOL);
  assert_double_equal(twm_ground_height(&g, 0.0, -1.5), 0.0, TOL);
}

/* Overlap: the higher obstacle wins; a pit alone lowers the ground. */
static void test_overlap_and_pit(void **state)
{
  (void)state;
  twm_ground g;
  twm_ground_flat(&g);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BLOCK, 0, 0, 1, 1, 0.1), TWB_OK);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BLOCK, 0.5, 0, 1, 1, 0.25), TWB_OK);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BLOCK, 5, 5, 1, 1, -0.4), TWB_OK);
  assert_double_equal(twm_ground_height(&g, -0.8, 0), 0.1, TOL);
  assert_double_equal(twm_ground_height(&g, 0.2, 0), 0.25, TOL);
  assert_double_equal(twm_ground_height(&g, 5, 5), -0.4, TOL);
}

static void test_add_errors(void **state)
{
  (void)state;
  twm_ground g;
  twm_ground_flat(&g);
  assert_int_equal(twm_ground_add(&g, 7, 0, 0, 1, 1, 0.1), TWB_EINVAL);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BLOCK, 0, 0, 0, 1, 0.1), TWB_EINVAL);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BUMP, 0, 0, 1, 0, NAN), TWB_EINVAL);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BLOCK, INFINITY, 0, 1, 1, 0.1), TWB_EINVAL);
  for (int i = 0; i < TWM_GROUND_MAX_OBSTACLES; i++)
    assert_int_equal(twm_ground_add(&g, TWM_OBST_BUMP, i, 0, 1, 0, 0.1), TWB_OK);
  assert_int_equal(twm_ground_add(&g, TWM_OBST_BUMP, 0, 0, 1, 0, 0.1), TWB_ENOMEM);
}

/* The simple chassis (kin_fixture.h) with its legs at 0 over flat ground, O
 * at the pose (q, t); a test adds its ground features to g. */
typedef struct contact_case {
  twm_chassis c;
  twm_joints j;
  twm_ground g;
  twm_pose P;
} contact_case;

static void contact_case_init(contact_case *k, const double q[4], const double t[3])
{
  kin_simple_chassis(&k->c);
  kin_joints(&k->j, 0, 0, 0, 0, 0);
  twm_ground_flat(&k->g);
  twm_pose_from_quat(q, t, &k->P);
}

/* Contact points and flags of case k at tolerance tol (m); the call must succeed. */
static void contacts(const contact_case *k, double tol, double p[4][3], int in[4])
{
  assert_int_equal(twm_kin_contacts(&k->c, &k->P, &k->j, &k->g, p, in, tol), TWB_OK);
}

/* Level chassis on flat ground with legs at 0: wheel centres at 0.5 m above
 * O; O at height r - pivot_z = 0 puts every tyre exactly on the ground,
 * contacts at (c_x, c_y, 0). Raised by 2 tol: no contact. */
static void test_contacts_flat(void **state)
{
  (void)state;
  contact_case k;
  double p[4][3], tol = 0.01;
  int in[4];
  const double q[4] = {1, 0, 0, 0}, t[3] = {3.0, 1.0, 0.0}, t_up[3] = {3.0, 1.0, 2 * 0.01};
  contact_case_init(&k, q, t);
  contacts(&k, tol, p, in);
  const double x[4] = {2, 2, -3, -3}, y[4] = {1, -1, 1, -1};
  for (int w = 0; w < 4; w++) {
    assert_v3(p[w], 3.0 + x[w], 1.0 + y[w], 0.0, TOL);
    assert_int_equal(in[w], 1);
  }
  twm_pose_from_quat(q, t_up, &k.P);
  contacts(&k, tol, p, in);
  for (int w = 0; w < 4; w++)
    assert_int_equal(in[w], 0);
}

/* Chassis pitched nose-up by the slope angle a on a slope rising along +x,
 * O on the plane-parallel line at distance r - pivot_z = 0: each tyre
 * touches; contact = centre - r n with n = (-sin a, 0, cos a). */
static void test_contacts_slope(void **state)
{
  (void)state;
  contact_case k;
  double p[4][3], cen[4][3], a = 12 * TWB_RAD_PER_DEG;
  int in[4];
  /* nose-up pitch is a negative turn about y: q = (cos(-a/2), 0, sin(-a/2), 0) */
  const double q[4] = {cos(-a / 2), 0, sin(-a / 2), 0}, t[3] = {0, 0, 0};
  contact_case_init(&k, q, t);
  twm_ground_set_slope(&k.g, a, 0.0);
  assert_int_equal(twm_kin_wheel_centres(&k.c, &k.j, cen), TWB_OK);
  contacts(&k, 1e-6, p, in);
  for (int w = 0; w < 4; w++) {
    double cg[3];
    twm_pose_to_G(&k.P, cen[w], cg);
    assert_v3(p[w], cg[0] + 0.5 * sin(a), cg[1], cg[2] - 0.5 * cos(a), 1e-9);
    assert_double_equal(p[w][2], twm_ground_height(&k.g, p[w][0], p[w][1]), 1e-9);
    assert_int_equal(in[w], 1);
  }
}

/* A 0.2 m block under the front-right wheel, chassis level and raised
 * 0.1 m: only that tyre reaches the ground (it overlaps the block by 0.1 m);
 * its contact is the rigid tyre's lowest point c - r n, 0.1 m up. */
static void test_contacts_block(void **state)
{
  (void)state;
  contact_case k;
  double p[4][3];
  int in[4];
  const double q[4] = {1, 0, 0, 0}, t[3] = {0, 0, 0.1};
  contact_case_init(&k, q, t);
  assert_int_equal(twm_ground_add(&k.g, TWM_OBST_BLOCK, 2.0, -1.0, 0.4, 0.4, 0.2), TWB_OK);
  contacts(&k, 0.01, p, in);
  assert_int_equal(in[TWM_FR], 1);
  assert_int_equal(in[TWM_FL] + in[TWM_RL] + in[TWM_RR], 0);
  assert_v3(p[TWM_FR], 2.0, -1.0, 0.1, TOL); /* c - r n: centre at 0.6, r = 0.5 */
}

/* On a bump's flank the distance from a wheel centre to the ground (along
 * the normal at the foot) must equal the true least distance; find the
 * reported distance by bisecting tol on the in_contact flip and compare with
 * a brute-force search over the ground profile (the bump is centred on the
 * wheel's y line, so the nearest point lies in that vertical plane). */
static void test_contacts_bump_distance(void **state)
{
  (void)state;
  contact_case k;
  double p[4][3], cen[4][3], cg[3];
  int in[4];
  const double q[4] = {1, 0, 0, 0}, t[3] = {0, 0, 0.15};
  contact_case_init(&k, q, t);
  /* FL wheel centre at (2, 1, 0.65); bump 0.3 m high, radius 1.2 m, centred 0.5 m ahead */
  assert_int_equal(twm_ground_add(&k.g, TWM_OBST_BUMP, 2.5, 1.0, 1.2, 0.0, 0.3), TWB_OK);
  assert_int_equal(twm_kin_wheel_centres(&k.c, &k.j, cen), TWB_OK);
  twm_pose_to_G(&k.P, cen[TWM_FL], cg);
  double best = 1e9;
  for (int i = 0; i <= 200000; i++) {
    double x = cg[0] - 1.0 + 2.0 * i / 200000.0, z = twm_ground_height(&k.g, x, cg[1]);
    double d = sqrt((x - cg[0]) * (x - cg[0]) + (z - cg[2]) * (z - cg[2]));
    best = fmin(best, d);
  }
  double lo = -0.5, hi = 0.5; /* tol bracket: in_contact iff d <= r + tol */
  for (int it = 0; it < 60; it++) {
    double mid = 0.5 * (lo + hi);
    contacts(&k, mid, p, in);
    if (in[TWM_FL])
      hi = mid;
    else
      lo = mid;
  }
  assert_double_equal(k.c.r + hi, best, 1e-6);
  /* the contact lies toward the bump: ahead of and below the centre */
  assert_true(p[TWM_FL][0] > cg[0] && p[TWM_FL][2] < cg[2]);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_flat),           cmocka_unit_test(test_slope),
    cmocka_unit_test(test_block),          cmocka_unit_test(test_bump),
    cmocka_unit_test(test_overlap_and_pit), cmocka_unit_test(test_add_errors),
    cmocka_unit_test(test_contacts_flat),  cmocka_unit_test(test_contacts_slope),
    cmocka_unit_test(test_contacts_block), cmocka_unit_test(test_contacts_bump_distance),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
