/* trp_json: reproduce.json: every number of the run, with the definitions
 * and the paper's numbers (objects paper, keys paper_*). */
#include <math.h>
#include <stdio.h>

#include <cjson/cJSON.h>

#include "trp_internal.h"

/* Adds a number, or null when it is not finite. */
static void add_num(cJSON *o, const char *k, double v)
{
  if (isfinite(v))
    cJSON_AddNumberToObject(o, k, v);
  else
    cJSON_AddNullToObject(o, k);
}

static const char *side_name(int side)
{
  return side > 0 ? "left" : "right";
}

static cJSON *plant_json(const trp_row *r)
{
  const trp_plant_result *p = r->plant;
  cJSON *o = cJSON_CreateObject(), *ic;
  add_num(o, "duration_s", p->duration);
  add_num(o, "contact_s", p->t_contact);
  add_num(o, "start_s", p->x.t_start);
  add_num(o, "start_tilt_deg", -p->sc.tilting_side * p->x.start_tilt / TWB_RAD_PER_DEG);
  add_num(o, "start_rate_dps", p->x.w0 / TWB_RAD_PER_DEG);
  ic = cJSON_AddArrayToObject(o, "start_in_contact");
  for (int k = 0; k < 4; k++)
    cJSON_AddItemToArray(ic, cJSON_CreateBool(p->start_contact[k]));
  add_num(o, "peak_s", p->x.t_peak);
  add_num(o, "peak_tilt_deg", trp__plant_peak_signed(r));
  add_num(o, "avg_accel_dps2", trp__plant_accel(r));
  add_num(o, "run_peak_tilt_deg", -p->sc.tilting_side * p->run_peak / TWB_RAD_PER_DEG);
  add_num(o, "tipover_deg", p->sc.tipover_angle / TWB_RAD_PER_DEG);
  cJSON_AddBoolToObject(o, "tipped", p->tipped);
  cJSON_AddNumberToObject(o, "twin_scan_samples", p->scan_n);
  cJSON_AddNumberToObject(o, "twin_scan_tracking", p->scan_tracking);
  cJSON_AddNumberToObject(o, "twin_scan_stance", p->scan_stance);
  return o;
}

static cJSON *model_json(const trp_row *r, int m)
{
  const trp_model_result *x = &r->model[m];
  cJSON *o = cJSON_CreateObject(), *a;
  cJSON_AddStringToObject(o, "method", m == 1 ? "fixed_0.1s" : m == TRP_TYRES ? "free_body_on_tyres_cvode" : "cvode");
  if (m == TRP_TYRES) {
    cJSON_AddBoolToObject(o, "tracks_excursion", x->tracks);
  } else {
    a = cJSON_AddArrayToObject(o, "edge_wheels");
    cJSON_AddItemToArray(a, cJSON_CreateNumber(x->edge[0]));
    cJSON_AddItemToArray(a, cJSON_CreateNumber(x->edge[1]));
  }
  cJSON_AddStringToObject(o, "side", x->roll_sign < 0 ? "left" : x->roll_sign > 0 ? "right" : "none");
  add_num(o, "start_tilt_deg", x->tilt0 / TWB_RAD_PER_DEG);
  add_num(o, "start_rate_dps", x->rate0 / TWB_RAD_PER_DEG);
  add_num(o, "peak_tilt_deg", trp__model_peak_signed(r, m));
  if (m == TRP_TWIN) {
    cJSON *ic = cJSON_AddArrayToObject(o, "in_contact_estimated");
    for (int k = 0; k < 4; k++)
      cJSON_AddItemToArray(ic, cJSON_CreateBool(x->in_contact[k]));
    cJSON_AddBoolToObject(o, "tracks_excursion", x->tracks);
    add_num(o, "engine_peak_tilt_field_deg", x->stance_peak / TWB_RAD_PER_DEG);
  }
  add_num(o, "time_to_peak_s", x->t_peak);
  add_num(o, "avg_accel_dps2", trp__model_accel(r, m));
  cJSON_AddBoolToObject(o, "tips_over", x->tips);
  a = cJSON_AddArrayToObject(o, "leg_accel_dps2");
  for (int k = 0; k < 4; k++)
    cJSON_AddItemToArray(a, cJSON_CreateNumber(x->leg_acc[k] / TWB_RAD_PER_DEG));
  add_num(o, "steer_accel_dps2", x->steer_acc / TWB_RAD_PER_DEG);
  return o;
}

