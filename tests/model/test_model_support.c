/* test_model_support: support polygon order and hull, contact plane, edges as
 * tilt axes and CoM-to-axis vectors, against hand-worked cases. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tw_test.h"

#include "model_fixture.h"

#define TOL 1e-12

static void assert_v3(const double a[3], double x, double y, double z)
{
  assert_double_equal(a[0], x, TOL);
  assert_double_equal(a[1], y, TOL);
  assert_double_equal(a[2], z, TOL);
}

/* Wheels in FL, FR, RL, RR order (not polygon order): the hull puts them
 * clockwise from above, so the vertex order is FL, FR, RR, RL up to rotation. */
static void test_hull_orders_clockwise(void **state)
{
  (void)state;
  const double p[4][3] = {{2, 1.3, 0}, {2, -1.3, 0}, {-2, 1.3, 0}, {-2, -1.3, 0}};
  twm_support s;
  assert_int_equal(twm_support_build(p, NULL, 4, RECT_COM, &s), TWB_OK);
  assert_int_equal(s.n, 4);
  assert_true(s.clockwise);
  int start = 0;
  while (s.index[start] != TWM_FL)
    start++;
  const int expect[4] = {TWM_FL, TWM_FR, TWM_RR, TWM_RL};
  for (int i = 0; i < 4; i++)
    assert_int_equal(s.index[(start + i) % 4], expect[i]);
  assert_v3(s.normal, 0, 0, 1);
}

/* Edge 1 of the rectangle (y = -1.3, from (2,-1.3) to (-2,-1.3)): a = -x,
 * tipping outward (toward -y) is a right-hand turn about +x, inward is +y,
 * l = P (p - x_c) = (0, -1.3, -1.3). */
static void test_edge_axes_and_pyramid(void **state)
{
  (void)state;
  twm_support s;
  assert_int_equal(twm_support_from_polygon(RECT, 4, RECT_COM, &s), TWB_OK);
  const twm_edge *e = &s.edge[1];
  assert_int_equal(e->from, 1);
  assert_int_equal(e->to, 2);
  assert_v3(e->axis, -1, 0, 0);
  assert_v3(e->tip_axis, 1, 0, 0);
  assert_v3(e->inward, 0, 1, 0);
  assert_v3(e->l, 0, -1.3, -1.3);
  assert_double_equal(e->length, 4.0, TOL);
  assert_v3(s.edge[0].l, 2.0, 0, -1.3);
  assert_true(s.critical == 1 || s.critical == 3); /* 1.3 m to the sides, 2 m to the ends */
}

/* The same rectangle given counter-clockwise keeps its numbering and gets
 * the same physical tilt axes. */
static void test_counter_clockwise_polygon(void **state)
{
  (void)state;
  const double p[4][3] = {{2, -1.3, 0}, {2, 1.3, 0}, {-2, 1.3, 0}, {-2, -1.3, 0}};
  twm_support s;
  assert_int_equal(twm_support_from_polygon(p, 4, RECT_COM, &s), TWB_OK);
  assert_false(s.clockwise);
  /* edge 3 runs (-2,-1.3) -> (2,-1.3): the right side */
  assert_v3(s.edge[3].axis, 1, 0, 0);
  assert_v3(s.edge[3].tip_axis, 1, 0, 0);
  assert_v3(s.edge[3].inward, 0, 1, 0);
}

/* Lifted front-right wheel: the support is the triangle FL, RR, RL. */
static void test_lifted_wheel_triangle(void **state)
{
  (void)state;
  const double p[4][3] = {{2, 1.3, 0}, {2, -1.3, 0.3}, {-2, 1.3, 0}, {-2, -1.3, 0}};
  const int contact[4] = {1, 0, 1, 1};
  twm_support s;
  assert_int_equal(twm_support_build(p, contact, 4, RECT_COM, &s), TWB_OK);
  assert_int_equal(s.n, 3);
  for (int i = 0; i < 3; i++)
    assert_int_not_equal(s.index[i], TWM_FR);
  /* the diagonal from FL (2,1.3) to RR (-2,-1.3) passes through the origin,
   * so the CoM projection lies on it: static distance 0 */
  int diag = -1;
  for (int i = 0; i < 3; i++)
    if ((s.edge[i].from == TWM_FL && s.edge[i].to == TWM_RR) ||
        (s.edge[i].from == TWM_RR && s.edge[i].to == TWM_FL))
      diag = i;
  assert_true(diag >= 0);
  assert_int_equal(s.critical, diag);
  assert_v3(s.edge[diag].l, 0, 0, -1.3);
}

/* A point inside the hull of the others is not a vertex. */
static void test_interior_point_dropped(void **state)
{
  (void)state;
  const double p[4][3] = {{2, 0, 0}, {-1, 1.5, 0}, {0, 0, 0}, {-1, -1.5, 0}};
  twm_support s;
  assert_int_equal(twm_support_build(p, NULL, 4, RECT_COM, &s), TWB_OK);
  assert_int_equal(s.n, 3);
  for (int i = 0; i < 3; i++)
    assert_int_not_equal(s.index[i], 2);
}

static void test_degenerate_inputs(void **state)
{
  (void)state;
  const double line[3][3] = {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}};
  const double bow[4][3] = {{2, 1.3, 0}, {-2, -1.3, 0}, {2, -1.3, 0}, {-2, 1.3, 0}};
  const int two[4] = {1, 1, 0, 0};
  double bad[4][3];
  memcpy(bad, RECT, sizeof bad);
  bad[2][1] = NAN;
  twm_support s;
  assert_int_equal(twm_support_build(line, NULL, 3, RECT_COM, &s), TWB_EGEOM);
  assert_int_equal(twm_support_build(RECT, two, 4, RECT_COM, &s), TWB_EGEOM);
  assert_int_equal(twm_support_from_polygon(bow, 4, RECT_COM, &s), TWB_EGEOM);
  assert_int_equal(twm_support_from_polygon(RECT, 2, RECT_COM, &s), TWB_EGEOM);
  assert_int_equal(twm_support_build(CP3(bad), NULL, 4, RECT_COM, &s), TWB_EINVAL);
  assert_int_equal(twm_support_build(RECT, NULL, 5, RECT_COM, &s), TWB_EINVAL);
  assert_int_equal(twm_support_build(RECT, NULL, 4, NULL, &s), TWB_EINVAL);
}

/* Plane of three points on a cross slope of 20 deg: normal (0, -sin, cos). */
static void test_contact_plane_slope(void **state)
{
  (void)state;
  double p[3][3] = {{2, 1.3, 0}, {2, -1.3, 0}, {-2, -1.3, 0}}, n[3];
  rotate_x(p, 3, 20 * TWB_RAD_PER_DEG);
  assert_int_equal(twm_support_plane(p[0], p[1], p[2], n), TWB_OK);
  assert_v3(n, 0, -sin(20 * TWB_RAD_PER_DEG), cos(20 * TWB_RAD_PER_DEG));
  const double wall[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  assert_int_equal(twm_support_plane(wall[0], wall[1], wall[2], n), TWB_EGEOM);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hull_orders_clockwise),  cmocka_unit_test(test_edge_axes_and_pyramid),
      cmocka_unit_test(test_counter_clockwise_polygon), cmocka_unit_test(test_lifted_wheel_triangle),
      cmocka_unit_test(test_interior_point_dropped), cmocka_unit_test(test_degenerate_inputs),
      cmocka_unit_test(test_contact_plane_slope),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
