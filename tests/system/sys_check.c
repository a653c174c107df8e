/* sys_check: reads the JSON-lines files of a system test run (plant log,
 * monitor alerts, sys_rec recordings, the twin's counters) and prints the
 * numbers the shell drivers assert on: tip-over lead time, estimate errors
 * against PlantTruth, alert counts, exactly-once alert sets.
 * usage: sys_check lead|compare|once|alerts|counter|estimates|gap|fault|arrivals ... (see usage()) */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "sys_check.h"
#include "twb_cli.h"

#define PROG "sys_check"

#define NS_PER_S 1e9

/* An alert object from a monitor log / --json line or a sys_rec alert line; NULL otherwise. */
static const cJSON *as_alert(const cJSON *o)
{
  if (strcmp(jl_str(o, "topic"), "alert") == 0)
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
  double p[4][2], h[8][2], raw[3], g[3], phi = jl_num(o, "table_tilt"), best = INFINITY;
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
  jl_vec(o, "com", raw, 3);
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
    if (strcmp(jl_str(o, "type"), "truth") != 0 || jl_num(o, "vehicle") != vehicle)
      continue;
    double m = com_margin(o);
    if (isfinite(m))
      *last_margin = m;
    if (m < 0.0)
      return jl_num(o, "t_ns") / NS_PER_S;
  }
  return NAN;
}

static int alert_is(const cJSON *a, const char *kind, const char *state, double vehicle)
{
  return a != NULL && (kind == NULL || strcmp(jl_str(a, "kind"), kind) == 0) &&
         (state == NULL || strcmp(jl_str(a, "state"), state) == 0) &&
         (vehicle < 0 || jl_num(a, "vehicle_id") == vehicle);
}

/* Data time (s) at which alert id was cleared; INFINITY when never. */
static double cleared_at(const jlines *al, double id)
{
  for (size_t i = 0; i < al->n; i++) {
    const cJSON *a = as_alert(al->v[i]);
    if (alert_is(a, NULL, "CLEARED", -1) && jl_num(a, "alert_id") == id)
      return jl_num(a, "clear_t_ns") / NS_PER_S;
  }
  return INFINITY;
}

/* lead: 0 when a TIP_IMMINENT of vehicle is active as its CoM crosses the
 * tilt axis and the lead time (s, data time) lies in [lo, hi]; 1 otherwise. */
static int cmd_lead(const char *plant_path, const char *alerts_path, double vehicle, double lo, double hi)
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
    double t = jl_num(a, "raise_t_ns") / NS_PER_S, tc = cleared_at(&al, jl_num(a, "alert_id"));
    raises++;
    printf("TIP_IMMINENT id %.0f raised at %.3f s, cleared at %.3f s\n", jl_num(a, "alert_id"), t, tc);
    if (!(first <= t))
      first = t;
    if (t <= t_cross && tc >= t_cross && !(lead >= t_cross - t))
      lead = t_cross - t;
  }
  if (!isfinite(t_cross))
    printf("the CoM never crossed the tilt axis (last margin %.3f m): nothing to lead\n", last);
  else if (isfinite(lead)) {
    rc = !(lead >= lo && lead <= hi);
    printf("CoM crosses the tilt axis at %.3f s; TIP_IMMINENT active since %.3f s: lead time %.3f s, accepted "
           "%.3f..%.3f s%s (%d raises, first at %.3f s)\n", t_cross, t_cross - lead, lead, lo, hi,
           rc ? ": OUTSIDE" : "", raises, first);
  } else
    printf("CoM crosses the tilt axis at %.3f s with no TIP_IMMINENT active (%d raises)\n", t_cross, raises);
  jl_free(&plant);
  jl_free(&al);
  return rc;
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
      p[(*n)++] = (pair){jl_num(a, "alert_id"), strcmp(jl_str(a, "state"), "CLEARED") == 0};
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
    double t = jl_num(a, strcmp(jl_str(a, "state"), "CLEARED") == 0 ? "clear_t_ns" : "raise_t_ns") / NS_PER_S;
    if (t >= from && t <= until && n++ == 0) {
      first = t;
      recv = jl_num(al.v[i], "recv_ns"); /* sys_rec lines only */
    }
  }
  printf("%zu %.3f %.0f\n", n, first, isfinite(recv) ? recv : 0.0);
  jl_free(&al);
  return 0;
}

