/* check_reproduce: checks what tiltwin-reproduce --out DIR wrote: the JSON
 * parses, all nine situations are present, every number is finite and every
 * value physically sane; plant and model (CVODE) agree on the direction of
 * every adjustment's effect, their change rates differ by at most
 * CHANGE_BOUND, and each change rate is within EFFECT_TOL of today's
 * (EFFECTS); table.md, the runs' CSV files and the three figures are
 * well formed (docs/reproduction.md, "What the test checks"). It does not
 * check the paper's findings: those are reported, not required.
 * With --tyres (a run on the paper's ADAMS tyre) it checks instead of the
 * model's bounds the free body on its tyres against the plant
 * (TYRES_*); without, that the tyre model did not run (tyres that grip).
 * Usage: check_reproduce DIR [--no-plots] [--tyres]; exit 0 when all holds,
 * 1 with one line per problem, 2 when the JSON cannot be read or parsed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

/* Largest |change rate of the model - change rate of the plant| allowed for
 * one adjustment, percentage points: the paper's own worst agreement (its
 * calculation 8.00 % against ADAMS 3.91 % for steering toward the tilting
 * side). Ours is at most 3.64 points today (steering away;
 * docs/reproduction.md). */
#define CHANGE_BOUND 4.1
/* The same for the steering series, where the model's machine drives on
 * without side slip (twm_turn) while the plant's axles slide sideways in
 * the strike (up to 0.4 m/s): the model's yaw acceleration, whose transport
 * load swings the CoM outward, is larger than the plant's; 5.75 points
 * today (steering toward; docs/reproduction.md). */
#define STEER_CHANGE_BOUND 6.3

/* The free body on its tyres against the plant on the paper's ADAMS tyre:
 * the largest |change of tyres - change of plant| of an adjustment and of a
 * series' mean (points; today 1.35 and 1.36, uncalibrated other side), and
 * of the peak tilt (deg; today 1.95, tilting side shortened). The rigid
 * tilt's are 8 to 46 points there and 14 to 32 deg. */
#define TYRES_CHANGE_BOUND 2.0
#define TYRES_SERIES_BOUND 1.5
#define TYRES_PEAK_BOUND 2.5

/* Each adjustment's change rate of the average acceleration, plant and
 * model (CVODE), %, as tiltwin-reproduce --quick computes them today (the
 * table in docs/reproduction.md, from the JSON's change_pct to 4 digits). */
static const struct {
  const char *name;
  double plant, model; /* % */
} EFFECTS[6] = {{"tilt_lift", 6.289, 8.099},    {"tilt_shorten", -3.658, -7.190}, {"other_lift", -1.506, -1.704},
                {"other_shorten", 0.352, 2.773}, {"steer_toward", -3.385, -9.132}, {"steer_away", 6.326, 9.800}};

/* How far a change rate may be from today's, as a fraction of today's: a
 * halved effect (off by 0.5 of itself) or a doubled one (off by 1) fails;
 * a plant or model change that moves an effect by up to 40 % of itself
 * passes (then the numbers above are updated with the table). */
#define EFFECT_TOL 0.4
/* Columns of table.md's main table (tiltwin-reproduce's COL). */
#define TABLE_COLS 25

/* The nine situations in order: series and name. */
static const struct {
  int series;
  const char *name;
} EXPECTED[9] = {{1, "none"}, {1, "tilt_lift"},  {1, "tilt_shorten"}, {2, "none"},      {2, "other_lift"},
                 {2, "other_shorten"}, {3, "none"}, {3, "steer_toward"}, {3, "steer_away"}};

static const char *const MODELS[2] = {"model_cvode", "model_fixed"};

/* Problems found so far. */
typedef struct checker {
  int problems;
  const char *where; /* current situation label */
  int tyres;         /* --tyres: the paper's ADAMS tyre, where the rigid tilt may foresee a tip-over */
} checker;

static void problem(checker *c, const char *what, double value)
{
  fprintf(stderr, "check_reproduce: %s: %s (%g)\n", c->where, what, value);
  c->problems++;
}

static void expect(checker *c, int ok, const char *what, double value)
{
  if (!ok)
    problem(c, what, value);
}

