/* test_quantity: twb_quantity reads [value, "unit"] of every kind to the
 * exact SI double, and refuses a wrong kind, an unknown unit, a bad shape, a
 * non-finite or out-of-range value and the old key-suffix form, each with one
 * line naming the field. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "twb_error.h"
#include "twb_math.h"
#include "twb_quantity.h"

/* Parses text (the test's own JSON: it must parse). */
static cJSON *json(const char *text)
{
  cJSON *j = cJSON_Parse(text);
  if (j == NULL)
    fail_msg("test JSON does not parse: %s", text);
  return j;
}

/* Reads text as a scalar of kind; returns the code, *out the value. */
static int scalar(const char *text, twb_kind kind, double lo, double hi, double *out, char *err, size_t n)
{
  cJSON *j = json(text);
  int rc = twb_quantity_scalar(j, "a.b", kind, lo, hi, out, err, n);
  cJSON_Delete(j);
  return rc;
}

/* The call failed with code and a one-line message naming a.b that says what. */
static void expect_fail(int rc, int code, const char *err, const char *what)
{
  assert_int_equal(rc, code);
  if (strncmp(err, "field 'a.b': ", 13) != 0 || strchr(err, '\n') != NULL)
    fail_msg("not one line naming the field: %s", err);
  if (strstr(err, what) == NULL)
    fail_msg("message does not say '%s': %s", what, err);
}

typedef struct unit_case {
  const char *text;
  twb_kind kind;
  double si; /* the exact double expected */
} unit_case;

/* One unit of every kind at least; each must give the written number times
 * its factor exactly (30 deg is 30 * TWB_RAD_PER_DEG, bit for bit). */
static void test_every_kind(void **state)
{
  static const unit_case cases[] = {
    {"[1.5, \"m\"]", TWB_LENGTH, 1.5},
    {"[710, \"mm\"]", TWB_LENGTH, 710 * 1e-3},
    {"[2, \"km\"]", TWB_LENGTH, 2000.0},
    {"[30, \"deg\"]", TWB_ANGLE, 30 * TWB_RAD_PER_DEG},
    {"[0.5, \"rad\"]", TWB_ANGLE, 0.5},
    {"[0.35, \"s\"]", TWB_TIME, 0.35},
    {"[1, \"ms\"]", TWB_TIME, 0.001},
    {"[2, \"min\"]", TWB_TIME, 120.0},
    {"[100, \"Hz\"]", TWB_FREQUENCY, 100.0},
    {"[1, \"kHz\"]", TWB_FREQUENCY, 1000.0},
    {"[5, \"m/s\"]", TWB_SPEED, 5.0},
    {"[18, \"km/h\"]", TWB_SPEED, 18 * (1.0 / 3.6)},
    {"[20, \"deg/s\"]", TWB_ANGULAR_RATE, 20 * TWB_RAD_PER_DEG},
    {"[0.2, \"rad/s\"]", TWB_ANGULAR_RATE, 0.2},
    {"[60, \"deg/s^2\"]", TWB_ANGULAR_ACCEL, 60 * TWB_RAD_PER_DEG},
    {"[1, \"rad/s^2\"]", TWB_ANGULAR_ACCEL, 1.0},
    {"[9.81, \"m/s^2\"]", TWB_ACCEL, 9.81},
    {"[600, \"kg\"]", TWB_MASS, 600.0},
    {"[4, \"t\"]", TWB_MASS, 4000.0},
    {"[385, \"kN\"]", TWB_FORCE, 385e3},
    {"[10, \"N\"]", TWB_FORCE, 10.0},
    {"[5000, \"N m\"]", TWB_TORQUE, 5000.0},
    {"[120, \"kN m\"]", TWB_TORQUE, 120e3},
    {"[1.9e6, \"N/m\"]", TWB_STIFFNESS, 1.9e6},
    {"[1900, \"kN/m\"]", TWB_STIFFNESS, 1900 * 1e3},
    {"[1.48e4, \"N s/m\"]", TWB_DAMPING, 1.48e4},
    {"[14.8, \"kN s/m\"]", TWB_DAMPING, 14.8 * 1e3},
    {"[116.4, \"kg m^2\"]", TWB_INERTIA, 116.4},
    {"[17.2, \"t m^2\"]", TWB_INERTIA, 17.2 * 1e3},
    {"[1.5e5, \"N/rad\"]", TWB_CORNERING, 1.5e5},
    {"[2.6, \"kN/deg\"]", TWB_CORNERING, 2.6 * (1e3 * TWB_DEG_PER_RAD)},
  };
  int seen[TWB_KINDS] = {0};
  char err[256];
  (void)state;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    double v = NAN;
    int rc = scalar(cases[i].text, cases[i].kind, -INFINITY, INFINITY, &v, err, sizeof err);
    if (rc != TWB_OK)
      fail_msg("%s: %s", cases[i].text, err);
    if (v != cases[i].si)
      fail_msg("%s: %.17g, expected %.17g", cases[i].text, v, cases[i].si);
    seen[cases[i].kind] = 1;
  }
  for (int k = 0; k < TWB_KINDS; k++) {
    twb_kind kind;
    double f;
    if (!seen[k])
      fail_msg("kind %s not tested", twb_kind_name((twb_kind)k));
    assert_int_equal(twb_unit_find(twb_kind_si((twb_kind)k), &kind, &f), TWB_OK);
    assert_int_equal(kind, k);
    assert_true(f == 1.0);
  }
}

