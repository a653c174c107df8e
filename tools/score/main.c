/* tiltwin-score: runs scenarios through the plant, the twin's engine and the
 * monitor's core in one process (no DDS, simulated time) and prints, per
 * vehicle, what the alerts and the estimates got right against the truth. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <cjson/cJSON.h>

#include "twb_cli.h"
#include "tws_score.h"

#define PROG "tiltwin-score"

typedef struct opts {
  tws_opts run;
  int json;
} opts;

static void usage(FILE *f)
{
  fputs("usage: tiltwin-score SCENARIO [SCENARIO...] [--duration S] [--seed N] [--json]\n"
        "       tiltwin-score --help | --version\n"
        "Runs the scenarios beside each other on one simulated clock through the plant,\n"
        "the twin's engine and the monitor's core (default configurations) and prints per\n"
        "vehicle: alerts raised by kind; for a tip-over, when the CoM crossed the tilt axis,\n"
        "when it became inevitable (the true dynamic energy margin stayed negative from then),\n"
        "the lead of TIP_IMMINENT before the crossing and its predicted against the true time to tip,\n"
        "and of every estimate from then to the crossing, against its own remaining time;\n"
        "the share of samples with the same loaded wheels as the truth; the static margin\n"
        "error (rms, max) while the roll is below 45 deg. --json: one JSON object per vehicle\n"
        "and line.\n",
        f);
}

enum { OPT_DURATION = 256, OPT_SEED, OPT_JSON };

static const struct option OPTIONS[] = {
  TWB_CLI_LONG_OPTIONS,
  {"duration", required_argument, NULL, OPT_DURATION},
  {"seed", required_argument, NULL, OPT_SEED},
  {"json", no_argument, NULL, OPT_JSON},
  {NULL, 0, NULL, 0},
};

static int apply(void *user, int c)
{
  opts *o = user;
  long long seed;
  switch (c) {
  case OPT_DURATION: return twb_cli_number(PROG, "--duration", optarg, 0.01, 1e6, &o->run.duration);
  case OPT_SEED:
    if (twb_cli_whole(PROG, "--seed", optarg, 0, 9007199254740991LL, &seed) != 0)
      return -1;
    o->run.seed = (uint64_t)seed;
    o->run.have_seed = 1;
    return 0;
  case OPT_JSON: o->json = 1; return 0;
  default: return twb_cli_bad_option(PROG, c, NULL);
  }
}

/* NaN as JSON null. */
static void add_num(cJSON *o, const char *k, double x)
{
  if (isfinite(x))
    cJSON_AddNumberToObject(o, k, x);
  else
    cJSON_AddNullToObject(o, k);
}

static int print_json(const tws_vehicle *v)
{
  cJSON *o = cJSON_CreateObject(), *r = cJSON_AddObjectToObject(o, "raised");
  char *s;
  cJSON_AddNumberToObject(o, "vehicle", v->vehicle_id);
  cJSON_AddBoolToObject(o, "tipped", v->tipped);
  add_num(o, "tip_t_s", v->tip_t);
  add_num(o, "cross_t_s", v->cross_t);
  add_num(o, "inevitable_t_s", v->inevitable_t);
  add_num(o, "imminent_after_inevitable_s", tws_after_inevitable(v));
  add_num(o, "peak_tilt_rad", v->peak_tilt);
  for (int k = 0; k < TWMON_NKINDS; k++)
    cJSON_AddNumberToObject(r, twmon_kind_name(k), v->raised[k]);
  add_num(o, "imminent_t_s", v->first_raise_t[1]);
  add_num(o, "twin_over_barrier_t_s", v->over_t);
  add_num(o, "imminent_time_to_tip_s", v->imminent_ttt);
  add_num(o, "true_time_to_tip_s", tws_true_ttt(v));
  add_num(o, "lead_s", tws_lead(v));
  cJSON_AddNumberToObject(o, "alert_estimates", v->alert_n);
  cJSON_AddNumberToObject(o, "alert_tipping", v->alert_tips);
  cJSON_AddNumberToObject(o, "alert_time_to_tip_within_25pct", v->alert_within);
  add_num(o, "alert_time_to_tip_error_median", v->alert_err_median);
  add_num(o, "loaded_same_share", tws_loaded_share(v));
  add_num(o, "margin_rms_m", tws_margin_rms(v));
  add_num(o, "margin_max_m", v->margin_n ? v->margin_max : NAN);
  add_num(o, "margin_rms_same_wheels_m", tws_margin_rms_same(v));
  cJSON_AddNumberToObject(o, "loaded_differ_light_n", (double)v->light_n);
  add_num(o, "margin_light_share", tws_margin_light_share(v));
  cJSON_AddNumberToObject(o, "compared", (double)v->compared);
  if ((s = cJSON_PrintUnformatted(o)) == NULL) {
    cJSON_Delete(o);
    return -1;
  }
  puts(s);
  free(s);
  cJSON_Delete(o);
  return 0;
}