/* Every number in the tree finite and no null anywhere (cJSON cannot hold
 * NaN; tiltwin-reproduce writes null for a non-finite value). */
static void all_finite(checker *c, const cJSON *j, const char *path)
{
  const cJSON *it;
  char sub[256];
  if (cJSON_IsNull(j)) {
    fprintf(stderr, "check_reproduce: %s: null (a number that was not finite)\n", path);
    c->problems++;
  }
  if (cJSON_IsNumber(j) && !isfinite(j->valuedouble)) {
    fprintf(stderr, "check_reproduce: %s: not finite\n", path);
    c->problems++;
  }
  cJSON_ArrayForEach(it, j)
  {
    /* the twin engine's numbers are null when it did not predict the
     * excursion, the tyre model's when the tyres grip: a finding
     * (tracks_excursion), not a fault of the run */
    if (it->string != NULL &&
        (strcmp(it->string, "twin_engine") == 0 || strncmp(it->string, "model_tyres", 11) == 0))
      continue;
    snprintf(sub, sizeof sub, "%s.%s", path, it->string ? it->string : "[]");
    all_finite(c, it, sub);
  }
}

/* The number at o.key, NAN when it is missing or not a number. */
static double num(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const cJSON *obj(checker *c, const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsObject(v)) {
    fprintf(stderr, "check_reproduce: %s: no object '%s'\n", c->where, key);
    c->problems++;
    return NULL;
  }
  return v;
}

/* +1 when o.key is "left" (negative angles), -1 "right", 0 otherwise. */
static int side_of(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsString(v))
    return 0;
  return strcmp(v->valuestring, "left") == 0 ? 1 : strcmp(v->valuestring, "right") == 0 ? -1 : 0;
}

static void check_plant(checker *c, const cJSON *p, int side)
{
  double peak = num(p, "peak_tilt_deg"), tip = num(p, "tipover_deg");
  expect(c, -side * peak > 0.0, "plant peak tilt not on the scenario's tilting side", peak);
  expect(c, fabs(peak) < tip, "plant peak tilt not below the tip-over angle", peak);
  expect(c, tip > 0.0 && tip <= 90.0, "tip-over angle outside (0, 90] deg", tip);
  expect(c, cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(p, "tipped")), "plant tipped over", 1);
  expect(c, num(p, "start_rate_dps") > 0.0, "plant start rate not outward", num(p, "start_rate_dps"));
  expect(c, num(p, "avg_accel_dps2") > 0.0, "plant average acceleration not a deceleration", num(p, "avg_accel_dps2"));
  expect(c, num(p, "contact_s") <= num(p, "start_s"), "plant start before the contact", num(p, "start_s"));
  expect(c, num(p, "start_s") < num(p, "peak_s"), "plant peak not after the start", num(p, "peak_s"));
  expect(c, num(p, "peak_s") < num(p, "duration_s"), "plant peak after the end of the run", num(p, "peak_s"));
  /* the average acceleration is the start rate over the time to the peak */
  expect(c, fabs(num(p, "avg_accel_dps2") * (num(p, "peak_s") - num(p, "start_s")) - num(p, "start_rate_dps")) <
                1e-6 * num(p, "start_rate_dps"),
         "plant average acceleration is not start rate / time to peak", num(p, "avg_accel_dps2"));
}

static void check_model(checker *c, const cJSON *m, const cJSON *p, int side)
{
  double peak = num(m, "peak_tilt_deg"), ppeak = num(p, "peak_tilt_deg"), tp = num(m, "time_to_peak_s");
  double rate = num(m, "start_rate_dps"), prate = num(p, "start_rate_dps");
  expect(c, side_of(m, "side") == side, "model tilts about an edge on the other side", side_of(m, "side"));
  expect(c, peak * ppeak > 0.0, "model and plant peak tilts of opposite sign", peak);
  expect(c, fabs(peak) < num(p, "tipover_deg"), "model peak tilt not below the tip-over angle", peak);
  /* on tyres that slide the rigid tilt, started from a thrown machine's
   * rate, can foresee a tip-over where the machine lands: a finding there */
  expect(c, c->tyres || cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(m, "tips_over")), "model predicts a tip-over", 1);
  expect(c, tp > 0.0, "model peak not after the start", tp);
  expect(c, num(m, "avg_accel_dps2") > 0.0, "model average acceleration not a deceleration", num(m, "avg_accel_dps2"));
  /* Both rates are of the same state: the plant's roll rate and the
   * model's rate about its tilt edge, which lies within 25 deg of the roll
   * axis for a side edge (cos 25 deg = 0.91). */
  expect(c, rate > 0.9 * prate && rate < prate / 0.9, "model start rate far from the plant's", rate);
}