static void test_wrong_kind(void **state)
{
  char err[256];
  double v;
  (void)state;
  expect_fail(scalar("[3, \"m\"]", TWB_MASS, 0, INFINITY, &v, err, sizeof err), TWB_EPARSE, err,
              "unit 'm' is a length unit; expected a mass unit (kg, t)");
  expect_fail(scalar("[60, \"deg/s\"]", TWB_ANGULAR_ACCEL, -INFINITY, INFINITY, &v, err, sizeof err), TWB_EPARSE,
              err, "is an angular rate unit; expected an angular acceleration unit");
}

static void test_unknown_unit(void **state)
{
  char err[256];
  double v;
  twb_kind k;
  (void)state;
  expect_fail(scalar("[3, \"furlong\"]", TWB_LENGTH, 0, INFINITY, &v, err, sizeof err), TWB_EPARSE, err,
              "unknown unit 'furlong'; expected a length unit (m, mm, cm, km)");
  expect_fail(scalar("[3, \"M\"]", TWB_LENGTH, 0, INFINITY, &v, err, sizeof err), TWB_EPARSE, err,
              "unknown unit 'M'");
  assert_int_equal(twb_unit_find("parsec", &k, &v), TWB_EPARSE);
}

static void test_bad_shape(void **state)
{
  char err[256];
  double v, v3[3], t[3][3], p[4][3];
  int n;
  cJSON *j;
  (void)state;
  expect_fail(scalar("1000", TWB_MASS, 0, INFINITY, &v, err, sizeof err), TWB_EPARSE, err,
              "no unit; write [1000, \"unit\"] with a mass unit");
  expect_fail(scalar("\"long\"", TWB_TIME, 0, INFINITY, &v, err, sizeof err), TWB_EPARSE, err,
              "expected [value, \"unit\"] with a time unit");
  expect_fail(scalar("[1, 2]", TWB_TIME, 0, INFINITY, &v, err, sizeof err), TWB_EPARSE, err, "expected [value");
  expect_fail(scalar("[1, \"s\", 3]", TWB_TIME, 0, INFINITY, &v, err, sizeof err), TWB_EPARSE, err,
              "expected [value");
  expect_fail(scalar("[\"x\", \"s\"]", TWB_TIME, 0, INFINITY, &v, err, sizeof err), TWB_EPARSE, err,
              "value is not a number");
  expect_fail(twb_quantity_scalar(NULL, "a.b", TWB_TIME, 0, 1, &v, err, sizeof err), TWB_EPARSE, err, "missing");

  j = json("[[1, 2], \"m\"]");
  expect_fail(twb_quantity_vec3(j, "a.b", TWB_LENGTH, -INFINITY, INFINITY, v3, err, sizeof err), TWB_EPARSE, err,
              "expected [[3 numbers], \"unit\"]");
  cJSON_Delete(j);
  j = json("[1, 2, 3]");
  expect_fail(twb_quantity_vec3(j, "a.b", TWB_LENGTH, -INFINITY, INFINITY, v3, err, sizeof err), TWB_EPARSE, err,
              "no unit; write [[1,2,3], \"unit\"]");
  cJSON_Delete(j);
  j = json("[[1, \"y\", 3], \"m\"]");
  expect_fail(twb_quantity_vec3(j, "a.b", TWB_LENGTH, -INFINITY, INFINITY, v3, err, sizeof err), TWB_EPARSE, err,
              "element 1 is not a number");
  cJSON_Delete(j);
  j = json("[[[1, 0, 0], [0, 1, 0]], \"kg m^2\"]");
  expect_fail(twb_quantity_tensor3(j, "a.b", TWB_INERTIA, -INFINITY, INFINITY, t, err, sizeof err), TWB_EPARSE,
              err, "expected [[3 rows of 3 numbers], \"unit\"]");
  cJSON_Delete(j);
  j = json("[[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,2,0]], \"m\"]");
  expect_fail(twb_quantity_points(j, "a.b", TWB_LENGTH, 3, 4, -INFINITY, INFINITY, p, &n, err, sizeof err),
              TWB_EPARSE, err, "expected [[3 to 4 rows of 3 numbers], \"unit\"]");
  cJSON_Delete(j);
}

