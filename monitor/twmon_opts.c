/* twmon_opts: tiltwin-monitor option parsing. */
#include "twmon_opts.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "twb_cli.h"
#include "twb_error.h"

#define NUM_MAX 24 /* room in the table of number options */

enum { OPT_LOG = 'l', OPT_MONITOR_ID = 'm', OPT_JSON = 'j', OPT_VIEW = 'v', OPT_NO_VIEW = 'n', OPT_VALIDATE = 'a',
       OPT_ALERT_KEEP = 'k', OPT_LOG_SLACK = 's', OPT_HTTP = 'H', OPT_WEB_DIR = 'W', OPT_SHARD = 0x1f0,
       OPT_NUM = 0x200 /* + index into the number options */ };

static const struct option fixed_options[] = {
  {"log", required_argument, NULL, OPT_LOG},     {"monitor-id", required_argument, NULL, OPT_MONITOR_ID},
  {"json", no_argument, NULL, OPT_JSON},         {"view", no_argument, NULL, OPT_VIEW},
  {"no-view", no_argument, NULL, OPT_NO_VIEW},   {"validate", no_argument, NULL, OPT_VALIDATE},
  {"alert-keep", required_argument, NULL, OPT_ALERT_KEEP}, {"log-slack", required_argument, NULL, OPT_LOG_SLACK},
  {"http", required_argument, NULL, OPT_HTTP},   {"web-dir", required_argument, NULL, OPT_WEB_DIR},
  {"shard", required_argument, NULL, OPT_SHARD},
  TWB_CLI_LONG_OPTIONS,                          TW_DDS_LONG_OPTIONS};
#define N_FIXED (sizeof fixed_options / sizeof fixed_options[0])

typedef struct num_opt {
  const char *name; /* "--dem-warn" */
  double *dst;
} num_opt;

static int fail(char *err, size_t n, const char *opt, const char *problem)
{
  snprintf(err, n, "%s: %s", opt, problem);
  return TWB_EINVAL;
}

/* Number options (thresholds, --duration): name -> field of o. */
static size_t num_opts(twmon_opts *o, num_opt *t)
{
  twmon_config *c = &o->cfg;
  const num_opt all[] = {
    {"--dem-warn", &c->dem_warn},         {"--dem-clear", &c->dem_clear},
    {"--fa-warn", &c->fa_warn},           {"--fa-clear", &c->fa_clear},
    {"--warn-hold", &c->warn_hold},       {"--warn-clear-hold", &c->warn_clear_hold},
    {"--fa-hold", &c->fa_hold},
    {"--tip-horizon", &c->tip_horizon},   {"--tip-clear-hold", &c->tip_clear_hold},
    {"--div-angle", &c->div_angle},       {"--div-rate", &c->div_rate},
    {"--div-time", &c->div_time},         {"--div-clear-frac", &c->div_clear_frac},
    {"--div-clear-time", &c->div_clear_time}, {"--div-lead", &c->div_lead},
    {"--div-tau", &c->div_tau},           {"--div-impact", &c->div_impact},
    {"--stale-plant", &c->stale_plant},   {"--stale-twin", &c->stale_twin},
    {"--alert-keep-age", &c->alert_keep_age},
    {"--evict-after", &c->evict_after},   {"--duration", &o->duration},
  };
  _Static_assert(sizeof all / sizeof all[0] <= NUM_MAX, "NUM_MAX too small");
  memcpy(t, all, sizeof all);
  return sizeof all / sizeof all[0];
}

/* getopt_long's table: the number options (OPT_NUM + index), then the
 * fixed ones, then the terminating entry. */
static void long_options(const num_opt *num, size_t nn, struct option *table)
{
  for (size_t k = 0; k < nn; k++)
    table[k] = (struct option){num[k].name + 2, required_argument, NULL, OPT_NUM + (int)k};
  memcpy(table + nn, fixed_options, sizeof fixed_options);
  table[nn + N_FIXED] = (struct option){NULL, 0, NULL, 0};
}

/* A number option's value: finite, within the widest range any threshold
 * allows (twmon_config_check checks each one's own). */
static int parse_number(const num_opt *opt, char *err, size_t n)
{
  return twb_cli_number_err(opt->name, optarg, -1e12, 1e12, opt->dst, err, n) == 0 ? 0 : TWB_EINVAL;
}

/* A whole-number option's value in [0, hi] into *dst. */
static int parse_whole(const char *name, long long hi, uint32_t *dst, char *err, size_t n)
{
  long long v;
  if (twb_cli_whole_err(name, optarg, 0, hi, &v, err, n) != 0)
    return TWB_EINVAL;
  *dst = (uint32_t)v;
  return 0;
}

