/* twb_cli: command-line number parsing shared by the tiltwin programs. */
#include "twb_cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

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
