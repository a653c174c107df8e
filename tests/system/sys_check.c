/* sys_check: reads the JSON-lines files of a system test run (plant log,
 * monitor alerts, sys_rec recordings, the twin's counters) and prints the
 * numbers the shell drivers assert on: tip-over lead time, estimate errors
 * against PlantTruth, alert counts, exactly-once alert sets.
 * usage: sys_check lead|compare|once|alerts|counter|estimates|gap|fault ... (see usage()) */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "twb_cli.h"
#include "twmon_tilt.h"

#define PROG "sys_check"

#define NS_PER_S 1e9

/* ------------------------------------------------------------ files */

/* Every line of a JSON-lines file that parses as an object (others skipped). */
typedef struct jlines {
  cJSON **v;
  size_t n, cap;
} jlines;

static void jl_free(jlines *j)
{
  for (size_t i = 0; i < j->n; i++)
    cJSON_Delete(j->v[i]);
  free(j->v);
  j->v = NULL;
  j->n = j->cap = 0;
}

static int jl_push(jlines *j, cJSON *o)
{
  if (j->n == j->cap) {
    size_t cap = j->cap ? 2 * j->cap : 256;
    cJSON **v = realloc(j->v, cap * sizeof *v);
    if (v == NULL)
      return -1;
    j->v = v;
    j->cap = cap;
  }
  j->v[j->n++] = o;
  return 0;
}

/* Reads path into j. 0, or -1 with a one-line message. */
static int jl_read(const char *path, jlines *j)
{
  FILE *f = fopen(path, "r");
  char *line = NULL;
  size_t cap = 0;
  int rc = 0;
  memset(j, 0, sizeof *j);
  if (f == NULL) {
    fprintf(stderr, "sys_check: %s: cannot open: %s\n", path, strerror(errno));
    return -1;
  }
  while (rc == 0 && getline(&line, &cap, f) >= 0) {
    if (line[0] != '{')
      continue;
    cJSON *o = cJSON_Parse(line);
    if (cJSON_IsObject(o))
      rc = jl_push(j, o);
    else
      cJSON_Delete(o);
  }
  free(line);
  fclose(f);
  if (rc != 0) {
    fprintf(stderr, "sys_check: %s: out of memory\n", path);
    jl_free(j);
  }
  return rc;
}

static double num(const cJSON *o, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(it) ? it->valuedouble : NAN; /* cJSON writes NaN as null */
}

static const char *str(const cJSON *o, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsString(it) ? it->valuestring : "";
}

/* n numbers of array `key` into v; missing or null entries become NaN. */
static void vec(const cJSON *o, const char *key, double *v, int n)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
  for (int i = 0; i < n; i++) {
    const cJSON *e = cJSON_IsArray(a) ? cJSON_GetArrayItem(a, i) : NULL;
    v[i] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
  }
}

/* An alert object from a monitor log / --json line or a sys_rec alert line; NULL otherwise. */
static const cJSON *as_alert(const cJSON *o)
{
  if (strcmp(str(o, "topic"), "alert") == 0)
    return cJSON_GetObjectItemCaseSensitive(o, "alert");
  return cJSON_GetObjectItemCaseSensitive(o, "alert_id") ? o : NULL;
}

/* The number in argument text a; a bad one ends the program with status 2. */
static double arg(const char *a)
{
  char *end;
  errno = 0;
  double v = strtod(a, &end);
  if (errno != 0 || end == a || *end != '\0' || isnan(v)) {
    fprintf(stderr, "sys_check: '%s' is not a number\n", a);
    exit(2);
  }
  return v;
}

/* ------------------------------------------------------------ geometry */

