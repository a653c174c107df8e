/* sys_compare: sys_check's compare command, the twin's estimates against
 * the plant's truth of the same instant (tests/system/README.md says which
 * errors are measured and why). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sys_check.h"
#include "twmon_tilt.h"

typedef struct tkey {
  double vehicle, t_ns;
  const cJSON *o;
} tkey;

static int tkey_cmp(const void *pa, const void *pb)
{
  const tkey *a = pa, *b = pb;
  if (a->vehicle != b->vehicle)
    return a->vehicle < b->vehicle ? -1 : 1;
  return (a->t_ns > b->t_ns) - (a->t_ns < b->t_ns);
}

static int dbl_cmp(const void *pa, const void *pb)
{
  double a = *(const double *)pa, b = *(const double *)pb;
  return (a > b) - (a < b);
}

/* Absolute errors of one measure; printed as n, median, p95, max. */
typedef struct errs {
  double *v;
  size_t n;
} errs;

static double quantile(errs *e, double q)
{
  if (e->n == 0)
    return NAN;
  qsort(e->v, e->n, sizeof *e->v, dbl_cmp);
  size_t k = (size_t)ceil(q * (double)e->n) - (q > 0 ? 1 : 0);
  return e->v[k < e->n ? k : e->n - 1];
}

/* Prints the measure; 1 when its 95th percentile exceeds tol. */
static int report(const char *what, const char *unit, errs *e, double tol)
{
  double p50 = quantile(e, 0.5), p95 = quantile(e, 0.95), mx = quantile(e, 1.0);
  int bad = !(p95 <= tol);
  printf("  %-22s n=%zu median=%.4g p95=%.4g max=%.4g %s (tolerance p95 <= %g)%s\n", what, e->n, p50, p95, mx, unit,
         tol, bad ? "  EXCEEDED" : "");
  return bad;
}

typedef struct cmp_acc {
  errs margin, angle, offset;
  size_t matched, both_support, same_contacts, same_edge;
} cmp_acc;

static int same_contacts(const cJSON *e, const cJSON *t)
{
  double ie[4], it[4];
  jl_vec(e, "in_contact", ie, 4);
  jl_vec(t, "in_contact", it, 4);
  for (int k = 0; k < 4; k++)
    if ((ie[k] != 0) != (it[k] != 0))
      return 0;
  return 1;
}

/* Wheel pair (unordered, as a bit set) at the ends of a record's tilt axis
 * (axis_wheels, the same field in TwinEstimate and PlantTruth); -1 without. */
static int axis_pair(const cJSON *r)
{
  const cJSON *w = cJSON_GetObjectItemCaseSensitive(r, "axis_wheels");
  const cJSON *a = cJSON_GetArrayItem(w, 0), *b = cJSON_GetArrayItem(w, 1);
  if (!cJSON_IsNumber(a) || !cJSON_IsNumber(b) || a->valueint < 0 || a->valueint > 3 || b->valueint < 0 ||
      b->valueint > 3)
    return -1;
  return (1 << a->valueint) | (1 << b->valueint);
}

/* The truth's axis (point relative to its CoM, direction) in the twin's
 * heading-free frame Gl, with the attitude att_q of the same instant. 0 or -1. */
static int truth_axis_gl(const cJSON *t, const double att_q[4], double p[3], double d[3])
{
  double ap[3], ad[3], com[3], rel[3];
  jl_vec(t, "axis_point", ap, 3);
  jl_vec(t, "axis_dir", ad, 3);
  jl_vec(t, "com", com, 3);
  for (int i = 0; i < 3; i++)
    rel[i] = ap[i] - com[i];
  return twmon_world_to_level(att_q, rel, p) == 0 && twmon_world_to_level(att_q, ad, d) == 0 ? 0 : -1;
}

/* Errors of estimate e against truth t (attitude att_q of that state): wheel
 * agreement whenever both have a support polygon; the static margin when
 * they also agree on the wheels carrying load (else the two margins are of
 * different polygons); the axis geometry when both chose the same wheels for the axis
 * (on level ground a machine's left and right edges tie: which one is named
 * is then arbitrary and no error). */