/* The twin engine as it runs: it need not follow the excursion (that is
 * reported), but when it says it does, its numbers must be sane too. */
static void check_twin(checker *c, const cJSON *t, const cJSON *p, int side)
{
  const cJSON *tr;
  if (t == NULL)
    return;
  tr = cJSON_GetObjectItemCaseSensitive(t, "tracks_excursion");
  expect(c, cJSON_IsBool(tr), "twin_engine.tracks_excursion not a boolean", 0);
  if (cJSON_IsTrue(tr))
    check_model(c, t, p, side);
}

static void check_situation(checker *c, const cJSON *s, int i)
{
  char where[96];
  const cJSON *p, *n = cJSON_GetObjectItemCaseSensitive(s, "name"), *ch;
  int side = side_of(s, "tilting_side"), adjusted = i % 3 != 0;
  snprintf(where, sizeof where, "situation %d (series %d %s)", i, EXPECTED[i].series, EXPECTED[i].name);
  c->where = where;
  expect(c, (int)num(s, "series") == EXPECTED[i].series, "wrong series", num(s, "series"));
  expect(c, cJSON_IsString(n) && strcmp(n->valuestring, EXPECTED[i].name) == 0, "wrong name", i);
  expect(c, side != 0, "tilting_side neither left nor right", side);
  if ((p = obj(c, s, "plant")) == NULL)
    return;
  check_plant(c, p, side);
  for (int k = 0; k < 2; k++) {
    const cJSON *m = obj(c, s, MODELS[k]);
    if (m != NULL)
      check_model(c, m, p, side);
  }
  check_twin(c, obj(c, s, "twin_engine"), p, side);
  ch = cJSON_GetObjectItemCaseSensitive(s, "change_pct");
  expect(c, adjusted == (ch != NULL), "change_pct present exactly for the adjusted situations", adjusted);
  obj(c, s, "paper");
}

/* The base situation is one plant run shown in each series: identical. */
static void check_bases(checker *c, const cJSON *a)
{
  char *b0 = cJSON_PrintUnformatted(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(a, 0), "plant"));
  for (int i = 3; i < 9 && b0 != NULL; i += 3) {
    char *bi = cJSON_PrintUnformatted(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(a, i), "plant"));
    c->where = "base rows";
    expect(c, bi != NULL && strcmp(b0, bi) == 0, "the no-adjustment rows differ between series", i);
    cJSON_free(bi);
  }
  cJSON_free(b0);
}

/* -1, 0, +1 */
static int sign_of(double v)
{
  return (v > 0.0) - (v < 0.0);
}

/* Plant and model (CVODE) against the base of the series: the same
 * direction of the average acceleration's change and of |peak|'s, and
 * change rates within CHANGE_BOUND. */
static void check_direction(checker *c, const cJSON *s, const cJSON *base)
{
  const cJSON *ch = cJSON_GetObjectItemCaseSensitive(s, "change_pct");
  const char *src[2] = {"plant", "model_cvode"};
  double dpeak[2], chg[2];
  for (int k = 0; k < 2; k++) {
    double p = num(cJSON_GetObjectItemCaseSensitive(s, src[k]), "peak_tilt_deg");
    double b = num(cJSON_GetObjectItemCaseSensitive(base, src[k]), "peak_tilt_deg");
    dpeak[k] = fabs(p) - fabs(b);
    chg[k] = num(ch, src[k]);
  }
  expect(c, sign_of(chg[0]) != 0 && sign_of(chg[0]) == sign_of(chg[1]),
         "plant and model change the average acceleration in different directions", chg[1]);
  expect(c, sign_of(dpeak[0]) != 0 && sign_of(dpeak[0]) == sign_of(dpeak[1]),
         "plant and model change |peak tilt| in different directions", dpeak[1]);
  const cJSON *name = cJSON_GetObjectItemCaseSensitive(s, "name");
  double bound = cJSON_IsString(name) && strncmp(name->valuestring, "steer_", 6) == 0 ? STEER_CHANGE_BOUND
                                                                                     : CHANGE_BOUND;
  expect(c, fabs(chg[1] - chg[0]) <= bound, "model change rate further than its bound from the plant's",
         chg[1] - chg[0]);
}