static cJSON *paper_json(const trp_situation *s)
{
  cJSON *o = cJSON_CreateObject();
  add_num(o, "adams_peak_tilt_deg", s->adams_peak.v);
  add_num(o, "adams_avg_accel_dps2", s->adams_accel.v);
  add_num(o, "calc_peak_tilt_deg", s->calc_peak.v);
  add_num(o, "calc_avg_accel_dps2", s->calc_accel.v);
  if (!isnan(s->adams_change.v)) {
    add_num(o, "adams_change_pct", s->adams_change.v);
    add_num(o, "calc_change_pct", s->calc_change.v);
  }
  return o;
}

static cJSON *row_json(const trp_row *rows, const trp_row *r)
{
  cJSON *o = cJSON_CreateObject();
  double ch[TRP_NCHANGE];
  cJSON_AddNumberToObject(o, "series", r->sit->series);
  cJSON_AddStringToObject(o, "name", r->sit->name);
  cJSON_AddStringToObject(o, "paper_wording", r->sit->wording);
  cJSON_AddStringToObject(o, "scenario", r->plant->sc.path);
  cJSON_AddStringToObject(o, "tilting_side", side_name(r->plant->sc.tilting_side));
  cJSON_AddItemToObject(o, "plant", plant_json(r));
  for (int m = 0; m < TRP_NMODEL; m++)
    cJSON_AddItemToObject(o, trp__method_key[m], model_json(r, m));
  if (!isnan(r->sit->adams_change.v)) {
    cJSON *c = cJSON_AddObjectToObject(o, "change_pct");
    trp__row_changes(rows, r, ch);
    add_num(c, "plant", ch[0]);
    for (int m = 0; m < TRP_NMODEL; m++)
      add_num(c, trp__method_key[m], ch[1 + m]);
  }
  cJSON_AddItemToObject(o, "paper", paper_json(r->sit));
  return o;
}

static cJSON *series_json(const trp_row *rows)
{
  cJSON *a = cJSON_CreateArray();
  for (int s = 1; s <= TRP_NSERIES; s++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "series", s);
    for (int m = 0; m < TRP_NMODEL; m++) {
      char k[64];
      snprintf(k, sizeof k, "%s_mean_abs_change_error_pct", trp__method_key[m]);
      add_num(o, k, trp__series_error(rows, s, m));
    }
    add_num(o, "paper_calc_vs_adams_mean_abs_change_error_pct", trp__paper_series_error[s - 1].v);
    cJSON_AddItemToArray(a, o);
  }
  return a;
}

static cJSON *findings_json(const trp_row *rows)
{
  cJSON *o = cJSON_CreateObject(), *a = cJSON_AddArrayToObject(o, "adjustments"), *l;
  trp_verdict v[TRP_NVERDICT];
  for (int i = 0; i < TRP_NSIT; i++) {
    cJSON *e;
    if (isnan(rows[i].sit->adams_change.v))
      continue;
    trp__row_verdicts(rows, &rows[i], v);
    e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "situation", rows[i].sit->name);
    for (int k = 0; k < TRP_NVERDICT; k++)
      cJSON_AddStringToObject(e, trp__verdict_key[k], trp__verdict_name[v[k]]);
    cJSON_AddItemToArray(a, e);
  }
  l = cJSON_AddObjectToObject(o, "tilt_lift_beats_other_shorten");
  for (int k = 0; k < TRP_NVERDICT; k++) {
    int b = trp__lift_beats_shorten(rows, k);
    if (b < 0)
      cJSON_AddNullToObject(l, trp__verdict_key[k]);
    else
      cJSON_AddBoolToObject(l, trp__verdict_key[k], b);
  }
  return o;
}