/* counter FILE KEY [SUBKEY]: the value in the last JSON line of the twin's
 * stderr. 0; 1 when the line lacks it (the twin prints a reason under
 * rejected_by only once it has counted one); 2 when there is no such line. */
static int cmd_counter(const char *path, const char *key, const char *sub)
{
  jlines j;
  int rc = 0;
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
  double v = jl_num(o, sub ? sub : key);
  if (isfinite(v)) {
    printf("%.0f\n", v);
  } else {
    fprintf(stderr, "sys_check: %s: the last counter line has no number %s%s%s\n", path, key, sub ? "." : "",
            sub ? sub : "");
    rc = 1;
  }
  jl_free(&j);
  return rc;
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
    if (strcmp(jl_str(o, "topic"), "estimate") != 0 || jl_num(o, "vehicle") != vehicle ||
        !(jl_num(o, "recv_ns") > after))
      continue;
    if (n++ == 0)
      first = jl_num(o, "recv_ns");
  }
  printf("%zu %.0f\n", n, first);
  jl_free(&j);
  return 0;
}

/* arrivals REC TOPIC VEHICLE FROM_NS TO_NS: how many of the vehicle's
 * samples of TOPIC (state or estimate) arrived in [FROM_NS, TO_NS] (wall ns). */
static int cmd_arrivals(const char *path, const char *topic, double vehicle, double from, double to)
{
  jlines j;
  size_t n = 0;
  if (jl_read(path, &j) != 0)
    return 2;
  for (size_t i = 0; i < j.n; i++) {
    const cJSON *o = j.v[i];
    double t = jl_num(o, "recv_ns");
    n += strcmp(jl_str(o, "topic"), topic) == 0 && jl_num(o, "vehicle") == vehicle && t >= from && t <= to;
  }
  printf("%zu\n", n);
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
    if (strcmp(jl_str(o, "topic"), topic) != 0 || jl_num(o, "vehicle") != vehicle)
      continue;
    double t = jl_num(o, "recv_ns") / NS_PER_S;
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
    if (strcmp(jl_str(o, "type"), "fault") == 0 && strcmp(jl_str(o, "event"), "start") == 0 &&
        jl_num(o, "vehicle") == vehicle) {
      printf("%s %.3f\n", jl_str(o, "kind"), jl_num(o, "t_ns") / NS_PER_S);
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
  fprintf(f, "usage: sys_check lead PLANT_LOG ALERTS VEHICLE MIN_LEAD_S MAX_LEAD_S\n"
             "       sys_check compare NAME PLANT_LOG REC_LOG MARGIN_P95 ANGLE_P95 OFFSET_P95 MIN_SAME_WHEELS\n"
             "       sys_check once ALERT_LOG LATE_READER [LIVE_REC]\n"
             "       sys_check alerts FILE [--kind K] [--state S] [--vehicle V] [--from S] [--until S]\n"
             "       sys_check counter TWIN_STDERR KEY [SUBKEY]\n"
             "       sys_check estimates REC_LOG VEHICLE [AFTER_WALL_NS]\n"
             "       sys_check arrivals REC_LOG state|estimate VEHICLE FROM_NS TO_NS\n"
             "       sys_check gap REC_LOG state|estimate VEHICLE\n"
             "       sys_check fault PLANT_LOG VEHICLE\n");
}

int main(int argc, char **argv)
{
  static const char *const commands[] = {"lead", "compare", "once", "alerts", "counter",
                                         "estimates", "gap", "fault", "arrivals", NULL};
  int status, cmd = twb_cli_subcommand(PROG, argc, argv, commands, usage, &status);
  if (cmd < 0)
    return status;
  if (cmd == 0 && argc == 7)
    return cmd_lead(argv[2], argv[3], arg(argv[4]), arg(argv[5]), arg(argv[6]));
  if (cmd == 1 && argc == 9) {
    double tol[4] = {arg(argv[5]), arg(argv[6]), arg(argv[7]), arg(argv[8])};
    return sys_compare(argv[2], argv[3], argv[4], tol);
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
  if (cmd == 8 && argc == 7)
    return cmd_arrivals(argv[2], argv[3], arg(argv[4]), arg(argv[5]), arg(argv[6]));
  fprintf(stderr, PROG " %s: wrong number of arguments (see --help)\n", argv[1]);
  return TWB_CLI_BAD;
}
