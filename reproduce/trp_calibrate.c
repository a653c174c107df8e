/* trp_calibrate: the one declared calibration of the reproduction. The
 * paper does not give its obstacle's shape; its height is fitted on the
 * no-adjustment run alone, to the paper's ADAMS peak tilt, and the six
 * adjustments are then out of sample. The runs at a height other than the
 * shipped one use scenarios written for it: each extends its shipped file
 * and replaces the hump's height. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "trp_internal.h"
#include "twb_error.h"

#define FIT_LO 0.05   /* m: bracket of the fitted height */
#define FIT_HI 0.60
#define FIT_TOL 5e-4  /* m: the bracket's width at the end */

/* The shipped file of situation sit: paper_X.json or paper_X_adams.json. */
static int shipped(const trp_options *o, const trp_situation *sit, char *buf, size_t len)
{
  size_t n = strlen(sit->file) - strlen(".json");
  if (snprintf(buf, len, "%s/%.*s%s.json", o->dir, (int)n, sit->file, o->adams ? "_adams" : "") < (int)len)
    return 0;
  fprintf(stderr, TRP_PROG ": --scenarios %s: path too long\n", o->dir);
  return 2;
}

int trp__scenario_path(const trp_options *o, const trp_situation *sit, char *buf, size_t len)
{
  if (isnan(o->hump_height))
    return shipped(o, sit, buf, len);
  if (snprintf(buf, len, "%s/%s", o->tmp, sit->file) < (int)len)
    return 0;
  fprintf(stderr, TRP_PROG ": %s: path too long\n", o->tmp);
  return 2;
}

/* The base scenario's obstacles with every bump's height set to h, or NULL
 * (said on stderr). */
static cJSON *obstacles_at(const trp_options *o, double h)
{
  char path[TWP_PATH_MAX];
  char *text = NULL;
  cJSON *doc = NULL, *obs = NULL, *b;
  FILE *f;
  long len;
  snprintf(path, sizeof path, "%s/%s", o->dir, trp__situation[0].file);
  if ((f = fopen(path, "rb")) == NULL || fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 ||
      fseek(f, 0, SEEK_SET) != 0 || (text = calloc(1, (size_t)len + 1)) == NULL ||
      fread(text, 1, (size_t)len, f) != (size_t)len) {
    fprintf(stderr, TRP_PROG ": %s: %s\n", path, f ? "cannot read" : strerror(errno));
    goto out;
  }
  doc = cJSON_Parse(text);
  obs = cJSON_DetachItemFromObjectCaseSensitive(cJSON_GetObjectItemCaseSensitive(doc, "ground"), "obstacles");
  if (!cJSON_IsArray(obs) || cJSON_GetArraySize(obs) == 0) {
    fprintf(stderr, TRP_PROG ": %s: no ground.obstacles to take the hump's height from\n", path);
    cJSON_Delete(obs);
    obs = NULL;
    goto out;
  }
  cJSON_ArrayForEach(b, obs)
  {
    cJSON *q = cJSON_CreateArray();
    cJSON_AddItemToArray(q, cJSON_CreateNumber(h));
    cJSON_AddItemToArray(q, cJSON_CreateString("m"));
    cJSON_ReplaceItemInObjectCaseSensitive(b, "height", q);
  }
out:
  if (f != NULL)
    fclose(f);
  free(text);
  cJSON_Delete(doc);
  return obs;
}

/* One variant file: extends the shipped one (absolute path), obstacles replaced. */
static int write_variant(const trp_options *o, const trp_situation *sit, const cJSON *obs)
{
  char ship[TWP_PATH_MAX], abs[PATH_MAX], out[TWP_PATH_MAX];
  cJSON *doc = cJSON_CreateObject(), *ground = cJSON_AddObjectToObject(doc, "ground");
  char *text;
  int rc = shipped(o, sit, ship, sizeof ship);
  if (rc == 0 && realpath(ship, abs) == NULL) {
    fprintf(stderr, TRP_PROG ": %s: %s\n", ship, strerror(errno));
    rc = 2;
  }
  if (rc == 0) {
    cJSON_AddStringToObject(doc, "extends", abs);
    cJSON_AddItemToObject(ground, "obstacles", cJSON_Duplicate(obs, 1));
    rc = trp__scenario_path(o, sit, out, sizeof out);
    text = rc == 0 ? cJSON_Print(doc) : NULL;
    FILE *f = text ? trp__open_out(out) : NULL;
    rc = rc ? rc : f == NULL || fputs(text, f) < 0;
    if (f != NULL)
      rc |= trp__close_out(f, out);
    free(text);
  }
  cJSON_Delete(doc);
  return rc;
}