/* Applies the option getopt_long returned as c; 0 or TWB_EINVAL. */
static int apply(twmon_opts *o, int c, const num_opt *num, size_t nn, char **argv, char *err, size_t n)
{
  switch (c) {
  case '?':
  case ':':
    twb_cli_option_error(c, argv, err, n);
    return TWB_EINVAL;
  case OPT_JSON: o->json = true; return 0;
  case OPT_VIEW: o->view = true; return 0;
  case OPT_NO_VIEW: o->no_view = true; return 0;
  case OPT_VALIDATE: o->validate = true; return 0;
  case TWB_CLI_OPT_HELP: o->help = true; return 0;
  case TWB_CLI_OPT_VERSION: o->version = true; return 0;
  case OPT_MONITOR_ID: return parse_whole("--monitor-id", 4294967295LL, &o->cfg.monitor_id, err, n);
  case OPT_ALERT_KEEP: return parse_whole("--alert-keep", TWMON_KEEP_MAX, &o->cfg.alert_keep, err, n);
  case OPT_LOG_SLACK: return parse_whole("--log-slack", TWMON_SLACK_MAX, &o->cfg.log_slack, err, n);
  case OPT_HTTP:
    o->http = optarg;
    return optarg[0] != '\0' ? 0 : fail(err, n, "--http", "empty address (ADDR:PORT or PORT)");
  case OPT_WEB_DIR:
    o->web_dir = optarg;
    return optarg[0] != '\0' ? 0 : fail(err, n, "--web-dir", "empty path");
  case OPT_SHARD: return tw_shard_parse(optarg, &o->cfg.shard, err, n);
  case OPT_LOG:
    o->log = optarg;
    return optarg[0] != '\0' ? 0 : fail(err, n, "--log", "empty path");
  default:
    if (c >= OPT_NUM && (size_t)(c - OPT_NUM) < nn)
      return parse_number(&num[c - OPT_NUM], err, n);
    return tw_dds_option(&o->dds, c, optarg, err, n);
  }
}

int twmon_opts_parse(twmon_opts *o, int argc, char **argv, char *err, size_t errlen)
{
  num_opt num[NUM_MAX];
  struct option table[NUM_MAX + N_FIXED + 1];
  size_t nn;
  int c;
  memset(o, 0, sizeof *o);
  tw_dds_opts_default(&o->dds);
  o->log = "tiltwin-alerts.jsonl";
  o->cfg = twmon_config_default();
  nn = num_opts(o, num);
  long_options(num, nn, table);
  twb_cli_reset();
  while ((c = getopt_long(argc, argv, ":h", table, NULL)) != -1)
    if (apply(o, c, num, nn, argv, err, errlen) != 0)
      return TWB_EINVAL;
  if (optind < argc) {
    snprintf(err, errlen, "unexpected argument '%s' (see --help)", argv[optind]);
    return TWB_EINVAL;
  }
  if (o->help || o->version)
    return 0;
  if (o->duration < 0.0)
    return fail(err, errlen, "--duration", "negative");
  if (o->view && o->no_view)
    return fail(err, errlen, "--view", "conflicts with --no-view");
  return twmon_config_check(&o->cfg, err, errlen);
}

const char *twmon_usage(void)
{
  return "usage: tiltwin-monitor [DDS options] [--log FILE] [--monitor-id N] [--shard K/N] [--duration S]\n"
         "                       [--json] [--view | --no-view] [--validate] [thresholds]\n"
         "                       [--alert-keep N] [--alert-keep-age S] [--log-slack N]\n"
         "                       [--http [ADDR:]PORT] [--web-dir DIR]\n"
         "       tiltwin-monitor --help | --version\n"
         "  --log FILE          alert log, JSON lines, fsync'ed (default tiltwin-alerts.jsonl)\n"
         "  --monitor-id N      id written into every alert (default 1)\n"
         "  --shard K/N         only the vehicles of twin shard K of N: their states, and the estimates\n"
         "                      of that shard's twins (same N; default: every vehicle, every twin)\n"
         "  --duration S        stop after S s (default 0: until SIGINT/SIGTERM)\n"
         "  --json              print every alert event as a JSON line on stdout\n"
         "  --view / --no-view  console view at 2 Hz (default: when stdout is a tty)\n"
         "  --validate          also read PlantTruth; report tilt-axis and margin errors\n"
         "  --http [ADDR:]PORT  serve /metrics, /api/ and the live view / (off by default;\n"
         "                      ADDR 127.0.0.1 unless given, * for all; port 0: any free one)\n"
         "  --web-dir DIR       the live view's files (default: the installed or source ones)\n"
         "thresholds (defaults in docs/monitor.md):\n"
         "  --dem-warn J --dem-clear J       dynamic energy margin, TIP_WARNING (19e3, 29e3)\n"
         "  --fa-warn Nm --fa-clear Nm       force-angle measure, TIP_WARNING (37e3, 58e3)\n"
         "  --warn-hold S --fa-hold S --warn-clear-hold S  energy / force-angle raise, clear (0.1, 0.5, 2)\n"
         "  --tip-horizon S --tip-clear-hold S  TIP_IMMINENT (2, 1)\n"
         "  --div-angle RAD --div-rate RAD/S    DIVERGENCE residual thresholds (0.035, 0.15)\n"
         "  --div-time S --div-clear-time S --div-clear-frac F --div-lead S  (0.5, 1, 0.5, 0.25)\n"
         "  --div-tau S                         low-pass time constant of the residuals (0.5; 0: raw)\n"
         "  --div-impact M/S^3                  ground impact: specific-force jerk that restarts the tilt\n"
         "                                      residual (400; 0: never)\n"
         "  --stale-plant S --stale-twin S      STALE sweep ages (0.1, 0.2)\n"
         "  --evict-after S                     forget a vehicle silent this long, alerts cleared (60)\n"
         "cleared alerts kept on the Alert topic and in the log (docs/monitor.md):\n"
         "  --alert-keep N --alert-keep-age S   the last N cleared, each for S s after its clear (1000, 3600)\n"
         "  --log-slack N                       compact the log beyond N lines more than it keeps (4096)\n"
         "SIGINT/SIGTERM: clean exit 0; SIGUSR1: print the summary.\n";
}
