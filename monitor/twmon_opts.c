/* twmon_opts: tiltwin-monitor option parsing. */
#include "twmon_opts.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct num_opt {
  const char *name;
  double *dst;
} num_opt;

static int fail(char *err, size_t n, const char *opt, const char *problem)
{
  snprintf(err, n, "%s: %s", opt, problem);
  return TWB_EINVAL;
}

/* Value after argv[*i], or NULL (message in err). */
static const char *value_of(int argc, char **argv, int *i, char *err, size_t n)
{
  if (*i + 1 >= argc) {
    fail(err, n, argv[*i], "missing value");
    return NULL;
  }
  return argv[++*i];
}

static int parse_double(const char *opt, const char *s, double *out, char *err, size_t n)
{
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || errno != 0 || !isfinite(v))
    return fail(err, n, opt, "not a finite number");
  *out = v;
  return 0;
}

static int parse_u32(const char *opt, const char *s, uint32_t *out, char *err, size_t n)
{
  char *end;
  errno = 0;
  unsigned long long v = strtoull(s, &end, 10);
  if (end == s || *end != '\0' || errno != 0 || v > 0xffffffffull || s[0] == '-')
    return fail(err, n, opt, "not an integer in 0..4294967295");
  *out = (uint32_t)v;
  return 0;
}

/* Threshold options: name -> field. */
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
    {"--div-tau", &c->div_tau},
    {"--stale-plant", &c->stale_plant},   {"--stale-twin", &c->stale_twin},
    {"--duration", &o->duration},
  };
  memcpy(t, all, sizeof all);
  return sizeof all / sizeof all[0];
}

static int parse_flag(twmon_opts *o, const char *a)
{
  bool *dst = NULL;
  if (strcmp(a, "--json") == 0)
    dst = &o->json;
  else if (strcmp(a, "--view") == 0)
    dst = &o->view;
  else if (strcmp(a, "--no-view") == 0)
    dst = &o->no_view;
  else if (strcmp(a, "--validate") == 0)
    dst = &o->validate;
  else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0)
    dst = &o->help;
  if (dst == NULL)
    return 0;
  *dst = true;
  return 1;
}

/* One option at argv[*i]; 0 ok, TWB_EINVAL otherwise. */
static int parse_one(twmon_opts *o, int argc, char **argv, int *i, char *err, size_t n)
{
  const char *a = argv[*i], *val;
  num_opt t[24];
  size_t nt = num_opts(o, t);
  int rc = tw_dds_parse_arg(&o->dds, argc, argv, i, err, n);
  if (rc != 0)
    return rc > 0 ? 0 : TWB_EINVAL;
  if (parse_flag(o, a))
    return 0;
  if (strcmp(a, "--log") == 0 || strcmp(a, "--monitor-id") == 0) {
    if ((val = value_of(argc, argv, i, err, n)) == NULL)
      return TWB_EINVAL;
    if (a[2] == 'l') {
      o->log = val;
      return val[0] ? 0 : fail(err, n, a, "empty path");
    }
    return parse_u32(a, val, &o->cfg.monitor_id, err, n);
  }
  for (size_t k = 0; k < nt; k++) {
    if (strcmp(a, t[k].name) != 0)
      continue;
    if ((val = value_of(argc, argv, i, err, n)) == NULL)
      return TWB_EINVAL;
    return parse_double(a, val, t[k].dst, err, n);
  }
  return fail(err, n, a, "unknown option (see --help)");
}

int twmon_opts_parse(twmon_opts *o, int argc, char **argv, char *err, size_t errlen)
{
  memset(o, 0, sizeof *o);
  tw_dds_opts_default(&o->dds);
  o->log = "tiltwin-alerts.jsonl";
  o->cfg = twmon_config_default();
  for (int i = 1; i < argc; i++)
    if (parse_one(o, argc, argv, &i, err, errlen) != 0)
      return TWB_EINVAL;
  if (o->help)
    return 0;
  if (o->duration < 0.0)
    return fail(err, errlen, "--duration", "negative");
  if (o->view && o->no_view)
    return fail(err, errlen, "--view", "conflicts with --no-view");
  return twmon_config_check(&o->cfg, err, errlen);
}

const char *twmon_usage(void)
{
  return "usage: tiltwin-monitor [DDS options] [--log FILE] [--monitor-id N] [--duration S]\n"
         "                       [--json] [--view | --no-view] [--validate] [thresholds]\n"
         "  --log FILE          alert log, JSON lines, fsync'ed (default tiltwin-alerts.jsonl)\n"
         "  --monitor-id N      id written into every alert (default 1)\n"
         "  --duration S        stop after S s (default 0: until SIGINT/SIGTERM)\n"
         "  --json              print every alert event as a JSON line on stdout\n"
         "  --view / --no-view  console view at 2 Hz (default: when stdout is a tty)\n"
         "  --validate          also read PlantTruth; report tilt-axis and margin errors\n"
         "thresholds (defaults in docs/monitor.md):\n"
         "  --dem-warn J --dem-clear J       dynamic energy margin, TIP_WARNING (19e3, 29e3)\n"
         "  --fa-warn Nm --fa-clear Nm       force-angle measure, TIP_WARNING (37e3, 58e3)\n"
         "  --warn-hold S --fa-hold S --warn-clear-hold S  energy / force-angle raise, clear (0.1, 0.5, 2)\n"
         "  --tip-horizon S --tip-clear-hold S  TIP_IMMINENT (2, 1)\n"
         "  --div-angle RAD --div-rate RAD/S    DIVERGENCE residual thresholds (0.035, 0.15)\n"
         "  --div-time S --div-clear-time S --div-clear-frac F --div-lead S  (0.5, 1, 0.5, 0.25)\n"
         "  --div-tau S                         low-pass time constant of the residuals (0.5; 0: raw)\n"
         "  --stale-plant S --stale-twin S      STALE sweep ages (0.1, 0.2)\n"
         "SIGINT/SIGTERM: clean exit 0; SIGUSR1: print the summary.\n";
}
