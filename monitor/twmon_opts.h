/* twmon_opts: tiltwin-monitor's command line, parsed into plain values. */
#ifndef TWMON_OPTS_H
#define TWMON_OPTS_H

#include <stdbool.h>
#include <stddef.h>

#include "tw_dds.h"
#include "twmon_core.h"

typedef struct twmon_opts {
  tw_dds_opts dds;     /* --domain, --dds-config, --dds-tag, --dds-trace */
  const char *log;     /* --log FILE, alert log path (default tiltwin-alerts.jsonl) */
  twmon_config cfg;    /* --monitor-id, thresholds, --alert-keep, --alert-keep-age, --log-slack */
  double duration;     /* s, --duration; 0: until SIGINT/SIGTERM */
  bool json;           /* --json: alerts as JSON lines on stdout */
  bool view;           /* --view: console view even when stdout is not a tty */
  bool no_view;        /* --no-view: never the console view */
  bool validate;       /* --validate: read PlantTruth and report estimate errors */
  const char *http;    /* --http [ADDR:]PORT: serve metrics, API and live view; NULL: off */
  const char *web_dir; /* --web-dir DIR: the live view's files; NULL: the default */
  bool help;           /* --help */
  bool version;        /* --version */
} twmon_opts;

/* Defaults, then argv (getopt_long: it may reorder argv and uses optind;
 * any number of calls per process). Returns 0 (with help or version set,
 * the values are not checked), or TWB_EINVAL with a one-line message naming
 * the option and problem in err. */
int twmon_opts_parse(twmon_opts *o, int argc, char **argv, char *err, size_t errlen);

/* Usage text (static storage). */
const char *twmon_usage(void);

#endif