static void test_non_finite(void **state)
{
  char err[256];
  double v, t[3][3];
  cJSON *j;
  (void)state;
  expect_fail(scalar("[1e999, \"m\"]", TWB_LENGTH, -INFINITY, INFINITY, &v, err, sizeof err), TWB_EPHYS, err,
              "not finite");
  /* finite as written, not once converted */
  expect_fail(scalar("[1e306, \"km\"]", TWB_LENGTH, -INFINITY, INFINITY, &v, err, sizeof err), TWB_EPHYS, err,
              "not finite");
  j = json("[[[1, 0, 0], [0, -1e999, 0], [0, 0, 1]], \"kg m^2\"]");
  expect_fail(twb_quantity_tensor3(j, "a.b", TWB_INERTIA, -INFINITY, INFINITY, t, err, sizeof err), TWB_EPHYS,
              err, "element [1][1]: not finite");
  cJSON_Delete(j);
}

/* The range is in SI; the message gives it in the file's unit. */
static void test_out_of_range(void **state)
{
  char err[256];
  double v = 0, lim = 45 * TWB_RAD_PER_DEG, v3[3];
  cJSON *j;
  (void)state;
  expect_fail(scalar("[70, \"deg\"]", TWB_ANGLE, -lim, lim, &v, err, sizeof err), TWB_EPHYS, err,
              "70 deg is outside [-45, 45] deg");
  expect_fail(scalar("[2, \"rad\"]", TWB_ANGLE, -lim, lim, &v, err, sizeof err), TWB_EPHYS, err,
              "2 rad is outside [-0.785398, 0.785398] rad");
  assert_int_equal(scalar("[45, \"deg\"]", TWB_ANGLE, -lim, lim, &v, err, sizeof err), TWB_OK); /* inclusive */
  assert_true(v == lim);
  j = json("[[0.5, 0.8, 30], \"m\"]");
  expect_fail(twb_quantity_vec3(j, "a.b", TWB_LENGTH, -20, 20, v3, err, sizeof err), TWB_EPHYS, err,
              "element 2: 30 m is outside [-20, 20] m");
  cJSON_Delete(j);
}

static void test_vectors_convert(void **state)
{
  char err[256];
  double v3[3], t[3][3], p[4][3], legs[4];
  int n = 0;
  cJSON *j;
  (void)state;
  j = json("[[500, -250, 0], \"mm\"]");
  assert_int_equal(twb_quantity_vec3(j, "a.b", TWB_LENGTH, -INFINITY, INFINITY, v3, err, sizeof err), TWB_OK);
  assert_true(v3[0] == 500 * 1e-3 && v3[1] == -250 * 1e-3 && v3[2] == 0.0);
  cJSON_Delete(j);
  j = json("[[[1, 2, 3], [2, 4, 5], [3, 5, 6]], \"t m^2\"]");
  assert_int_equal(twb_quantity_tensor3(j, "a.b", TWB_INERTIA, -INFINITY, INFINITY, t, err, sizeof err), TWB_OK);
  assert_true(t[0][1] == 2000.0 && t[2][1] == 5000.0 && t[2][2] == 6000.0);
  cJSON_Delete(j);
  j = json("[[[2, 1.3, 0], [2, -1.3, 0], [-2, -1.3, 0]], \"m\"]");
  assert_int_equal(twb_quantity_points(j, "a.b", TWB_LENGTH, 3, 4, -INFINITY, INFINITY, p, &n, err, sizeof err),
                   TWB_OK);
  assert_int_equal(n, 3);
  assert_true(p[1][1] == -1.3 && p[2][0] == -2.0);
  cJSON_Delete(j);
  j = json("[[20, 20, 20, 80], \"deg\"]");
  assert_int_equal(twb_quantity_array(j, "a.b", TWB_ANGLE, 4, -INFINITY, INFINITY, legs, err, sizeof err),
                   TWB_OK);
  assert_true(legs[0] == 20 * TWB_RAD_PER_DEG && legs[3] == 80 * TWB_RAD_PER_DEG);
  cJSON_Delete(j);
}

