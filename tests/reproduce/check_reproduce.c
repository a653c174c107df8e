/* check_reproduce: checks the JSON that tiltwin-reproduce wrote: it parses,
 * all nine situations are present, every number is finite and every value
 * physically sane (docs/reproduce.md, "What the test checks"). It does not
 * check the paper's findings: those are reported, not required.
 * Usage: check_reproduce FILE.json; exit 0 when sane, 1 with one line per
 * problem, 2 when the file cannot be read or parsed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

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
     * excursion: a finding (tracks_excursion), not a fault of the run */
    if (it->string != NULL && strcmp(it->string, "twin_engine") == 0)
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
  expect(c, cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(m, "tips_over")), "model predicts a tip-over", 1);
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

int main(int argc, char **argv)
{
  checker c = {0, "document"};
  char *text;
  cJSON *root;
  const cJSON *a;
  if (argc != 2) {
    fprintf(stderr, "usage: check_reproduce FILE.json\n");
    return 2;
  }
  if ((text = slurp(argv[1])) == NULL) {
    fprintf(stderr, "check_reproduce: %s: cannot read\n", argv[1]);
    return 2;
  }
  root = cJSON_Parse(text);
  free(text);
  if (root == NULL) {
    fprintf(stderr, "check_reproduce: %s: not JSON\n", argv[1]);
    return 2;
  }
  all_finite(&c, root, "$");
  a = cJSON_GetObjectItemCaseSensitive(root, "situations");
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 9) {
    fprintf(stderr, "check_reproduce: %s: 'situations' is not an array of nine\n", argv[1]);
    c.problems++;
  } else {
    for (int i = 0; i < 9; i++)
      check_situation(&c, cJSON_GetArrayItem(a, i), i);
    check_bases(&c, a);
  }
  cJSON_Delete(root);
  if (c.problems)
    fprintf(stderr, "check_reproduce: %d problem(s)\n", c.problems);
  return c.problems ? 1 : 0;
}