static void print_text(const tws_vehicle *v)
{
  printf("vehicle %u:", (unsigned)v->vehicle_id);
  for (int k = 0; k < TWMON_NKINDS; k++)
    printf(" %s %u", twmon_kind_name(k), (unsigned)v->raised[k]);
  printf("\n  ");
  if (v->tipped)
    printf("tipped over at %.3f s, inevitable from %.3f s, CoM over the axis at %.3f s;\n  TIP_IMMINENT first at "
           "%.3f s (%+.3f s after inevitable) predicting %.3f s (true %.3f s), lead %.3f s\n  ",
           v->tip_t, v->inevitable_t, v->cross_t, v->first_raise_t[1], tws_after_inevitable(v), v->imminent_ttt,
           tws_true_ttt(v), tws_lead(v));
  if (v->tipped && v->alert_n > 0)
    printf("from then to the crossing: %u estimates, %u predicting the tip, %u within 25 %% of the true\n"
           "  remaining time (median error %+.0f %%)\n  ",
           (unsigned)v->alert_n, (unsigned)v->alert_tips, (unsigned)v->alert_within, 100.0 * v->alert_err_median);
  if (!v->tipped)
    printf("no tip-over, largest tilt %.2f deg\n  ", v->peak_tilt * 57.29577951308232);
  printf("same loaded wheels %.1f %% of %llu samples; static margin error rms %.4f m (%.4f m where the loaded\n"
         "  wheels are the same), max %.4f m; %llu samples differ only by wheels lighter than the twin's threshold\n"
         "  (%.0f %% of the squared margin error)\n",
         100.0 * tws_loaded_share(v), (unsigned long long)v->compared, tws_margin_rms(v), tws_margin_rms_same(v),
         v->margin_n ? v->margin_max : NAN, (unsigned long long)v->light_n, 100.0 * tws_margin_light_share(v));
}

int main(int argc, char *argv[])
{
  opts o = {0};
  tws_result r;
  char err[512];
  int first, rc = twb_cli_parse(PROG, argc, argv, OPTIONS, usage, apply, &o, &first);
  if (rc != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if (first >= argc) {
    fprintf(stderr, PROG ": no scenario given (see --help)\n");
    return TWB_CLI_BAD;
  }
  o.run.scenarios = (const char *const *)(argv + first);
  o.run.n_scenarios = argc - first;
  rc = tws_run(&o.run, &r, err, sizeof err);
  if (rc != 0) {
    fprintf(stderr, PROG ": %s\n", err);
    tws_result_free(&r);
    return rc == 2 ? TWB_CLI_BAD : 1;
  }
  for (size_t i = 0; i < r.n; i++)
    if (o.json ? print_json(&r.v[i]) != 0 : (print_text(&r.v[i]), 0))
      rc = 1;
  if (!o.json)
    printf("%.3f s simulated, %llu estimates, %llu samples rejected, %llu model errors\n", r.sim_time,
           (unsigned long long)r.estimates, (unsigned long long)r.rejected, (unsigned long long)r.model_errors);
  tws_result_free(&r);
  return rc;
}
