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

void twb_cli_reset(void)
{
  opterr = 0;
  optind = 0;
}

int twb_cli_option_error(int c, char *const argv[], char *err, size_t errlen)
{
  const char *arg = optind > 0 ? argv[optind - 1] : NULL;
  char what[64] = {'-', (char)optopt, '\0'};
  if (arg != NULL && strncmp(arg, "--", 2) == 0) /* a long option, named without its "=value" */
    snprintf(what, sizeof what, "%.*s", (int)strcspn(arg, "="), arg);
  else if (optopt == 0)
    snprintf(what, sizeof what, "%s", arg != NULL ? arg : "?");
  if (c == ':')
    snprintf(err, errlen, "option '%s' needs a value", what);
  else if (optopt != 0 && arg != NULL && strncmp(arg, "--", 2) == 0 && strchr(arg, '=') != NULL)
    snprintf(err, errlen, "option '%s' takes no value", what); /* getopt knew it: a flag given one */
  else
    snprintf(err, errlen, "unknown option '%s'", what);
  return TWB_CLI_BAD;
}

int twb_cli_bad_option(const char *prog, int c, char *const argv[])
{
  char err[128];
  twb_cli_option_error(c, argv, err, sizeof err);
  fprintf(stderr, "%s: %s\n", prog, err);
  return TWB_CLI_BAD;
}

int twb_cli_common(const char *prog, int c, char *const argv[], void (*usage)(FILE *))
{
  switch (c) {
  case '?':
  case ':': return twb_cli_bad_option(prog, c, argv);
  case TWB_CLI_OPT_HELP: usage(stdout); return 1;
  case TWB_CLI_OPT_VERSION: twb_cli_version(prog); return 1;
  default: return 0;
  }
}

int twb_cli_parse(const char *prog, int argc, char *argv[], const struct option *opts, void (*usage)(FILE *),
                  twb_cli_option_fn *apply, void *user, int *first)
{
  int c, rc;
  twb_cli_reset();
  while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
    if ((rc = twb_cli_common(prog, c, argv, usage)) != 0)
      return rc;
    if (apply == NULL || apply(user, c) != 0)
      return TWB_CLI_BAD;
  }
  if (first == NULL)
    return twb_cli_no_operands(prog, argc, argv);
  *first = optind;
  return 0;
}

int twb_cli_no_operands(const char *prog, int argc, char *const argv[])
{
  if (optind >= argc)
    return 0;
  fprintf(stderr, "%s: unexpected argument '%s' (see --help)\n", prog, argv[optind]);
  return TWB_CLI_BAD;
}

/* The sub-commands as "a|b|c" into buf. */
static void join_commands(const char *const cmds[], char *buf, size_t n)
{
  size_t used = 0;
  buf[0] = '\0';
  for (int k = 0; cmds[k] != NULL && used < n; k++)
    used += (size_t)snprintf(buf + used, n - used, "%s%s", k > 0 ? "|" : "", cmds[k]);
}

int twb_cli_subcommand(const char *prog, int argc, char *argv[], const char *const cmds[], void (*usage)(FILE *),
                       int *status)
{
  static const struct option top[] = {TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  char names[256];
  int c;
  for (int k = 0; argc > 1 && cmds[k] != NULL; k++)
    if (strcmp(argv[1], cmds[k]) == 0)
      return k;
  twb_cli_reset();
  if ((c = getopt_long(argc, argv, ":h", top, NULL)) != -1) {
    *status = twb_cli_common(prog, c, argv, usage) == 1 ? 0 : TWB_CLI_BAD;
    return -1;
  }
  *status = TWB_CLI_BAD;
  join_commands(cmds, names, sizeof names);
  if (optind < argc)
    fprintf(stderr, "%s: unknown sub-command '%s' (usage: %s %s ...; see --help)\n", prog, argv[optind], prog, names);
  else
    fprintf(stderr, "%s: no sub-command given (usage: %s %s ...; see --help)\n", prog, prog, names);
  return -1;
}

int twb_cli_number_err(const char *opt, const char *s, double lo, double hi, double *out, char *err, size_t errlen)
{
  char *end;
  double v;
  errno = 0;
  v = strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !(v >= lo && v <= hi)) {
    snprintf(err, errlen, "%s: '%s' is not a number in [%g, %g]", opt, s, lo, hi);
    return -1;
  }
  *out = v;
  return 0;
}

int twb_cli_whole_err(const char *opt, const char *s, long long lo, long long hi, long long *out, char *err,
                      size_t errlen)
{
  char *end;
  long long v;
  errno = 0;
  v = strtoll(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) {
    snprintf(err, errlen, "%s: '%s' is not a whole number in [%lld, %lld]", opt, s, lo, hi);
    return -1;
  }
  *out = v;
  return 0;
}

int twb_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi, double *out)
{
  char err[512];
  if (twb_cli_number_err(opt, s, lo, hi, out, err, sizeof err) != 0) {
    fprintf(stderr, "%s: %s\n", prog, err);
    return -1;
  }
  return 0;
}

int twb_cli_whole(const char *prog, const char *opt, const char *s, long long lo, long long hi, long long *out)
{
  char err[512];
  if (twb_cli_whole_err(opt, s, lo, hi, out, err, sizeof err) != 0) {
    fprintf(stderr, "%s: %s\n", prog, err);
    return -1;
  }
  return 0;
}
