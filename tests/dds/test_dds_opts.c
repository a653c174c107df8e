/* Unit tests of the DDS options every process shares: tw_dds_option fills
 * tw_dds_opts or refuses a value with one line naming the option, --domain
 * overrides a bad TILTWIN_DOMAIN, and TW_DDS_LONG_OPTIONS drives getopt_long
 * in a program's table. No DDS entity is created. */
#include <getopt.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "tw_dds.h"

/* tw_dds_opts_default with the variables the shared options fall back on set. */
static void defaults_with(tw_dds_opts *o, const char *domain, const char *tag)
{
  setenv("TILTWIN_DOMAIN", domain, 1);
  setenv("TILTWIN_DDS_TAG", tag, 1);
  unsetenv("TILTWIN_DDS_TRACE");
  unsetenv("TILTWIN_SECURITY");
  tw_dds_opts_default(o);
}

static void refused(tw_dds_opts *o, int code, const char *arg, const char *want)
{
  char err[256] = "";
  assert_int_equal(tw_dds_option(o, code, arg, err, sizeof err), TWB_EINVAL);
  assert_non_null(strstr(err, want));
  assert_null(strchr(err, '\n'));
}

static void values_are_applied(void **state)
{
  tw_dds_opts o;
  char err[256];
  (void)state;
  defaults_with(&o, "12", "from-env");
  assert_int_equal(o.domain_id, 12);
  assert_string_equal(o.tag, "from-env");
  assert_int_equal(tw_dds_option(&o, TW_DDS_OPT_DOMAIN, "230", err, sizeof err), 0);
  assert_int_equal(tw_dds_option(&o, TW_DDS_OPT_TAG, "run-1", err, sizeof err), 0);
  assert_int_equal(tw_dds_option(&o, TW_DDS_OPT_TRACE, "trace.log", err, sizeof err), 0);
  assert_int_equal(tw_dds_option(&o, TW_DDS_OPT_CONFIG, TILTWIN_SOURCE_CONFIG "/dds/loopback.xml", err, sizeof err), 0);
  assert_int_equal(o.domain_id, 230);
  assert_string_equal(o.tag, "run-1");
  assert_string_equal(o.trace, "trace.log");
  assert_string_equal(o.config, TILTWIN_SOURCE_CONFIG "/dds/loopback.xml");
}

static void bad_values_are_refused(void **state)
{
  tw_dds_opts o;
  (void)state;
  defaults_with(&o, "3", "t");
  refused(&o, TW_DDS_OPT_DOMAIN, "231", "--domain: '231' is not a domain id in 0..230");
  refused(&o, TW_DDS_OPT_DOMAIN, "x", "--domain: 'x'");
  refused(&o, TW_DDS_OPT_DOMAIN, "-1", "--domain: '-1'");
  refused(&o, TW_DDS_OPT_DOMAIN, "", "--domain: ''");
  refused(&o, TW_DDS_OPT_CONFIG, "/nonexistent/dds.xml", "--dds-config: cannot read '/nonexistent/dds.xml'");
  refused(&o, TW_DDS_OPT_TAG, "a<b", "--dds-tag: 'a<b'");
  refused(&o, TW_DDS_OPT_TAG, "", "--dds-tag: ''");
  refused(&o, TW_DDS_OPT_TRACE, "x\"y", "--dds-trace: 'x\"y'");
  refused(&o, TW_DDS_OPT_SECURITY, "/nonexistent/plant", "--security: cannot read '/nonexistent/plant/identity_ca.pem'");
  refused(&o, TW_DDS_OPT_SECURITY, "", "--security: ''");
  refused(&o, TW_DDS_OPT_SECURITY, "a&b", "--security: 'a&b'");
  refused(&o, 'x', "1", "no DDS option");
  assert_int_equal(o.domain_id, 3); /* nothing refused was applied */
  assert_string_equal(o.tag, "t");
  assert_null(o.config);
  assert_null(o.trace);
  assert_null(o.security);
}

