/* twb_cli: option errors, numbers and the version for every tiltwin program. */
#include "twb_cli.h"

#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *twb_cli_version_string(void)
{
  return TILTWIN_VERSION;
}

void twb_cli_version(const char *prog)
{
  printf("%s %s\n", prog, TILTWIN_VERSION);
}

int twb_cli_bad_option(const char *prog, int c, char *const argv[])
{
  const char *arg = optind > 0 ? argv[optind - 1] : NULL;
  char what[64] = {'-', (char)optopt, '\0'};
  if (arg != NULL && strncmp(arg, "--", 2) == 0) /* a long option, named without its "=value" */
    snprintf(what, sizeof what, "%.*s", (int)strcspn(arg, "="), arg);
  else if (optopt == 0)
    snprintf(what, sizeof what, "%s", arg != NULL ? arg : "?");
  if (c == ':')
    fprintf(stderr, "%s: option '%s' needs a value\n", prog, what);
  else
    fprintf(stderr, "%s: unknown option '%s'\n", prog, what);
  return TWB_CLI_BAD;
}

int twb_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi, double *out)
{
  char *end;
  double v;
  errno = 0;
  v = strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !(v >= lo && v <= hi)) {
    fprintf(stderr, "%s: %s: '%s' is not a number in [%g, %g]\n", prog, opt, s, lo, hi);
    return -1;
  }
  *out = v;
  return 0;
}

int twb_cli_whole(const char *prog, const char *opt, const char *s, long long lo, long long hi, long long *out)
{
  char *end;
  long long v;
  errno = 0;
  v = strtoll(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) {
    fprintf(stderr, "%s: %s: '%s' is not a whole number in [%lld, %lld]\n", prog, opt, s, lo, hi);
    return -1;
  }
  *out = v;
  return 0;
}