/* The plant's and the model's change rates of situation s within EFFECT_TOL of today's (EFFECTS[e]). */
static void check_effect_size(checker *c, const cJSON *s, int e)
{
  const cJSON *ch = cJSON_GetObjectItemCaseSensitive(s, "change_pct");
  const char *src[2] = {"plant", "model_cvode"};
  const double want[2] = {EFFECTS[e].plant, EFFECTS[e].model};
  char what[160];
  for (int k = 0; k < 2; k++) {
    double lo = want[k] - EFFECT_TOL * fabs(want[k]), hi = want[k] + EFFECT_TOL * fabs(want[k]);
    snprintf(what, sizeof what, "%s change rate outside %.3f..%.3f %% (today's %+.3f %% +-%.0f %%)", src[k], lo, hi,
             want[k], 100.0 * EFFECT_TOL);
    expect(c, num(ch, src[k]) >= lo && num(ch, src[k]) <= hi, what, num(ch, src[k]));
  }
}

static void check_directions(checker *c, const cJSON *a)
{
  char where[96];
  for (int i = 0, e = 0; i < 9; i++) {
    if (i % 3 == 0)
      continue;
    snprintf(where, sizeof where, "effect of %s", EXPECTED[i].name);
    c->where = where;
    check_direction(c, cJSON_GetArrayItem(a, i), cJSON_GetArrayItem(a, i - i % 3));
    expect(c, strcmp(EFFECTS[e].name, EXPECTED[i].name) == 0, "EFFECTS out of the situations' order", e);
    check_effect_size(c, cJSON_GetArrayItem(a, i), e++);
  }
}

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  char *buf = NULL;
  long n;
  if (f == NULL)
    return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
      (buf = malloc((size_t)n + 1)) != NULL) {
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
      free(buf);
      buf = NULL;
    } else {
      buf[n] = '\0';
    }
  }
  fclose(f);
  return buf;
}

/* ------------------------------------------------------------ table.md */

/* Splits a Markdown table line "| a | b |" into trimmed cells (in place).
 * Returns the number of cells. */
static int md_cells(char *line, char **cell, int max)
{
  int n = 0;
  char *p = strchr(line, '|');
  while (p != NULL && n < max) {
    char *q = strchr(p + 1, '|'), *b = p + 1, *e;
    if (q == NULL)
      break;
    *q = '\0';
    while (*b == ' ')
      b++;
    for (e = q; e > b && e[-1] == ' '; e--)
      e[-1] = '\0';
    cell[n++] = b;
    p = q;
  }
  return n;
}

static int is_number(const char *t)
{
  char *end;
  if (*t == '\0')
    return 0;
  (void)strtod(t, &end);
  return *end == '\0';
}

/* One data row of the main table against the JSON's situation i. */
static void check_md_row(checker *c, char **cell, int n, const cJSON *s, int i)
{
  double peak = num(cJSON_GetObjectItemCaseSensitive(s, "plant"), "peak_tilt_deg");
  expect(c, n == TABLE_COLS, "table.md row with the wrong number of cells", n);
  if (n != TABLE_COLS)
    return;
  expect(c, atoi(cell[0]) == EXPECTED[i].series && strcmp(cell[1], EXPECTED[i].name) == 0,
         "table.md row out of order", i);
  for (int k = 2; k < TABLE_COLS - 1; k++)
    expect(c, is_number(cell[k]) || strcmp(cell[k], "-") == 0 || strcmp(cell[k], "n/a") == 0,
           "table.md cell neither a number, - nor n/a", k);
  expect(c, is_number(cell[4]) && fabs(strtod(cell[4], NULL) - peak) <= 0.0051,
         "table.md plant peak differs from the JSON's", strtod(cell[4], NULL));
}