static cJSON *definitions_json(void)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "sign", "tilt angles are the front frame's roll relative to the ground plane, negative = "
                                     "tilting to the left (the paper's convention for its right-side obstacle)");
  cJSON_AddStringToObject(o, "contact", "first plant sample whose outward tilt rate exceeds onset_rate_dps");
  cJSON_AddStringToObject(o, "start", "free-tilt start: the plant sample with the largest outward tilt rate between "
                                      "contact and the peak");
  cJSON_AddStringToObject(o, "peak", "first excursion's peak: the largest outward tilt before the outward rate first "
                                     "turns <= 0; its time is the rate's zero crossing, interpolated");
  cJSON_AddStringToObject(o, "avg_accel", "average tilting angular acceleration: outward rate at the start divided by "
                                          "the time from the start to the peak (mean deceleration, positive)");
  cJSON_AddStringToObject(o, "model", "model_cvode, model_fixed: the twin's model (twm_predict_chassis, CVODE or the "
                                      "paper's 0.1 s fixed step) about the tilting side's edge (the paper's tilting "
                                      "axis) from the plant's sensor state at the start, with the scenario's "
                                      "accelerations in force then; tilt relative to the plane through that edge and "
                                      "the lower lifted-side contact; avg accel = its start rate / its time to peak");
  cJSON_AddStringToObject(o, "twin_engine", "the same state and accelerations through the twin's pipeline "
                                            "(twt_engine_command ACT_ACCEL, twt_engine_process, predict_every 0), which "
                                            "picks its own critical edge; peak = the peak of its trajectory (absolute, "
                                            "like its tilt_angle); null when it did not predict this excursion "
                                            "(tracks_excursion false: its edge is on the other side, or the tilt does "
                                            "not rise about it)");
  cJSON_AddStringToObject(o, "change_pct", "100 (x - x_base) / x_base of the average acceleration, as the paper's Table 1");
  cJSON_AddStringToObject(o, "paper", "objects named paper and keys starting paper_ hold the paper's published numbers "
                                      "or verdicts computed from them");
  cJSON_AddStringToObject(o, "findings", "helps: average acceleration up and |peak| down against no adjustment; "
                                         "hurts: both the other way; mixed: one each");
  add_num(o, "onset_rate_dps", TRP_ONSET_RATE / TWB_RAD_PER_DEG);
  return o;
}

int trp__write_json(const trp_row *rows, const trp_options *opt, const char *path)
{
  cJSON *root = cJSON_CreateObject(), *a;
  char *text;
  FILE *f;
  int rc = 1;
  cJSON_AddStringToObject(root, "tool", TRP_PROG);
  cJSON_AddBoolToObject(root, "quick", opt->quick);
  cJSON_AddStringToObject(root, "scenarios_dir", opt->dir);
  cJSON_AddStringToObject(root, "tyre", opt->adams ? "adams" : "stick");
  if (!isnan(opt->hump_height)) /* the scenarios' own otherwise */
    add_num(root, "hump_height_m", opt->hump_height);
  cJSON_AddBoolToObject(root, "calibrated", opt->calibrate);
  if (opt->calibrate) {
    cJSON *c = cJSON_AddObjectToObject(root, "calibration");
    cJSON_AddStringToObject(c, "parameter", "the hump's height (ground.obstacles[].height), m");
    cJSON_AddStringToObject(c, "fitted_on", "the no-adjustment run's plant peak tilt; the six adjustments are out of sample");
    add_num(c, "target_peak_deg", trp__situation[0].adams_peak.v);
    add_num(c, "plant_peak_deg", opt->fitted_peak);
    add_num(c, "fitted_m", opt->hump_height);
  }
  cJSON_AddItemToObject(root, "definitions", definitions_json());
  a = cJSON_AddArrayToObject(root, "situations");
  for (int i = 0; i < TRP_NSIT; i++)
    cJSON_AddItemToArray(a, row_json(rows, &rows[i]));
  cJSON_AddItemToObject(root, "series", series_json(rows));
  cJSON_AddItemToObject(root, "findings", findings_json(rows));
  text = cJSON_Print(root);
  cJSON_Delete(root);
  if (text == NULL) {
    fprintf(stderr, TRP_PROG ": out of memory for the JSON\n");
    return 1;
  }
  if ((f = trp__open_out(path)) != NULL) {
    fputs(text, f);
    fputc('\n', f);
    rc = trp__close_out(f, path);
  }
  cJSON_free(text);
  return rc;
}