static int finite3(const double v[3])
{
  return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* p' = R_x(phi) p: the plant's frame where its (tilted-table) gravity points down. */
static void rot_x(double phi, const double p[3], double o[3])
{
  double c = cos(phi), s = sin(phi), y = p[1], z = p[2];
  o[0] = p[0];
  o[1] = c * y - s * z;
  o[2] = s * y + c * z;
}

/* ------------------------------------------------------------ lead */

static double cross2(const double o[2], const double a[2], const double b[2])
{
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static int pt_cmp(const void *pa, const void *pb)
{
  const double *a = pa, *b = pb;
  if (a[0] != b[0])
    return a[0] < b[0] ? -1 : 1;
  return (a[1] > b[1]) - (a[1] < b[1]);
}

/* Convex hull (counter-clockwise) of n <= 4 points into h; its vertex count (monotone chain). */
static int hull2(double p[4][2], int n, double h[8][2])
{
  int k = 0;
  qsort(p, (size_t)n, sizeof p[0], pt_cmp);
  for (int i = 0; i < n; i++) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0)
      k--;
    memcpy(h[k++], p[i], sizeof p[i]);
  }
  for (int i = n - 2, lo = k + 1; i >= 0; i--) {
    while (k >= lo && cross2(h[k - 2], h[k - 1], p[i]) <= 0)
      k--;
    memcpy(h[k++], p[i], sizeof p[i]);
  }
  return k - 1;
}

/* Signed horizontal distance (m) of the CoM from the nearest edge of the
 * polygon of all four wheels (in contact or lifted), positive inside: the
 * CoM crosses the tilt axis the machine falls over when this turns negative.
 * While all four wheels touch it is the static margin; while only the
 * downhill pair touches, its edge is the line through their contacts. A
 * diagonal pair is not a tipping axis: the other wheels catch the body. NaN
 * when a field is missing. Horizontal is the plant's gravity frame (tilted by
 * table_tilt on the tilt table). */
static double com_margin(const cJSON *o)
{
  const cJSON *cs = cJSON_GetObjectItemCaseSensitive(o, "contact");
  double p[4][2], h[8][2], raw[3], g[3], phi = num(o, "table_tilt"), best = INFINITY;
  if (!isfinite(phi))
    phi = 0.0;
  for (int k = 0; k < 4; k++) {
    const cJSON *ck = cJSON_GetArrayItem(cs, k);
    for (int i = 0; i < 3; i++) {
      const cJSON *e = cJSON_GetArrayItem(ck, i);
      raw[i] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
    }
    rot_x(phi, raw, g);
    if (!finite3(g))
      return NAN;
    p[k][0] = g[0];
    p[k][1] = g[1];
  }
  vec(o, "com", raw, 3);
  rot_x(phi, raw, g);
  if (!finite3(g))
    return NAN;
  int n = hull2(p, 4, h);
  for (int i = 0; i < n; i++) {
    double len = hypot(h[i + 1][0] - h[i][0], h[i + 1][1] - h[i][1]);
    double d = cross2(h[i], h[i + 1], g) / len;
    if (d < best)
      best = d;
  }
  return n >= 3 ? best : NAN;
}

/* Time (s) at which vehicle's CoM first crosses its tilt axis in the plant log; NaN when never. */
static double crossing_time(const jlines *plant, double vehicle, double *last_margin)
{
  for (size_t i = 0; i < plant->n; i++) {
    const cJSON *o = plant->v[i];
    if (strcmp(str(o, "type"), "truth") != 0 || num(o, "vehicle") != vehicle)
      continue;
    double m = com_margin(o);
    if (isfinite(m))
      *last_margin = m;
    if (m < 0.0)
      return num(o, "t_ns") / NS_PER_S;
  }
  return NAN;
}

static int alert_is(const cJSON *a, const char *kind, const char *state, double vehicle)
{
  return a != NULL && (kind == NULL || strcmp(str(a, "kind"), kind) == 0) &&
         (state == NULL || strcmp(str(a, "state"), state) == 0) && (vehicle < 0 || num(a, "vehicle_id") == vehicle);
}

