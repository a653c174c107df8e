/* trp_analysis: the numbers derived from a row against its series' base:
 * degrees in the paper's sign, change rates, the series' errors and the
 * paper's findings judged from each source's numbers. */
#include <math.h>
#include <string.h>

#include "trp_internal.h"

const char *const trp__verdict_name[] = {"n/a", "helps", "hurts", "mixed"};
const char *const trp__verdict_key[TRP_NVERDICT] = {"paper_adams", "paper_calc", "plant", "model_cvode",
                                                    "model_fixed", "model_tyres"};

/* The model[] index of verdict k >= 3. */
static int verdict_model(int k)
{
  return k - 3 < TRP_NMETHOD ? k - 3 : TRP_TYRES;
}

/* Change rate of x against the base, %. */
static double change_pct(double x, double base)
{
  return 100.0 * (x - base) / base;
}

/* The series' base row (no adjustment). */
static const trp_row *base_of(const trp_row *rows, int series)
{
  for (int i = 0; i < TRP_NSIT; i++)
    if (rows[i].sit->series == series && isnan(rows[i].sit->adams_change.v))
      return &rows[i];
  return NULL;
}

double trp__plant_accel(const trp_row *r)
{
  return r->plant->x.avg_accel / TWB_RAD_PER_DEG;
}

double trp__model_accel(const trp_row *r, int m)
{
  return r->model[m].tracks ? r->model[m].avg_accel / TWB_RAD_PER_DEG : NAN;
}

/* Paper convention (and the plant's): negative = tilting to the left. */
double trp__plant_peak_signed(const trp_row *r)
{
  return -r->plant->sc.tilting_side * r->plant->x.peak_tilt / TWB_RAD_PER_DEG;
}

double trp__model_peak_signed(const trp_row *r, int m)
{
  const trp_model_result *x = &r->model[m];
  return m < TRP_NMETHOD || x->tracks ? x->roll_sign * x->peak / TWB_RAD_PER_DEG : NAN;
}

void trp__row_changes(const trp_row *rows, const trp_row *r, double ch[TRP_NCHANGE])
{
  const trp_row *b = base_of(rows, r->sit->series);
  ch[0] = change_pct(trp__plant_accel(r), trp__plant_accel(b));
  for (int m = 0; m < TRP_NMODEL; m++)
    ch[1 + m] = change_pct(trp__model_accel(r, m), trp__model_accel(b, m));
}

double trp__series_error(const trp_row *rows, int series, int m)
{
  double sum = 0.0, ch[TRP_NCHANGE];
  int n = 0;
  for (int i = 0; i < TRP_NSIT; i++) {
    if (rows[i].sit->series != series || isnan(rows[i].sit->adams_change.v))
      continue;
    trp__row_changes(rows, &rows[i], ch);
    sum += fabs(ch[1 + m] - ch[0]);
    n++;
  }
  return n ? sum / n : NAN;
}

/* From a pair of numbers against the base: helps (average acceleration up
 * and |peak| down), hurts (both the other way), mixed, or n/a (a number
 * missing). */
static trp_verdict judge(double accel, double peak, double base_accel, double base_peak)
{
  int up, down;
  if (!isfinite(accel) || !isfinite(peak) || !isfinite(base_accel) || !isfinite(base_peak))
    return TRP_NA;
  up = accel > base_accel;
  down = fabs(peak) < fabs(base_peak);
  return up && down ? TRP_HELPS : (!up && !down ? TRP_HURTS : TRP_MIXED);
}

void trp__row_verdicts(const trp_row *rows, const trp_row *r, trp_verdict v[TRP_NVERDICT])
{
  const trp_row *b = base_of(rows, r->sit->series);
  const trp_situation *s = r->sit, *bs = b->sit;
  v[0] = judge(s->adams_accel.v, s->adams_peak.v, bs->adams_accel.v, bs->adams_peak.v);
  v[1] = judge(s->calc_accel.v, s->calc_peak.v, bs->calc_accel.v, bs->calc_peak.v);
  v[2] = judge(trp__plant_accel(r), trp__plant_peak_signed(r), trp__plant_accel(b), trp__plant_peak_signed(b));
  for (int k = 3; k < TRP_NVERDICT; k++) {
    int m = verdict_model(k);
    v[k] = judge(trp__model_accel(r, m), trp__model_peak_signed(r, m), trp__model_accel(b, m),
                 trp__model_peak_signed(b, m));
  }
}

const trp_row *trp__row_named(const trp_row *rows, const char *name)
{
  for (int i = 0; i < TRP_NSIT; i++)
    if (strcmp(rows[i].sit->name, name) == 0)
      return &rows[i];
  return NULL;
}

/* The paper's "lifting the tilting-side legs is more effective than
 * shortening the other side's": change of tilt_lift > change of
 * other_shorten. */
int trp__lift_beats_shorten(const trp_row *rows, int k)
{
  const trp_row *a = trp__row_named(rows, "tilt_lift"), *b = trp__row_named(rows, "other_shorten");
  double ca[TRP_NCHANGE], cb[TRP_NCHANGE], x, y;
  if (k < 2) {
    x = k == 0 ? a->sit->adams_change.v : a->sit->calc_change.v;
    y = k == 0 ? b->sit->adams_change.v : b->sit->calc_change.v;
  } else {
    trp__row_changes(rows, a, ca);
    trp__row_changes(rows, b, cb);
    x = ca[k == 2 ? 0 : 1 + verdict_model(k)];
    y = cb[k == 2 ? 0 : 1 + verdict_model(k)];
  }
  return isfinite(x) && isfinite(y) ? x > y : -1;
}

const char *trp__yes_no(int b)
{
  return b < 0 ? "n/a" : b ? "yes" : "no";
}