/* The first table of table.md: header, separator, the nine rows. */
static void check_table(checker *c, const char *dir, const cJSON *a)
{
  char path[1024], *text, *line, *save = NULL, *cell[TABLE_COLS + 2];
  int row = 0;
  snprintf(path, sizeof path, "%s/table.md", dir);
  c->where = "table.md";
  if ((text = slurp(path)) == NULL) {
    problem(c, "cannot read", 0);
    return;
  }
  for (line = strtok_r(text, "\n", &save); line != NULL && row < 11; line = strtok_r(NULL, "\n", &save)) {
    int n;
    if (line[0] != '|')
      continue;
    n = md_cells(line, cell, TABLE_COLS + 2);
    if (row == 0)
      expect(c, n == TABLE_COLS && strcmp(cell[1], "situation") == 0, "table.md header", n);
    else if (row == 1)
      expect(c, n == TABLE_COLS && strncmp(cell[0], "---", 3) == 0, "table.md separator", n);
    else
      check_md_row(c, cell, n, cJSON_GetArrayItem(a, row - 2), row - 2);
    row++;
  }
  expect(c, row == 11, "table.md lacks rows of the nine situations", row);
  free(text);
}

/* ------------------------------------------------------------ the runs (CSV) */

/* One CSV: the header, at least two rows of ncol numbers, time increasing. */
static void check_csv(checker *c, const char *dir, const char *name, const char *source, const char *header,
                      int ncol)
{
  char path[1024], *text, *line, *save = NULL;
  int rows = 0, bad = 0;
  double t_prev = -INFINITY;
  snprintf(path, sizeof path, "%s/runs/%s_%s.csv", dir, name, source);
  c->where = path;
  if ((text = slurp(path)) == NULL) {
    problem(c, "cannot read", 0);
    return;
  }
  line = strtok_r(text, "\n", &save);
  expect(c, line != NULL && strcmp(line, header) == 0, "wrong header", 0);
  while ((line = strtok_r(NULL, "\n", &save)) != NULL && !bad) {
    char *p = line, *end;
    double t = strtod(p, &end);
    bad = end == p || !(t > t_prev);
    t_prev = t;
    for (int k = 1; k < ncol && !bad; k++) {
      p = end;
      bad = *p != ',' || (strtod(p + 1, &end), end == p + 1);
    }
    bad |= *end != '\0';
    rows++;
  }
  expect(c, !bad, "a row that is not ncol numbers with the time increasing", rows);
  expect(c, rows >= 2, "fewer than two rows", rows);
  free(text);
}

/* Each situation's runs once: the base ("none") is the first of every series. */
static void check_runs(checker *c, const char *dir)
{
  for (int i = 0; i < 9; i++) {
    if (i > 0 && i % 3 == 0)
      continue;
    check_csv(c, dir, EXPECTED[i].name, "plant", "t_s,tilt_deg,outward_tilt_deg,outward_rate_dps", 4);
    for (int m = 0; m < 2; m++)
      check_csv(c, dir, EXPECTED[i].name, MODELS[m], "t_s,outward_tilt_deg,outward_rate_dps", 3);
  }
}

/* ------------------------------------------------------------ figures */

static unsigned long be32(const unsigned char *b)
{
  return (unsigned long)b[0] << 24 | (unsigned long)b[1] << 16 | (unsigned long)b[2] << 8 | b[3];
}