int trp__write_variants(trp_options *o)
{
  cJSON *obs;
  int rc = 0;
  if (o->tmp[0] == '\0') {
    snprintf(o->tmp, sizeof o->tmp, "/tmp/tiltwin-reproduce.XXXXXX");
    if (mkdtemp(o->tmp) == NULL) {
      fprintf(stderr, TRP_PROG ": %s: %s\n", o->tmp, strerror(errno));
      o->tmp[0] = '\0';
      return 1;
    }
  }
  if ((obs = obstacles_at(o, o->hump_height)) == NULL)
    return 2;
  for (int i = 0; i < TRP_NSIT && rc == 0; i++)
    rc = write_variant(o, &trp__situation[i], obs);
  cJSON_Delete(obs);
  return rc;
}

void trp__remove_variants(trp_options *o)
{
  char path[TWP_PATH_MAX + 64];
  if (o->tmp[0] == '\0')
    return;
  for (int i = 0; i < TRP_NSIT; i++)
    if (snprintf(path, sizeof path, "%s/%s", o->tmp, trp__situation[i].file) < (int)sizeof path)
      (void)unlink(path);
  (void)rmdir(o->tmp);
  o->tmp[0] = '\0';
}

/* The plant's first peak (deg, the paper's sign) on the no-adjustment run at height h. */
static int peak_at(trp_options *o, double h, double *peak)
{
  trp_plant_result p;
  char path[TWP_PATH_MAX];
  int rc;
  o->hump_height = h;
  if ((rc = trp__write_variants(o)) != 0 || (rc = trp__scenario_path(o, &trp__situation[0], path, sizeof path)) != 0)
    return rc;
  memset(&p, 0, sizeof p);
  rc = trp__run_plant(path, 1, 0, &p);
  if (rc == 0)
    *peak = -p.sc.tilting_side * p.x.peak_tilt / TWB_RAD_PER_DEG;
  trp__free_plant(&p);
  return rc;
}

int trp__calibrate(trp_options *o, double *fitted, double *peak)
{
  const double want = trp__situation[0].adams_peak.v; /* deg, negative: to the left */
  double lo = FIT_LO, hi = FIT_HI, p_lo, p_hi, p;
  int rc = peak_at(o, lo, &p_lo);
  rc = rc ? rc : peak_at(o, hi, &p_hi);
  if (rc != 0)
    return rc;
  if (!((p_lo - want) * (p_hi - want) < 0.0)) {
    fprintf(stderr, TRP_PROG ": --calibrate: the plant's peak tilt is %.2f deg at %.2f m and %.2f deg at %.2f m: "
                    "the paper's %.2f deg is not between\n", p_lo, lo, p_hi, hi, want);
    return 1;
  }
  while (hi - lo > FIT_TOL) { /* |peak| grows with the height */
    double mid = 0.5 * (lo + hi);
    if ((rc = peak_at(o, mid, &p)) != 0)
      return rc;
    if ((p - want) * (p_lo - want) > 0.0)
      lo = mid, p_lo = p;
    else
      hi = mid;
  }
  *fitted = 0.5 * (lo + hi);
  return peak_at(o, *fitted, peak);
}

void trp__setup_line(const trp_options *o, char *buf, size_t len)
{
  const char *tyre = o->adams ? "the paper's ADAMS tyre (paper_*_adams: Fiala, no cornering stiffness, no damping; the "
                                "model's frame does not yaw, no tyre can turn it)"
                              : "tyres that grip (the plant's stick mode; the model's machine drives on without side slip)";
  if (o->calibrate && !isnan(o->hump_height))
    snprintf(buf, len, "setup: %s; CALIBRATED: the hump's height fitted to %.4f m on the no-adjustment run alone (plant "
                       "peak %.2f deg against the paper's ADAMS %s deg); the six adjustments are out of sample",
             tyre, o->hump_height, o->fitted_peak, trp__situation[0].adams_peak.text);
  else if (!isnan(o->hump_height))
    snprintf(buf, len, "setup: %s; the hump's height set to %.4f m", tyre, o->hump_height);
  else
    snprintf(buf, len, "setup: %s; the scenarios' hump (uncalibrated)", tyre);
}