/* Data time (s) at which alert id was cleared; INFINITY when never. */
static double cleared_at(const jlines *al, double id)
{
  for (size_t i = 0; i < al->n; i++) {
    const cJSON *a = as_alert(al->v[i]);
    if (alert_is(a, NULL, "CLEARED", -1) && num(a, "alert_id") == id)
      return num(a, "clear_t_ns") / NS_PER_S;
  }
  return INFINITY;
}

static int cmd_lead(const char *plant_path, const char *alerts_path, double vehicle)
{
  jlines plant, al;
  double last = NAN, t_cross, lead = NAN, first = NAN;
  int raises = 0, rc = 1;
  if (jl_read(plant_path, &plant) != 0)
    return 2;
  if (jl_read(alerts_path, &al) != 0) {
    jl_free(&plant);
    return 2;
  }
  t_cross = crossing_time(&plant, vehicle, &last);
  for (size_t i = 0; i < al.n; i++) {
    const cJSON *a = as_alert(al.v[i]);
    if (!alert_is(a, "TIP_IMMINENT", "RAISED", vehicle))
      continue;
    double t = num(a, "raise_t_ns") / NS_PER_S, tc = cleared_at(&al, num(a, "alert_id"));
    raises++;
    printf("TIP_IMMINENT id %.0f raised at %.3f s, cleared at %.3f s\n", num(a, "alert_id"), t, tc);
    if (!(first <= t))
      first = t;
    if (t <= t_cross && tc >= t_cross && !(lead >= t_cross - t))
      lead = t_cross - t;
  }
  if (!isfinite(t_cross))
    printf("the CoM never crossed the tilt axis (last margin %.3f m): nothing to lead\n", last);
  else if (isfinite(lead)) {
    printf("CoM crosses the tilt axis at %.3f s; TIP_IMMINENT active since %.3f s: lead time %.3f s "
           "(%d raises, first at %.3f s)\n", t_cross, t_cross - lead, lead, raises, first);
    rc = 0;
  } else
    printf("CoM crosses the tilt axis at %.3f s with no TIP_IMMINENT active (%d raises)\n", t_cross, raises);
  jl_free(&plant);
  jl_free(&al);
  return rc;
}

/* ------------------------------------------------------------ compare */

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
  vec(e, "in_contact", ie, 4);
  vec(t, "in_contact", it, 4);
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
  vec(t, "axis_point", ap, 3);
  vec(t, "axis_dir", ad, 3);
  vec(t, "com", com, 3);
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
  if (!isfinite(num(t, "static_margin")) || !isfinite(num(e, "static_margin")))
    return;
  acc->both_support++;
  if (!same_contacts(e, t))
    return; /* a different support polygon: its margin is another quantity */
  acc->same_contacts++;
  acc->margin.v[acc->margin.n++] = fabs(num(e, "static_margin") - num(t, "static_margin"));
  if (axis_pair(e) < 0 || axis_pair(e) != axis_pair(t))
    return;
  acc->same_edge++;
  vec(e, "axis_point", pe, 3);
  vec(e, "axis_dir", de, 3);
  vec(e, "com", ce, 3);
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
    if (strcmp(str(plant->v[i], "type"), type) == 0)
      k[(*n)++] = (tkey){num(plant->v[i], "vehicle"), num(plant->v[i], "t_ns"), plant->v[i]};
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
  tkey key = {num(t, "vehicle"), num(t, "t_ns"), NULL}, *s = bsearch(&key, states, ns, sizeof *states, tkey_cmp);
  return s ? s->o : NULL;
}

static void compare_all(const jlines *rec, const tkey *truths, size_t nt, const tkey *states, size_t ns, cmp_acc *acc)
{
  for (size_t i = 0; i < rec->n; i++) {
    const cJSON *e = rec->v[i], *st;
    tkey key = {num(e, "vehicle"), num(e, "t_ns"), NULL}, *t;
    double q[4];
    if (strcmp(str(e, "topic"), "estimate") != 0 || (t = bsearch(&key, truths, nt, sizeof *truths, tkey_cmp)) == NULL ||
        (st = state_of(states, ns, t->o)) == NULL)
      continue;
    vec(st, "att_q", q, 4);
    compare_one(e, t->o, q, acc);
  }
}