/* A PNG: signature, an IHDR of 900 x 560, and an IEND chunk at the end. */
static void check_png(checker *c, const char *dir, const char *name)
{
  static const unsigned char SIG[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char IEND[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  unsigned char head[24], tail[12];
  char path[1024];
  FILE *f;
  int ok;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  c->where = path;
  if ((f = fopen(path, "rb")) == NULL) {
    problem(c, "cannot read", 0);
    return;
  }
  ok = fread(head, 1, sizeof head, f) == sizeof head && fseek(f, -12, SEEK_END) == 0 &&
       fread(tail, 1, sizeof tail, f) == sizeof tail;
  fclose(f);
  expect(c, ok && memcmp(head, SIG, 8) == 0 && memcmp(head + 12, "IHDR", 4) == 0, "not a PNG", 0);
  expect(c, ok && be32(head + 16) == 900 && be32(head + 20) == 560, "not 900 x 560", ok ? (double)be32(head + 16) : 0);
  expect(c, ok && memcmp(tail, IEND, 12) == 0, "PNG does not end with IEND (truncated)", 0);
}

static void check_figures(checker *c, const char *dir)
{
  check_png(c, dir, "fig7_tilting_side.png");
  check_png(c, dir, "fig8_other_side.png");
  check_png(c, dir, "fig9_steering.png");
}

/* --tyres: each situation's free body on its tyres tracks the excursion,
 * peaks and changes near the plant; each series' mean error within bound. */
static void check_tyres(checker *c, const cJSON *root, const cJSON *a)
{
  const cJSON *s;
  cJSON_ArrayForEach(s, a)
  {
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(s, "model_tyres"),
                *ch = cJSON_GetObjectItemCaseSensitive(s, "change_pct");
    double dp = num(t, "peak_tilt_deg") - num(cJSON_GetObjectItemCaseSensitive(s, "plant"), "peak_tilt_deg");
    c->where = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(s, "name"));
    expect(c, cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(t, "tracks_excursion")), "tyre model: no excursion", 0);
    expect(c, fabs(dp) <= TYRES_PEAK_BOUND, "tyre model: peak tilt off the plant's by (deg)", dp);
    if (ch != NULL) {
      double d = num(ch, "model_tyres") - num(ch, "plant");
      expect(c, fabs(d) <= TYRES_CHANGE_BOUND, "tyre model: change off the plant's by (points)", d);
    }
  }
  cJSON_ArrayForEach(s, cJSON_GetObjectItemCaseSensitive(root, "series"))
  {
    double e = num(s, "model_tyres_mean_abs_change_error_pct");
    c->where = "series";
    expect(c, e >= 0.0 && e <= TYRES_SERIES_BOUND, "tyre model: series error (points)", e);
  }
}

/* Without --tyres (tyres that grip): the tyre model, which has no lateral
 * force, did not run. */
static void check_no_tyres(checker *c, const cJSON *a)
{
  const cJSON *s;
  cJSON_ArrayForEach(s, a)
  {
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(s, "model_tyres");
    c->where = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(s, "name"));
    expect(c, cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(t, "tracks_excursion")),
           "tyre model ran on tyres that grip", 0);
  }
}

int main(int argc, char **argv)
{
  checker c = {0, "document", 0};
  char json[1024], *text;
  cJSON *root;
  const cJSON *a;
  int plots = 1, tyres = 0;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--no-plots") == 0)
      plots = 0;
    else if (strcmp(argv[i], "--tyres") == 0)
      tyres = 1;
    else
      argc = 0;
  }
  if (argc < 2) {
    fprintf(stderr, "usage: check_reproduce DIR [--no-plots] [--tyres]\n");
    return 2;
  }
  c.tyres = tyres;
  snprintf(json, sizeof json, "%s/reproduce.json", argv[1]);
  if ((text = slurp(json)) == NULL) {
    fprintf(stderr, "check_reproduce: %s: cannot read\n", json);
    return 2;
  }
  root = cJSON_Parse(text);
  free(text);
  if (root == NULL) {
    fprintf(stderr, "check_reproduce: %s: not JSON\n", json);
    return 2;
  }
  all_finite(&c, root, "$");
  a = cJSON_GetObjectItemCaseSensitive(root, "situations");
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 9) {
    fprintf(stderr, "check_reproduce: %s: 'situations' is not an array of nine\n", json);
    c.problems++;
  } else {
    for (int i = 0; i < 9; i++)
      check_situation(&c, cJSON_GetArrayItem(a, i), i);
    check_bases(&c, a);
    if (tyres) {
      check_tyres(&c, root, a);
    } else {
      check_directions(&c, a);
      check_no_tyres(&c, a);
    }
    check_table(&c, argv[1], a);
  }
  check_runs(&c, argv[1]);
  if (plots)
    check_figures(&c, argv[1]);
  cJSON_Delete(root);
  if (c.problems)
    fprintf(stderr, "check_reproduce: %d problem(s)\n", c.problems);
  return c.problems ? 1 : 0;
}
