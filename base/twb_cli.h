/* twb_cli: the command-line conventions every tiltwin program shares, so a
 * bad option or value gets the same one-line error everywhere. Programs parse
 * with getopt_long (optstring starting with ':' and opterr = 0, so these
 * functions say what went wrong); --help prints usage on stdout and exits 0;
 * --version prints the project version and exits 0; a bad option or value
 * exits 2. */
#ifndef TWB_CLI_H
#define TWB_CLI_H

#include <getopt.h>
#include <stddef.h>
#include <stdio.h>

/* The exit status for a bad option, value, argument or input file. */
#define TWB_CLI_BAD 2

/* getopt_long codes of --help (also -h, with 'h' in the optstring) and
 * --version, and their entries for a program's table (its own options take
 * other codes). */
enum { TWB_CLI_OPT_HELP = 'h', TWB_CLI_OPT_VERSION = 'V' };
#define TWB_CLI_LONG_OPTIONS                            \
  {"help", no_argument, NULL, TWB_CLI_OPT_HELP},        \
  {"version", no_argument, NULL, TWB_CLI_OPT_VERSION}

/* The project version (CMake's project version), "0.1.0". */
const char *twb_cli_version_string(void);

/* Prints "prog VERSION" on stdout. */
void twb_cli_version(const char *prog);

/* Prepares getopt_long for a fresh argv: opterr = 0 (the functions below
 * report errors) and a full restart of its scan (optind = 0, which glibc and
 * musl take as a reset), so that a parser may run more than once in a process. */
void twb_cli_reset(void);

/* Says on stderr, in one line, why getopt_long returned c ('?' or ':'):
 * "prog: unknown option 'X'" or "prog: option 'X' needs a value", with X
 * taken from argv[optind - 1] or optopt. Returns TWB_CLI_BAD. */
int twb_cli_bad_option(const char *prog, int c, char *const argv[]);

/* What every getopt_long loop does alike with what getopt_long returned
 * as c: '?' and ':' (twb_cli_bad_option: returns TWB_CLI_BAD), --help
 * (usage(stdout)) and --version (twb_cli_version: returns 1, the program
 * then exits 0). Returns 0 for any other c: the program's own option. */
int twb_cli_common(const char *prog, int c, char *const argv[], void (*usage)(FILE *));

/* A program's own option, as getopt_long returned it in c (its value in
 * optarg). Returns 0, or nonzero after one line on stderr. */
typedef int twb_cli_option_fn(void *user, int c);

/* The getopt_long loop of every program: twb_cli_reset, then every option
 * of argv (argv[0] the program or its sub-command) in opts through
 * twb_cli_common (--help, --version, bad options) or apply(user, c) (may be
 * NULL when opts has no options of the program's own). Returns 0 to go on,
 * with the operands, in their order, at argv[*first..argc-1]; first NULL:
 * the program takes none and any left is refused (twb_cli_no_operands).
 * Returns 1 after --help or --version (the program then exits 0), or
 * TWB_CLI_BAD after one line on stderr. */
int twb_cli_parse(const char *prog, int argc, char *argv[], const struct option *opts, void (*usage)(FILE *),
                  twb_cli_option_fn *apply, void *user, int *first);

/* After getopt_long's loop, for a program that takes no operands: returns 0
 * when none is left (argv[optind..argc-1]), else TWB_CLI_BAD after
 * "prog: unexpected argument 'X' (see --help)" on stderr. */
int twb_cli_no_operands(const char *prog, int argc, char *const argv[]);

/* As twb_cli_bad_option, for parsers whose caller prints: writes the reason
 * without "prog: " ("unknown option 'X'", ...) into err. Returns TWB_CLI_BAD. */
int twb_cli_option_error(int c, char *const argv[], char *err, size_t errlen);

/* The top level of a program with sub-commands ("prog CMD [ARGS...]"):
 * returns the index of argv[1] in cmds (NULL-terminated). Otherwise answers
 * the command line itself and returns -1 with the exit status in *status:
 * 0 after --help (usage(stdout)) or --version, TWB_CLI_BAD after one line on
 * stderr for a bad option or a missing or unknown sub-command. The caller
 * parses the sub-command's options from argv + 1. */
int twb_cli_subcommand(const char *prog, int argc, char *argv[], const char *const cmds[], void (*usage)(FILE *),
                       int *status);

/* Parses s, the value of option opt, as a number in [lo, hi] into *out.
 * Returns 0, or -1 after printing "prog: opt: 's' is not a number in
 * [lo, hi]" on stderr (*out untouched). */
int twb_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi, double *out);

/* As twb_cli_number for a whole number ("1.5", "abc", "1e3x" are refused:
 * "prog: opt: 's' is not a whole number in [lo, hi]"). */
int twb_cli_whole(const char *prog, const char *opt, const char *s, long long lo, long long hi, long long *out);

/* As twb_cli_number and twb_cli_whole, for parsers whose caller prints: the
 * reason without "prog: " goes into err. Return 0, or -1 (*out untouched). */
int twb_cli_number_err(const char *opt, const char *s, double lo, double hi, double *out, char *err, size_t errlen);
int twb_cli_whole_err(const char *opt, const char *s, long long lo, long long hi, long long *out, char *err,
                      size_t errlen);

#endif
