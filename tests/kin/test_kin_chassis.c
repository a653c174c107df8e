/* test_kin_chassis: the default chassis file loads with the documented
 * values; every kind of bad file fails with a one-line error naming the
 * file, the field and the problem. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tw_test.h"
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "kin_fixture.h"
#include "twm_chassis.h"
#include "twm_mass.h"

#define DEFAULT_FILE TILTWIN_SOURCE_DIR "/config/chassis/ecolog570d.json"
#define DATA(f) TILTWIN_SOURCE_DIR "/tests/kin/data/" f

static void test_default_loads(void **state)
{
  (void)state;
  twm_chassis c;
  char err[256];
  int rc = twm_chassis_load(DEFAULT_FILE, &c, err, sizeof err);
  if (rc != TWB_OK)
    fail_msg("%s", err);
  assert_string_equal(c.name, "ecolog570d-class");
  assert_double_equal(c.a, 1.10, 1e-12);
  assert_double_equal(c.r, 0.656, 1e-12);
  assert_double_equal(c.tyre_width, 0.710, 1e-12); /* given in mm */
  assert_double_equal(c.leg_angle0, 20 * TWB_RAD_PER_DEG, 1e-12);
  assert_double_equal(c.leg_angle_min, -10 * TWB_RAD_PER_DEG, 1e-12);
  assert_double_equal(c.artic_max, 42 * TWB_RAD_PER_DEG, 1e-12);
  assert_double_equal(c.front.mass, 7300, 1e-9);
  assert_double_equal(c.rear.inertia[2][2], 8542, 1e-9);
  assert_double_equal(c.leg.com[1], -0.25, 1e-12);
  assert_double_equal(c.tyre_kz, 1.9e6, 1e-6);
  assert_double_equal(c.tyre_mu, 0.7, 1e-12);
  assert_double_equal(c.tyre_section_height, 0.32, 1e-12);
  assert_double_equal(c.leg_cyl_fmax, 385e3, 1e-6);      /* kN */
  assert_double_equal(c.leg_rate_max, 20 * TWB_RAD_PER_DEG, 1e-12); /* deg/s */
  assert_double_equal(c.steer_torque_max, 120e3, 1e-6);  /* kN m */
  assert_int_equal(twm_chassis_validate(&c, err, sizeof err), TWB_OK);
}

/* The brief's class figures: 17-20 t operating mass, 2.8-3 m wide, and the
 * static cylinder force of the level stance within the cylinder limit. */
static void test_default_is_harvester_class(void **state)
{
  (void)state;
  twm_chassis c;
  twm_joints j;
  twm_bodyset b;
  double m;
  char err[256];
  assert_int_equal(twm_chassis_load(DEFAULT_FILE, &c, err, sizeof err), TWB_OK);
  kin_joints(&j, 0, c.leg_angle0, c.leg_angle0, c.leg_angle0, c.leg_angle0);
  assert_int_equal(twm_mass_bodies(&c, &j, &b), TWB_OK);
  twm_mass_total(&b, &m, NULL, NULL);
  assert_true(m >= 17e3 && m <= 20e3);
  double width = 2 * c.a + c.tyre_width;
  assert_true(width >= 2.8 && width <= 3.0);
  double f_static = m * c.gravity / 4 * c.L1 * cos(c.leg_angle0) / c.leg_cyl_lever;
  assert_true(f_static < 0.5 * c.leg_cyl_fmax);
}

/* The same chassis written in other units (mm, t, rad, kN/m, N, ...) loads
 * to the same SI values. */
static void test_units_convert(void **state)
{
  (void)state;
  twm_chassis a, b;
  char err[256];
  assert_int_equal(twm_chassis_load(DEFAULT_FILE, &a, err, sizeof err), TWB_OK);
  int rc = twm_chassis_load(DATA("good_units.json"), &b, err, sizeof err);
  if (rc != TWB_OK)
    fail_msg("%s", err);
  const double *pa = &a.gravity, *pb = &b.gravity;
  size_t n = (sizeof a - offsetof(twm_chassis, gravity)) / sizeof(double);
  for (size_t i = 0; i < n; i++)
    assert_double_equal(pa[i], pb[i], 1e-9 * (fabs(pa[i]) + 1.0));
}

typedef struct bad_case {
  const char *file;
  int rc;
  const char *field;   /* must appear as field 'FIELD' */
  const char *problem; /* must appear in the message */
} bad_case;

static const bad_case BAD[] = {
  {"bad_malformed.json", TWB_EPARSE, NULL, "malformed JSON"},
  {"bad_missing.json", TWB_EPARSE, "geometry.L1", "missing"},
  {"bad_type.json", TWB_EPARSE, "geometry.a", "expected [value, \"unit\"]"},
  {"bad_unit_unknown.json", TWB_EPARSE, "geometry.b1", "unknown unit 'furlong'"},
  {"bad_unit_kind.json", TWB_EPARSE, "bodies.rear.mass", "is a length unit; expected a mass unit (kg, t)"},
  {"bad_nonfinite.json", TWB_EPHYS, "geometry.r", "not finite"},
  {"bad_mass_negative.json", TWB_EPHYS, "bodies.front.mass", "must be positive"},
  {"bad_length_zero.json", TWB_EPHYS, "geometry.r", "must be positive"},
  {"bad_inertia_asym.json", TWB_EPHYS, "bodies.rear.inertia", "not symmetric"},
  {"bad_inertia_nonpd.json", TWB_EPHYS, "bodies.leg.inertia", "not positive definite"},
  {"bad_inertia_triangle.json", TWB_EPHYS, "bodies.wheel.inertia", "triangle inequality"},
  {"bad_stops_order.json", TWB_EPHYS, "stops.leg_angle0", "out of order"},
  {"bad_unknown_key.json", TWB_EPARSE, "geometri", "unknown key"},
  {"bad_unknown_group_key.json", TWB_EPARSE, "tyre.kx", "unknown key"},
  {"bad_com_shape.json", TWB_EPARSE, "bodies.front.com", "expected [[3 numbers], \"unit\"]"},
  {"bad_duplicate_key.json", TWB_EPARSE, "tyre.mu", "given twice"},
};

