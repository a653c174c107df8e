/* twmon_config: the monitor's default thresholds and times, and their checks. */
#include "twmon_core.h"

#include <math.h>
#include <stdio.h>

twmon_config twmon_config_default(void)
{
  twmon_config c = {
    .monitor_id = 1,
    /* Margins of the config/chassis/ecolog570d.json machine (m = 18.1 t, CoM 1.77 m
     * from the side edge, docs/monitor.md) with its resultant 20 deg (warn) and
     * 25 deg (clear) of roll short of the edge: m g rho (1 - cos a), a rho sin(a) m g. */
    .dem_warn = 19.0e3,   /* J */
    .dem_clear = 29.0e3,  /* J */
    .fa_warn = 37.0e3,    /* N m */
    .fa_clear = 58.0e3,   /* N m */
    .warn_hold = 0.1,     /* 10 samples at 100 Hz: a one-sample spike is not a warning */
    .fa_hold = 0.5,       /* a roll period of the tyre mode (2.1 Hz): impulsive loads are not a warning */
    .warn_clear_hold = 2.0,
    .tip_horizon = 2.0,
    .tip_clear_hold = 1.0,
    .div_angle = 0.035,   /* 2 deg: 4 x a good IMU's dynamic roll error */
    .div_rate = 0.15,     /* rad/s */
    .div_time = 0.5,
    .div_clear_frac = 0.5,
    .div_clear_time = 1.0,
    .div_lead = 0.25,
    .div_tau = 0.5,       /* the tyre roll mode's (shorter) decay time: its 2-3.4 Hz ringing 7-10x weaker */
    .div_impact = 400.0,  /* 4 m/s^2 in a 10 ms sample: wheels striking or landing, not the machine's own
                             motion (docs/monitor.md, "Ground impacts") */
    .stale_plant = 0.1,   /* TW_QOS_STATE_DEADLINE_NS */
    .stale_twin = 0.2,    /* TW_QOS_ESTIMATE_DEADLINE_NS */
    .alert_keep = 1000,   /* the clears of a fleet-wide event of 1000 vehicles (bench/monitor's fleet) */
    .alert_keep_age = 3600.0, /* what an operator opening a dashboard wants of the last hour */
    .log_slack = 4096,    /* compaction at most every 4096 events: about 1 MB of log */
    .evict_after = 60.0,  /* a vehicle silent for a minute has left without saying so */
  };
  return c;
}

static int bad(char *err, size_t n, const char *opt, const char *problem)
{
  if (err != NULL)
    snprintf(err, n, "%s: %s", opt, problem);
  return TWB_EINVAL;
}

typedef struct range_rule {
  const char *opt;
  double v, lo, hi;
} range_rule;

int twmon_config_check(const twmon_config *c, char *err, size_t errlen)
{
  const range_rule r[] = {
    {"--dem-warn", c->dem_warn, -1e12, 1e12},      {"--dem-clear", c->dem_clear, -1e12, 1e12},
    {"--fa-warn", c->fa_warn, -1e12, 1e12},        {"--fa-clear", c->fa_clear, -1e12, 1e12},
    {"--warn-hold", c->warn_hold, 0, 3600},        {"--warn-clear-hold", c->warn_clear_hold, 0, 3600},
    {"--fa-hold", c->fa_hold, 0, 3600},
    {"--tip-horizon", c->tip_horizon, 0, 3600},    {"--tip-clear-hold", c->tip_clear_hold, 0, 3600},
    {"--div-angle", c->div_angle, 1e-6, 3.15},     {"--div-rate", c->div_rate, 1e-6, 100},
    {"--div-time", c->div_time, 0, 3600},          {"--div-clear-frac", c->div_clear_frac, 0, 1},
    {"--div-clear-time", c->div_clear_time, 0, 3600}, {"--div-lead", c->div_lead, 0, 60},
    {"--div-tau", c->div_tau, 0, 60},            {"--div-impact", c->div_impact, 0, 1e6},
    {"--stale-plant", c->stale_plant, 1e-3, 3600}, {"--stale-twin", c->stale_twin, 1e-3, 3600},
    {"--alert-keep", c->alert_keep, 0, TWMON_KEEP_MAX}, {"--alert-keep-age", c->alert_keep_age, 0, 3.2e7},
    {"--log-slack", c->log_slack, 0, TWMON_SLACK_MAX},
    {"--evict-after", c->evict_after, 1, 1e6},
  };
  for (size_t i = 0; i < sizeof r / sizeof r[0]; i++)
    if (!isfinite(r[i].v) || r[i].v < r[i].lo || r[i].v > r[i].hi)
      return bad(err, errlen, r[i].opt, "out of range");
  if (c->dem_clear < c->dem_warn)
    return bad(err, errlen, "--dem-clear", "must not be below --dem-warn");
  if (c->fa_clear < c->fa_warn)
    return bad(err, errlen, "--fa-clear", "must not be below --fa-warn");
  if (c->evict_after <= c->stale_plant || c->evict_after <= c->stale_twin)
    return bad(err, errlen, "--evict-after", "must be above --stale-plant and --stale-twin (a vehicle goes stale first)");
  return 0;
}