static void compare_one(const cJSON *e, const cJSON *t, const double att_q[4], cmp_acc *acc)
{
  double pe[3], de[3], ce[3], pt[3], dt[3];
  acc->matched++;
  if (!isfinite(jl_num(t, "static_margin")) || !isfinite(jl_num(e, "static_margin")))
    return;
  acc->both_support++;
  if (!same_contacts(e, t))
    return; /* a different support polygon: its margin is another quantity */
  acc->same_contacts++;
  acc->margin.v[acc->margin.n++] = fabs(jl_num(e, "static_margin") - jl_num(t, "static_margin"));
  if (axis_pair(e) < 0 || axis_pair(e) != axis_pair(t))
    return;
  acc->same_edge++;
  jl_vec(e, "axis_point", pe, 3);
  jl_vec(e, "axis_dir", de, 3);
  jl_vec(e, "com", ce, 3);
  for (int i = 0; i < 3; i++)
    pe[i] -= ce[i];
  if (truth_axis_gl(t, att_q, pt, dt) != 0)
    return;
  acc->angle.v[acc->angle.n++] = twmon_angle_between(de, dt);
  acc->offset.v[acc->offset.n++] = twmon_line_distance(pe, de, pt, dt);
}

/* Sorted records of one type ("truth", "state") of the plant log, for lookup by (vehicle, t_ns). */
static tkey *plant_index(const jlines *plant, const char *type, size_t *n)
{
  tkey *k = malloc((plant->n + 1) * sizeof *k);
  *n = 0;
  if (k == NULL)
    return NULL;
  for (size_t i = 0; i < plant->n; i++)
    if (strcmp(jl_str(plant->v[i], "type"), type) == 0)
      k[(*n)++] = (tkey){jl_num(plant->v[i], "vehicle"), jl_num(plant->v[i], "t_ns"), plant->v[i]};
  qsort(k, *n, sizeof *k, tkey_cmp);
  return k;
}

static int cmp_alloc(cmp_acc *acc, size_t n)
{
  memset(acc, 0, sizeof *acc);
  acc->margin.v = malloc((n + 1) * sizeof(double));
  acc->angle.v = malloc((n + 1) * sizeof(double));
  acc->offset.v = malloc((n + 1) * sizeof(double));
  return acc->margin.v && acc->angle.v && acc->offset.v ? 0 : -1;
}

static void cmp_free(cmp_acc *acc)
{
  free(acc->margin.v);
  free(acc->angle.v);
  free(acc->offset.v);
}

/* The state record (for its attitude) of truth t, NULL when the log has none. */
static const cJSON *state_of(const tkey *states, size_t ns, const cJSON *t)
{
  tkey key = {jl_num(t, "vehicle"), jl_num(t, "t_ns"), NULL}, *s = bsearch(&key, states, ns, sizeof *states, tkey_cmp);
  return s ? s->o : NULL;
}

static void compare_all(const jlines *rec, const tkey *truths, size_t nt, const tkey *states, size_t ns, cmp_acc *acc)
{
  for (size_t i = 0; i < rec->n; i++) {
    const cJSON *e = rec->v[i], *st;
    tkey key = {jl_num(e, "vehicle"), jl_num(e, "t_ns"), NULL}, *t;
    double q[4];
    if (strcmp(jl_str(e, "topic"), "estimate") != 0 ||
        (t = bsearch(&key, truths, nt, sizeof *truths, tkey_cmp)) == NULL || (st = state_of(states, ns, t->o)) == NULL)
      continue;
    jl_vec(st, "att_q", q, 4);
    compare_one(e, t->o, q, acc);
  }
}

int sys_compare(const char *name, const char *plant_path, const char *rec_path, const double tol[4])
{
  jlines plant, rec;
  cmp_acc acc;
  size_t nt, ns;
  tkey *truths = NULL, *states = NULL;
  int bad = 2;
  if (jl_read(plant_path, &plant) != 0)
    return 2;
  if (jl_read(rec_path, &rec) != 0)
    goto free_plant;
  truths = plant_index(&plant, "truth", &nt);
  states = plant_index(&plant, "state", &ns);
  if (truths == NULL || states == NULL || cmp_alloc(&acc, rec.n) != 0) {
    fprintf(stderr, "sys_check: out of memory\n");
    goto free_idx;
  }
  compare_all(&rec, truths, nt, states, ns, &acc);
  double n = (double)acc.both_support, agree = n > 0 ? (double)acc.same_contacts / n : 0.0;
  printf("%s: %zu estimates matched to truth, %zu with a support polygon on both sides; same wheels carry load in "
         "%.1f %% (tolerance >= %.0f %%), same critical edge in %.1f %%\n", name, acc.matched, acc.both_support,
         100.0 * agree, 100.0 * tol[3], n > 0 ? 100.0 * (double)acc.same_edge / n : 0.0);
  bad = report("static margin error (same wheels)", "m", &acc.margin, tol[0]);
  bad |= report("axis angle (same edge)", "rad", &acc.angle, tol[1]);
  bad |= report("axis offset (same edge)", "m", &acc.offset, tol[2]);
  bad |= !(agree >= tol[3]) || acc.both_support == 0;
  cmp_free(&acc);
free_idx:
  free(truths);
  free(states);
  jl_free(&rec);
free_plant:
  jl_free(&plant);
  return bad;
}