static void check_bad(const char *path, const bad_case *b)
{
  twm_chassis c;
  char err[512], want[128];
  int rc = twm_chassis_load(path, &c, err, sizeof err);
  if (rc != b->rc)
    fail_msg("%s: rc %d, expected %d (%s)", b->file, rc, b->rc, err);
  if (strncmp(err, path, strlen(path)) != 0 || strchr(err, '\n'))
    fail_msg("error does not start with the file name on one line: %s", err);
  if (b->field) {
    snprintf(want, sizeof want, "field '%s'", b->field);
    if (!strstr(err, want))
      fail_msg("error does not name %s: %s", want, err);
  }
  if (!strstr(err, b->problem))
    fail_msg("error does not say '%s': %s", b->problem, err);
}

static void test_bad_files(void **state)
{
  (void)state;
  char path[512];
  for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
    snprintf(path, sizeof path, "%s", DATA("") );
    strncat(path, BAD[i].file, sizeof path - strlen(path) - 1);
    check_bad(path, &BAD[i]);
  }
}

static void test_unreadable(void **state)
{
  (void)state;
  twm_chassis c;
  char err[256];
  const char *path = DATA("no_such_file.json");
  assert_int_equal(twm_chassis_load(path, &c, err, sizeof err), TWB_EIO);
  assert_non_null(strstr(err, path));
  assert_non_null(strstr(err, "cannot open"));
  assert_int_equal(twm_chassis_load(DATA(""), &c, err, sizeof err), TWB_EIO); /* a directory */
  assert_int_equal(twm_chassis_load(NULL, &c, err, sizeof err), TWB_EINVAL);
}

/* Validation of an in-memory chassis names the field without a file. */
static void test_validate_struct(void **state)
{
  (void)state;
  twm_chassis c;
  char err[256];
  kin_simple_chassis(&c);
  assert_int_equal(twm_chassis_validate(&c, err, sizeof err), TWB_OK);
  c.gravity = -9.81;
  assert_int_equal(twm_chassis_validate(&c, err, sizeof err), TWB_EPHYS);
  assert_string_equal(err, "field 'gravity': must be positive (got -9.81 m/s^2)");
  kin_simple_chassis(&c);
  c.tyre_cz = NAN;
  assert_int_equal(twm_chassis_validate(&c, err, sizeof err), TWB_EPHYS);
  assert_non_null(strstr(err, "field 'tyre.cz': not finite"));
  kin_simple_chassis(&c);
  c.tyre_width = 2.5;
  assert_int_equal(twm_chassis_validate(&c, err, sizeof err), TWB_EPHYS);
  assert_non_null(strstr(err, "field 'geometry.tyre_width'"));
  kin_simple_chassis(&c);
  c.leg_angle_max = 2.0;
  assert_int_equal(twm_chassis_validate(&c, err, sizeof err), TWB_EPHYS);
  assert_non_null(strstr(err, "field 'stops.leg_angle_max'"));
  kin_simple_chassis(&c);
  c.tyre_section_height = c.r;
  assert_int_equal(twm_chassis_validate(&c, err, sizeof err), TWB_EPHYS);
  assert_non_null(strstr(err, "field 'tyre.section_height'"));
}

/* Robustness (a cheap fuzz): every truncation and single-byte corruption of
 * the default file loads or fails cleanly with a message naming the file;
 * never crashes (run under ASan/UBSan too). */
static void write_file(const char *path, const char *buf, size_t n)
{
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(buf, 1, n, f), n);
  assert_int_equal(fclose(f), 0);
}

static void load_expect_clean(const char *path)
{
  twm_chassis c;
  char err[512];
  int rc = twm_chassis_load(path, &c, err, sizeof err);
  if (rc != TWB_OK && (strncmp(err, path, strlen(path)) != 0 || strchr(err, '\n')))
    fail_msg("unclean error for rc %d: %s", rc, err);
}

static void test_corrupted_files(void **state)
{
  (void)state;
  static char buf[8192], mod[8192];
  char path[] = "/tmp/tiltwin_kin_fuzzXXXXXX";
  FILE *f = fopen(DEFAULT_FILE, "rb");
  assert_non_null(f);
  size_t n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  assert_true(n > 100 && n < sizeof buf);
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  for (size_t cut = 0; cut < n - 2; cut += 17) {
    twm_chassis c;
    char err[512];
    write_file(path, buf, cut);
    assert_int_not_equal(twm_chassis_load(path, &c, err, sizeof err), TWB_OK);
  }
  static const char subst[] = {'"', '9', '}', ']', 'x', '-', ',', '\0', 'e'};
  for (size_t i = 0; i < n; i += 29)
    for (size_t s = 0; s < sizeof subst; s++) {
      memcpy(mod, buf, n);
      mod[i] = subst[s];
      write_file(path, mod, n);
      load_expect_clean(path);
    }
  unlink(path);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_default_loads),   cmocka_unit_test(test_default_is_harvester_class),
    cmocka_unit_test(test_units_convert),   cmocka_unit_test(test_bad_files),
    cmocka_unit_test(test_unreadable),      cmocka_unit_test(test_validate_struct),
    cmocka_unit_test(test_corrupted_files),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