static void test_plain_number(void **state)
{
  char err[256];
  double v = 0;
  cJSON *j;
  (void)state;
  j = json("1.3");
  assert_int_equal(twb_quantity_number(j, "a.b", 0.05, 5.0, &v, err, sizeof err), TWB_OK);
  assert_true(v == 1.3);
  cJSON_Delete(j);
  j = json("[1.3, \"m\"]");
  expect_fail(twb_quantity_number(j, "a.b", 0.05, 5.0, &v, err, sizeof err), TWB_EPARSE, err,
              "a plain number (dimensionless)");
  cJSON_Delete(j);
  j = json("\"x\"");
  expect_fail(twb_quantity_number(j, "a.b", 0.05, 5.0, &v, err, sizeof err), TWB_EPARSE, err, "must be a number");
  cJSON_Delete(j);
  j = json("7");
  expect_fail(twb_quantity_number(j, "a.b", 0.05, 5.0, &v, err, sizeof err), TWB_EPHYS, err,
              "7 is outside [0.05, 5]");
  cJSON_Delete(j);
  expect_fail(twb_quantity_number(NULL, "a.b", 0, 1, &v, err, sizeof err), TWB_EPARSE, err, "missing");
}

/* Runs twb_quantity_old_form on obj's member key with the allowed keys. */
static int old_form(const cJSON *obj, const char *key, const char *prefix, char *err, size_t n)
{
  static const char *const allowed[] = {"t", "yaw", "speed", "rate", "leg", "value", NULL};
  return twb_quantity_old_form(obj, cJSON_GetObjectItemCaseSensitive(obj, key), prefix, allowed, err, n);
}

static void test_old_form(void **state)
{
  char err[256] = "";
  cJSON *o = json("{\"yaw_deg\": 30, \"speed_m_s\": 5.0, \"rate_deg_s\": 1.5, \"leg_deg\": [0, 0, 0, 0],"
                  " \"t_s\": 0.35, \"value\": 60, \"unit\": \"deg/s^2\", \"comment_s\": 1, \"colour\": 2,"
                  " \"speed_s\": [5, \"m/s\"]}");
  cJSON *v = json("{\"value\": [60, \"deg/s^2\"], \"unit\": \"deg/s^2\"}");
  (void)state;
  assert_int_equal(old_form(o, "yaw_deg", "initial", err, sizeof err), TWB_EPARSE);
  assert_string_equal(err, "field 'initial.yaw_deg': old form; write \"yaw\": [30, \"deg\"]");
  assert_int_equal(old_form(o, "speed_m_s", "initial", err, sizeof err), TWB_EPARSE);
  assert_string_equal(err, "field 'initial.speed_m_s': old form; write \"speed\": [5, \"m/s\"]");
  assert_int_equal(old_form(o, "rate_deg_s", "ground.tilt", err, sizeof err), TWB_EPARSE);
  assert_string_equal(err, "field 'ground.tilt.rate_deg_s': old form; write \"rate\": [1.5, \"deg/s\"]");
  assert_int_equal(old_form(o, "leg_deg", "initial", err, sizeof err), TWB_EPARSE);
  assert_string_equal(err, "field 'initial.leg_deg': old form; write \"leg\": [[0,0,0,0], \"deg\"]");
  assert_int_equal(old_form(o, "t_s", "", err, sizeof err), TWB_EPARSE);
  assert_string_equal(err, "field 't_s': old form; write \"t\": [0.35, \"s\"]");
  assert_int_equal(old_form(o, "unit", "schedule[0]", err, sizeof err), TWB_EPARSE);
  assert_string_equal(err, "field 'schedule[0].unit': old form; write \"value\": [60, \"deg/s^2\"]");
  /* an old key whose value already has its unit: written as it is */
  assert_int_equal(old_form(o, "speed_s", "initial", err, sizeof err), TWB_EPARSE);
  assert_string_equal(err, "field 'initial.speed_s': old form; write \"speed\": [5,\"m/s\"]");
  /* not old forms: a suffix on a key that is not allowed, a key without a suffix */
  err[0] = '\0';
  assert_int_equal(old_form(o, "comment_s", "", err, sizeof err), TWB_OK);
  assert_int_equal(old_form(o, "colour", "", err, sizeof err), TWB_OK);
  /* a stray "unit" beside a value that has its own is just an unknown key */
  assert_int_equal(old_form(v, "unit", "schedule[0]", err, sizeof err), TWB_OK);
  assert_string_equal(err, "");
  cJSON_Delete(v);
  cJSON_Delete(o);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_every_kind),   cmocka_unit_test(test_wrong_kind),
    cmocka_unit_test(test_unknown_unit), cmocka_unit_test(test_bad_shape),
    cmocka_unit_test(test_non_finite),   cmocka_unit_test(test_out_of_range),
    cmocka_unit_test(test_vectors_convert), cmocka_unit_test(test_plain_number),
    cmocka_unit_test(test_old_form),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
