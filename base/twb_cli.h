/* twb_cli: the command-line number parsing every tiltwin program shares, so
 * a bad value gets the same one-line error everywhere. */
#ifndef TWB_CLI_H
#define TWB_CLI_H

/* Parses s, the value of option opt, as a number in [lo, hi] into *out.
 * Returns 0, or -1 after printing "prog: opt: 's' is not a number in
 * [lo, hi]" on stderr (*out untouched). */
int twb_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi, double *out);

#endif
