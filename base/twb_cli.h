/* twb_cli: the command-line conventions every tiltwin program shares, so a
 * bad option or value gets the same one-line error everywhere. Programs parse
 * with getopt_long (optstring starting with ':' and opterr = 0, so these
 * functions say what went wrong); --help prints usage on stdout and exits 0;
 * --version prints the project version and exits 0; a bad option or value
 * exits 2. */
#ifndef TWB_CLI_H
#define TWB_CLI_H

#include <stdio.h>

/* The exit status for a bad option, value, argument or input file. */
#define TWB_CLI_BAD 2

/* The project version (CMake's project version), "0.1.0". */
const char *twb_cli_version_string(void);

/* Prints "prog VERSION" on stdout. */
void twb_cli_version(const char *prog);

/* Says on stderr, in one line, why getopt_long returned c ('?' or ':'):
 * "prog: unknown option 'X'" or "prog: option 'X' needs a value", with X
 * taken from argv[optind - 1] or optopt. Returns TWB_CLI_BAD. */
int twb_cli_bad_option(const char *prog, int c, char *const argv[]);

/* Parses s, the value of option opt, as a number in [lo, hi] into *out.
 * Returns 0, or -1 after printing "prog: opt: 's' is not a number in
 * [lo, hi]" on stderr (*out untouched). */
int twb_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi, double *out);

/* As twb_cli_number for a whole number ("1.5", "abc", "1e3x" are refused:
 * "prog: opt: 's' is not a whole number in [lo, hi]"). */
int twb_cli_whole(const char *prog, const char *opt, const char *s, long long lo, long long hi, long long *out);

#endif
