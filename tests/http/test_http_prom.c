/* test_http_prom: the exposition writer: label values escaped (backslash,
 * quote, newline), HELP escaped, NaN and infinities spelled as the format
 * wants, counts exact beyond 2^53; histograms cumulative with le="+Inf" equal
 * to _count; one-sample families; bounds refused when not increasing; the
 * twin's view of the address option ("PORT", "ADDR:PORT", "*:PORT", bad
 * forms refused). */
#include <arpa/inet.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "twb_error.h"
#include "twh_prom.h"
#include "twh_server.h"

static void test_label_escaping(void **state)
{
  (void)state;
  twh_buf b = twh_buf_init();
  twh_label l[2] = {{"vehicle", "a\\b\"c\nd"}, {"kind", "TIP_IMMINENT"}};
  twh_prom_sample(&b, "x", l, 2, 1.5);
  assert_string_equal(b.p, "x{vehicle=\"a\\\\b\\\"c\\nd\",kind=\"TIP_IMMINENT\"} 1.5\n");
  twh_buf_free(&b);
}

static void test_help_and_type(void **state)
{
  (void)state;
  twh_buf b = twh_buf_init();
  twh_prom_family(&b, "tiltwin_x_seconds", "gauge", "a \"quoted\" back\\slash\nline");
  assert_string_equal(b.p, "# HELP tiltwin_x_seconds a \"quoted\" back\\\\slash\\nline\n# TYPE tiltwin_x_seconds gauge\n");
  twh_buf_free(&b);
}

/* A family of one unlabelled sample: a counter exact, a gauge as samples are. */
static void test_single_sample_families(void **state)
{
  (void)state;
  twh_buf b = twh_buf_init();
  twh_prom_counter(&b, "t_total", "seen", UINT64_MAX);
  twh_prom_gauge(&b, "g", "now", 60.0);
  twh_prom_gauge(&b, "h", "odd", 0.125);
  assert_string_equal(b.p, "# HELP t_total seen\n# TYPE t_total counter\nt_total 18446744073709551615\n"
                           "# HELP g now\n# TYPE g gauge\ng 60\n# HELP h odd\n# TYPE h gauge\nh 0.125\n");
  twh_buf_free(&b);
}

static void test_special_values(void **state)
{
  (void)state;
  twh_buf b = twh_buf_init();
  twh_prom_sample(&b, "a", NULL, 0, NAN);
  twh_prom_sample(&b, "b", NULL, 0, INFINITY);
  twh_prom_sample(&b, "c", NULL, 0, -INFINITY);
  twh_prom_count(&b, "d", NULL, 0, UINT64_MAX);
  twh_prom_count(&b, "e", NULL, 0, 0);
  assert_string_equal(b.p, "a NaN\nb +Inf\nc -Inf\nd 18446744073709551615\ne 0\n");
  twh_buf_free(&b);
}

static void test_histogram(void **state)
{
  (void)state;
  static const double le[] = {0.001, 0.01, 0.1};
  twh_hist h, sum;
  assert_int_equal(twh_hist_init(&h, le, 3), 0);
  assert_int_equal(twh_hist_init(&sum, le, 3), 0);
  twh_hist_observe(&h, 0.0005);
  twh_hist_observe(&h, 0.001); /* on a bound: in that bucket (le means <=) */
  twh_hist_observe(&h, 0.05);
  twh_hist_observe(&h, 3.0);
  twh_hist_observe(&h, NAN); /* ignored */
  twh_hist_add(&sum, &h);
  twh_hist_add(&sum, &h);
  twh_buf b = twh_buf_init();
  twh_prom_histogram(&b, "lat_seconds", "latency", &sum);
  assert_string_equal(b.p, "# HELP lat_seconds latency\n# TYPE lat_seconds histogram\n"
                           "lat_seconds_bucket{le=\"0.001\"} 4\nlat_seconds_bucket{le=\"0.01\"} 4\n"
                           "lat_seconds_bucket{le=\"0.1\"} 6\nlat_seconds_bucket{le=\"+Inf\"} 8\n"
                           "lat_seconds_sum 6.103\nlat_seconds_count 8\n");
  twh_buf_free(&b);
}

static void test_histogram_bounds(void **state)
{
  (void)state;
  static const double bad[] = {0.1, 0.1};
  static const double inf[] = {0.1, INFINITY};
  twh_hist h;
  assert_int_equal(twh_hist_init(&h, bad, 2), TWB_EINVAL);
  assert_int_equal(twh_hist_init(&h, inf, 2), TWB_EINVAL);
  assert_int_equal(twh_hist_init(&h, bad, 0), TWB_EINVAL);
  assert_int_equal(twh_hist_init(&h, bad, TWH_HIST_MAX + 1), TWB_EINVAL);
}

/* The address of s, as dotted text and port; rc of the parse. */
static int addr(const char *s, char *dotted, unsigned *port)
{
  char err[200];
  twh_config c = twh_default_config();
  int rc = twh_parse_addr(s, &c, err, sizeof err);
  inet_ntop(AF_INET, &c.addr.sin_addr, dotted, INET_ADDRSTRLEN);
  *port = ntohs(c.addr.sin_port);
  if (rc != 0)
    assert_non_null(strstr(err, s)); /* the one line names what was given */
  return rc;
}

static void test_addresses(void **state)
{
  (void)state;
  char d[INET_ADDRSTRLEN];
  unsigned p;
  assert_int_equal(addr("9472", d, &p), 0);
  assert_string_equal(d, "127.0.0.1");
  assert_int_equal(p, 9472);
  assert_int_equal(addr("10.1.2.3:80", d, &p), 0);
  assert_string_equal(d, "10.1.2.3");
  assert_int_equal(p, 80);
  assert_int_equal(addr("*:0", d, &p), 0);
  assert_string_equal(d, "0.0.0.0");
  assert_int_equal(addr("localhost:1", d, &p), 0);
  assert_string_equal(d, "127.0.0.1");
  const char *bad[] = {"", "65536", "-1", "x", ":80", "1.2.3:80", "1.2.3.4:", "1.2.3.4:8o", "host:80"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
    assert_int_equal(addr(bad[i], d, &p), TWB_EINVAL);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_label_escaping),   cmocka_unit_test(test_help_and_type),
    cmocka_unit_test(test_special_values),   cmocka_unit_test(test_histogram),
    cmocka_unit_test(test_histogram_bounds), cmocka_unit_test(test_addresses),
    cmocka_unit_test(test_single_sample_families),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