/* compare: tolerances tol[0] p95 of |static margin error| (m), tol[1] p95
 * of the axis angle (rad), tol[2] p95 of the axis offset near the CoM (m),
 * tol[3] least fraction of samples with the same wheels carrying load.
 * 0 when all hold, 1 when one does not, 2 on bad input. */
static int cmd_compare(const char *name, const char *plant_path, const char *rec_path, const double tol[4])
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

/* ------------------------------------------------------------ once */

typedef struct pair {
  double id;
  int cleared;
} pair;

static int pair_cmp(const void *pa, const void *pb)
{
  const pair *a = pa, *b = pb;
  if (a->id != b->id)
    return a->id < b->id ? -1 : 1;
  return a->cleared - b->cleared;
}

/* Sorted (alert_id, state) pairs of the alerts in j. */
static pair *pairs_of(const jlines *j, size_t *n)
{
  pair *p = malloc((j->n + 1) * sizeof *p);
  *n = 0;
  if (p == NULL)
    return NULL;
  for (size_t i = 0; i < j->n; i++) {
    const cJSON *a = as_alert(j->v[i]);
    if (a != NULL)
      p[(*n)++] = (pair){num(a, "alert_id"), strcmp(str(a, "state"), "CLEARED") == 0};
  }
  qsort(p, *n, sizeof *p, pair_cmp);
  return p;
}

static size_t dups(const pair *p, size_t n, const char *what)
{
  size_t d = 0;
  for (size_t i = 1; i < n; i++)
    if (pair_cmp(&p[i - 1], &p[i]) == 0 && d++ < 5)
      printf("  duplicate in %s: alert %.0f %s\n", what, p[i].id, p[i].cleared ? "CLEARED" : "RAISED");
  return d;
}

/* Pairs of a missing from b (b sorted). */
static size_t missing(const pair *a, size_t na, const pair *b, size_t nb, const char *what)
{
  size_t m = 0;
  for (size_t i = 0; i < na; i++)
    if (bsearch(&a[i], b, nb, sizeof *b, pair_cmp) == NULL && m++ < 5)
      printf("  alert %.0f %s missing from %s\n", a[i].id, a[i].cleared ? "CLEARED" : "RAISED", what);
  return m;
}

/* 0 when the log and the late reader hold the same alert events, each once, and
 * the live recording (may be NULL; it sees republished events twice) holds no other. */
static int cmd_once(const char *log_path, const char *dump_path, const char *live_path)
{
  jlines lg, dp, lv = {NULL, 0, 0};
  size_t nl, nd, nv = 0, bad;
  if (jl_read(log_path, &lg) != 0 || jl_read(dump_path, &dp) != 0 || (live_path && jl_read(live_path, &lv) != 0))
    return 2;
  pair *pl = pairs_of(&lg, &nl), *pd = pairs_of(&dp, &nd), *pv = pairs_of(&lv, &nv);
  if (pl == NULL || pd == NULL || pv == NULL)
    return 2;
  bad = dups(pl, nl, "the log") + dups(pd, nd, "the late reader") + missing(pl, nl, pd, nd, "the late reader") +
        missing(pd, nd, pl, nl, "the log") + missing(pv, nv, pl, nl, "the log (seen live)");
  printf("log: %zu alert events; late reader: %zu; live recording: %zu; %s\n", nl, nd, nv,
         bad ? "MISMATCH" : "same events, each exactly once");
  free(pl);
  free(pd);
  free(pv);
  jl_free(&lg);
  jl_free(&dp);
  jl_free(&lv);
  return bad ? 1 : 0;
}

/* ------------------------------------------------------------ small queries */

/* alerts FILE [--kind K] [--state S] [--vehicle V] [--from S] [--until S]:
 * prints the count of matching alert events, the data time (s) of the first
 * (raise or clear time by its state) and, for a sys_rec file, its arrival
 * (wall ns; 0 otherwise). */