static void domain_option_overrides_a_bad_environment(void **state)
{
  tw_dds_opts o;
  char err[256];
  (void)state;
  defaults_with(&o, "abc", "t");
  assert_string_equal(o.bad_domain_env, "abc");
  assert_int_equal(tw_dds_option(&o, TW_DDS_OPT_DOMAIN, "5", err, sizeof err), 0);
  assert_null(o.bad_domain_env);
  assert_int_equal(o.domain_id, 5);
}

/* A folder holding (empty) files named as an identity folder's, in dir. */
static void make_identity_folder(char *dir)
{
  char files[] = TW_DDS_SECURITY_FILES, path[512], *save = NULL;
  assert_non_null(mkdtemp(dir));
  for (char *f = strtok_r(files, " ", &save); f != NULL; f = strtok_r(NULL, " ", &save)) {
    FILE *fp;
    snprintf(path, sizeof path, "%s/%s", dir, f);
    assert_non_null(fp = fopen(path, "w"));
    fclose(fp);
  }
}

static void security_from_option_and_environment(void **state)
{
  tw_dds_opts o;
  char dir[] = "/tmp/tw_dds_opts.XXXXXX", path[512], err[512];
  (void)state;
  make_identity_folder(dir);
  setenv("TILTWIN_SECURITY", dir, 1);
  tw_dds_opts_default(&o);
  assert_string_equal(o.security, dir);
  unsetenv("TILTWIN_SECURITY");
  tw_dds_opts_default(&o);
  assert_null(o.security);
  assert_int_equal(tw_dds_option(&o, TW_DDS_OPT_SECURITY, dir, err, sizeof err), 0);
  assert_string_equal(o.security, dir);
  snprintf(path, sizeof path, "%s/permissions.p7s", dir); /* one file gone: refused, that file named */
  assert_int_equal(unlink(path), 0);
  assert_int_equal(tw_dds_option(&o, TW_DDS_OPT_SECURITY, dir, err, sizeof err), TWB_EINVAL);
  assert_non_null(strstr(err, path));
  assert_int_equal(tw_dds_security_check(dir, err, sizeof err), TWB_EINVAL);
  for (const char *f = TW_DDS_SECURITY_FILES; *f != '\0';) { /* clean up */
    size_t n = strcspn(f, " ");
    snprintf(path, sizeof path, "%s/%.*s", dir, (int)n, f);
    (void)unlink(path);
    f += n + (f[n] == ' ');
  }
  assert_int_equal(rmdir(dir), 0);
}

static void entries_drive_getopt_long(void **state)
{
  static const struct option table[] = {{"log", required_argument, NULL, 'l'}, TW_DDS_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  char *argv[] = {"prog", "--log", "a.jsonl", "--domain", "7", "--dds-tag=t2", "file", "--dds-trace", "tr", NULL};
  int argc = 9, c, seen_log = 0;
  tw_dds_opts o;
  char err[256];
  (void)state;
  defaults_with(&o, "", "");
  twb_cli_reset();
  while ((c = getopt_long(argc, argv, ":", table, NULL)) != -1) {
    if (c == 'l')
      seen_log = strcmp(optarg, "a.jsonl") == 0;
    else
      assert_int_equal(tw_dds_option(&o, c, optarg, err, sizeof err), 0);
  }
  assert_true(seen_log);
  assert_int_equal(o.domain_id, 7);
  assert_string_equal(o.tag, "t2");
  assert_string_equal(o.trace, "tr");
  assert_int_equal(optind, argc - 1);
  assert_string_equal(argv[optind], "file");
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(values_are_applied),
    cmocka_unit_test(bad_values_are_refused),
    cmocka_unit_test(domain_option_overrides_a_bad_environment),
    cmocka_unit_test(entries_drive_getopt_long),
    cmocka_unit_test(security_from_option_and_environment),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