static int cmd_alerts(int argc, char **argv)
{
  static const struct option long_options[] = {
    {"kind", required_argument, NULL, 'k'},    {"state", required_argument, NULL, 's'},
    {"vehicle", required_argument, NULL, 'v'}, {"from", required_argument, NULL, 'f'},
    {"until", required_argument, NULL, 'u'},   {NULL, 0, NULL, 0}};
  const char *kind = NULL, *state = NULL;
  double vehicle = -1, from = -INFINITY, until = INFINITY, first = NAN, recv = NAN;
  jlines al;
  size_t n = 0;
  int c, bad = 0;
  twb_cli_reset();
  while (!bad && (c = getopt_long(argc, argv, ":", long_options, NULL)) != -1) {
    switch (c) {
    case 'k': kind = optarg; break;
    case 's': state = optarg; break;
    case 'v': bad = twb_cli_number(PROG, "--vehicle", optarg, 0, 4294967295.0, &vehicle); break;
    case 'f': bad = twb_cli_number(PROG, "--from", optarg, -INFINITY, INFINITY, &from); break;
    case 'u': bad = twb_cli_number(PROG, "--until", optarg, -INFINITY, INFINITY, &until); break;
    default: return twb_cli_bad_option(PROG, c, argv);
    }
  }
  if (bad)
    return TWB_CLI_BAD;
  if (argc - optind != 1) {
    fprintf(stderr, PROG " alerts: needs one FILE (see --help)\n");
    return TWB_CLI_BAD;
  }
  if (jl_read(argv[optind], &al) != 0)
    return 2;
  for (size_t i = 0; i < al.n; i++) {
    const cJSON *a = as_alert(al.v[i]);
    if (!alert_is(a, kind, state, vehicle))
      continue;
    double t = num(a, strcmp(str(a, "state"), "CLEARED") == 0 ? "clear_t_ns" : "raise_t_ns") / NS_PER_S;
    if (t >= from && t <= until && n++ == 0) {
      first = t;
      recv = num(al.v[i], "recv_ns"); /* sys_rec lines only */
    }
  }
  printf("%zu %.3f %.0f\n", n, first, isfinite(recv) ? recv : 0.0);
  jl_free(&al);
  return 0;
}

/* counter FILE KEY [SUBKEY]: the value in the last JSON line of the twin's stderr (0 when absent). */
static int cmd_counter(const char *path, const char *key, const char *sub)
{
  jlines j;
  if (jl_read(path, &j) != 0)
    return 2;
  if (j.n == 0) {
    fprintf(stderr, "sys_check: %s: no counter line\n", path);
    jl_free(&j);
    return 2;
  }
  const cJSON *o = j.v[j.n - 1];
  if (sub != NULL)
    o = cJSON_GetObjectItemCaseSensitive(o, key);
  double v = num(o, sub ? sub : key);
  printf("%.0f\n", isfinite(v) ? v : 0.0);
  jl_free(&j);
  return 0;
}

/* estimates REC VEHICLE [AFTER_WALL_NS]: count and first arrival (wall ns) of the vehicle's estimates. */
static int cmd_estimates(const char *path, double vehicle, double after)
{
  jlines j;
  size_t n = 0;
  double first = 0;
  if (jl_read(path, &j) != 0)
    return 2;
  for (size_t i = 0; i < j.n; i++) {
    const cJSON *o = j.v[i];
    if (strcmp(str(o, "topic"), "estimate") != 0 || num(o, "vehicle") != vehicle || !(num(o, "recv_ns") > after))
      continue;
    if (n++ == 0)
      first = num(o, "recv_ns");
  }
  printf("%zu %.0f\n", n, first);
  jl_free(&j);
  return 0;
}

/* gap REC TOPIC VEHICLE: the longest time (s, wall clock) between two
 * arrivals of the vehicle's samples of TOPIC (state or estimate). */
static int cmd_gap(const char *path, const char *topic, double vehicle)
{
  jlines j;
  double prev = NAN, gap = 0.0;
  if (jl_read(path, &j) != 0)
    return 2;
  for (size_t i = 0; i < j.n; i++) {
    const cJSON *o = j.v[i];
    if (strcmp(str(o, "topic"), topic) != 0 || num(o, "vehicle") != vehicle)
      continue;
    double t = num(o, "recv_ns") / NS_PER_S;
    if (t - prev > gap)
      gap = t - prev;
    prev = t;
  }
  printf("%.3f\n", gap);
  jl_free(&j);
  return 0;
}

/* fault PLANT_LOG VEHICLE: kind and onset (s) of the vehicle's first fault. */
static int cmd_fault(const char *path, double vehicle)
{
  jlines j;
  int rc = 1;
  if (jl_read(path, &j) != 0)
    return 2;
  for (size_t i = 0; i < j.n && rc != 0; i++) {
    const cJSON *o = j.v[i];
    if (strcmp(str(o, "type"), "fault") == 0 && strcmp(str(o, "event"), "start") == 0 && num(o, "vehicle") == vehicle) {
      printf("%s %.3f\n", str(o, "kind"), num(o, "t_ns") / NS_PER_S);
      rc = 0;
    }
  }
  if (rc != 0)
    printf("none nan\n");
  jl_free(&j);
  return rc;
}

static void usage(FILE *f)
{
  fprintf(f, "usage: sys_check lead PLANT_LOG ALERTS VEHICLE\n"
             "       sys_check compare NAME PLANT_LOG REC_LOG MARGIN_P95 ANGLE_P95 OFFSET_P95 MIN_SAME_WHEELS\n"
             "       sys_check once ALERT_LOG LATE_READER [LIVE_REC]\n"
             "       sys_check alerts FILE [--kind K] [--state S] [--vehicle V] [--from S] [--until S]\n"
             "       sys_check counter TWIN_STDERR KEY [SUBKEY]\n"
             "       sys_check estimates REC_LOG VEHICLE [AFTER_WALL_NS]\n"
             "       sys_check gap REC_LOG state|estimate VEHICLE\n"
             "       sys_check fault PLANT_LOG VEHICLE\n");
}

int main(int argc, char **argv)
{
  static const char *const commands[] = {"lead", "compare", "once", "alerts", "counter",
                                         "estimates", "gap", "fault", NULL};
  int status, cmd = twb_cli_subcommand(PROG, argc, argv, commands, usage, &status);
  if (cmd < 0)
    return status;
  if (cmd == 0 && argc == 5)
    return cmd_lead(argv[2], argv[3], arg(argv[4]));
  if (cmd == 1 && argc == 9) {
    double tol[4] = {arg(argv[5]), arg(argv[6]), arg(argv[7]), arg(argv[8])};
    return cmd_compare(argv[2], argv[3], argv[4], tol);
  }
  if (cmd == 2 && (argc == 4 || argc == 5))
    return cmd_once(argv[2], argv[3], argc == 5 ? argv[4] : NULL);
  if (cmd == 3)
    return cmd_alerts(argc - 1, argv + 1);
  if (cmd == 4 && (argc == 4 || argc == 5))
    return cmd_counter(argv[2], argv[3], argc == 5 ? argv[4] : NULL);
  if (cmd == 5 && (argc == 4 || argc == 5))
    return cmd_estimates(argv[2], arg(argv[3]), argc == 5 ? arg(argv[4]) : -1.0);
  if (cmd == 6 && argc == 5)
    return cmd_gap(argv[2], argv[3], arg(argv[4]));
  if (cmd == 7 && argc == 4)
    return cmd_fault(argv[2], arg(argv[3]));
  fprintf(stderr, PROG " %s: wrong number of arguments (see --help)\n", argv[1]);
  return TWB_CLI_BAD;
}
