/* twc_gen: enumerates a campaign's runs and writes each one's scenario file. */
#define _POSIX_C_SOURCE 200809L
#include "twc_gen.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "twb_error.h"
#include "twb_quantity.h"
#include "twp_rng.h"

#define PI 3.14159265358979323846

/* A 64-bit value from a seed and a path of small integers (instance, repetition, ...). */
static uint64_t derive(uint64_t seed, int a, int b, int c)
{
  twp_rng r;
  twp_rng_seed(&r, seed ^ ((uint64_t)(unsigned)a << 40) ^ ((uint64_t)(unsigned)b << 20) ^ (uint64_t)(unsigned)c);
  return twp_rng_next(&r);
}

static double draw(twp_rng *r, twc_range g)
{
  return g.lo == g.hi ? g.lo : g.lo + (g.hi - g.lo) * twp_rng_uniform(r);
}

static cJSON *qty(double v, const char *unit)
{
  cJSON *a = cJSON_CreateArray();
  cJSON_AddItemToArray(a, cJSON_CreateNumber(v));
  cJSON_AddItemToArray(a, cJSON_CreateString(unit));
  return a;
}

static cJSON *qty_list(const double *v, int n, const char *unit)
{
  cJSON *a = cJSON_CreateArray();
  cJSON_AddItemToArray(a, cJSON_CreateDoubleArray(v, n));
  cJSON_AddItemToArray(a, cJSON_CreateString(unit));
  return a;
}

/* ------------------------------------------------------------ ground */

/* The instance's ground and speed, drawn in a fixed order from its own seed,
 * into doc; what was drawn into r's columns. Path along +x, the slope rising
 * to the left (so "tilting" is right), stones within the wheels' reach. */
static void gen_ground(const twc_gen *g, uint64_t seed, double duration, cJSON *doc, twc_run *r)
{
  twp_rng rng;
  cJSON *gr = cJSON_AddObjectToObject(doc, "ground"), *ob, *in = cJSON_AddObjectToObject(doc, "initial");
  double reach, ext[4];
  twp_rng_seed(&rng, seed);
  r->rough_rms = draw(&rng, g->rough_rms);
  double wl = draw(&rng, g->wavelength);
  r->slope = draw(&rng, g->slope);
  r->speed = draw(&rng, g->speed);
  r->bumps = g->bumps_lo + (int)floor((g->bumps_hi - g->bumps_lo + 1) * twp_rng_uniform(&rng));
  uint64_t rough_seed = twp_rng_next(&rng) >> 33;
  reach = fmax(10.0, r->speed * duration + 10.0);
  ext[0] = -10.0, ext[1] = reach, ext[2] = -10.0, ext[3] = 10.0;
  cJSON_AddItemToObject(in, "speed", qty(r->speed, "m/s"));
  cJSON_AddItemToObject(gr, "slope", qty(r->slope, "rad"));
  cJSON_AddItemToObject(gr, "slope_heading", qty(0.5 * PI, "rad"));
  if (r->slope > 0.0)
    cJSON_AddStringToObject(doc, "tilting_side", "right");
  if (r->rough_rms > 0.0) {
    cJSON *ro = cJSON_AddObjectToObject(gr, "rough");
    cJSON_AddItemToObject(ro, "rms", qty(r->rough_rms, "m"));
    cJSON_AddItemToObject(ro, "wavelength", qty(wl, "m"));
    cJSON_AddNumberToObject(ro, "seed", (double)rough_seed);
    cJSON_AddItemToObject(gr, "extent", qty_list(ext, 4, "m"));
    cJSON_AddItemToObject(gr, "cell", qty(0.1, "m"));
  }
  ob = cJSON_AddArrayToObject(gr, "obstacles");
  for (int i = 0; i < r->bumps; i++) {
    cJSON *b = cJSON_CreateObject();
    cJSON_AddStringToObject(b, "kind", "bump");
    cJSON_AddItemToObject(b, "x", qty(3.0 + (reach - 13.0) * twp_rng_uniform(&rng), "m"));
    cJSON_AddItemToObject(b, "y", qty(-1.6 + 3.2 * twp_rng_uniform(&rng), "m"));
    cJSON_AddItemToObject(b, "radius", qty(draw(&rng, g->bump_radius), "m"));
    cJSON_AddItemToObject(b, "height", qty(draw(&rng, g->bump_height), "m"));
    cJSON_AddItemToArray(ob, b);
  }
}

/* ------------------------------------------------------------ faults */

static const char *si_unit(const twc_fault *ft)
{
  static const twb_kind SENS[TWP_SENS_KINDS] = {TWB_ANGULAR_RATE, TWB_ACCEL, TWB_ANGLE, TWB_ANGLE, TWB_ANGLE};
  return twb_kind_si(SENS[ft->sensor]);
}

/* The scenario's fault object for the run's magnitude m and onset t. */
static cJSON *fault_json(const twc_fault *ft, double m, double t)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddItemToObject(o, "t", qty(t, "s"));
  if (isfinite(ft->duration))
    cJSON_AddItemToObject(o, "duration", qty(ft->duration, "s"));
  cJSON_AddStringToObject(o, "kind", twp_fault_name(ft->kind));
  if (ft->sensor >= 0) {
    cJSON_AddStringToObject(o, "sensor", twp_sensor_name(ft->sensor));
    if (ft->sensor != TWP_SENS_ARTIC_ANGLE)
      cJSON_AddNumberToObject(o, "index", ft->index);
    if (ft->kind != TWP_FAULT_SENSOR_FREEZE)
      cJSON_AddItemToObject(o, "value", qty(m, si_unit(ft)));
    return o;
  }
  switch (ft->kind) {
  case TWP_FAULT_LEG_WEAKEN: cJSON_AddNumberToObject(o, "factor", m); /* fall through */
  case TWP_FAULT_LEG_STALL:
  case TWP_FAULT_LEG_COLLAPSE: cJSON_AddNumberToObject(o, "leg", ft->index); break;
  case TWP_FAULT_TYRE_LOSS:
    cJSON_AddNumberToObject(o, "wheel", ft->index);
    cJSON_AddNumberToObject(o, "factor", m);
    break;
  case TWP_FAULT_PAYLOAD_SHIFT:
    cJSON_AddItemToObject(o, "mass", qty(m, "kg"));
    cJSON_AddItemToObject(o, "pos", qty_list(ft->pos, 3, "m"));
    break;
  case TWP_FAULT_DROP_SAMPLES: cJSON_AddNumberToObject(o, "probability", m); break;
  case TWP_FAULT_DELAY_SAMPLES: cJSON_AddItemToObject(o, "delay", qty(m, "s")); break;
  default: break;
  }
  return o;
}

/* ------------------------------------------------------------ files */

typedef struct gctx {
  const twc_spec *s;
  const char *dir;
  char base_abs[TWC_MAX_SCEN][PATH_MAX];
  double base_duration[TWC_MAX_SCEN]; /* s */
  twp_scenario *tmp;
  char *err;
  size_t errlen;
} gctx;

static int write_text(const char *path, const char *text, char *err, size_t errlen)
{
  FILE *f = fopen(path, "w");
  int bad;
  if (f == NULL) {
    snprintf(err, errlen, "%s: %s", path, strerror(errno));
    return TWB_EIO;
  }
  bad = fputs(text, f) == EOF || fputc('\n', f) == EOF;
  if ((fclose(f) != 0) | bad) {
    snprintf(err, errlen, "%s: write failed", path);
    return TWB_EIO;
  }
  return 0;
}

/* Writes run r's scenario file and checks that the plant loads it. */
static int write_scenario(gctx *g, twc_run *r)
{
  const twc_spec *s = g->s;
  const twc_scen *sc = &s->scen[r->scen];
  const twc_fault *ft = &s->fault[r->fault];
  double dur = s->duration > 0 ? s->duration : g->base_duration[r->scen];
  char name[64], msg[512], *text;
  cJSON *doc = cJSON_CreateObject(), *fl, *fleet;
  int rc;
  snprintf(r->scenario, sizeof r->scenario, "%s/scenarios/run-%06zu.json", g->dir, r->index);
  snprintf(name, sizeof name, "%s-%d", sc->label, r->instance);
  cJSON_AddStringToObject(doc, "extends", g->base_abs[r->scen]);
  cJSON_AddStringToObject(doc, "name", name);
  cJSON_AddNumberToObject(doc, "seed", (double)r->seed);
  if (s->duration > 0)
    cJSON_AddItemToObject(doc, "duration", qty(s->duration, "s"));
  fleet = cJSON_AddObjectToObject(doc, "fleet");
  cJSON_AddNumberToObject(fleet, "base_id", 1);
  cJSON_AddNumberToObject(fleet, "count", 1);
  r->rough_rms = r->slope = r->speed = NAN;
  r->bumps = -1;
  if (sc->gen.count > 0)
    gen_ground(&sc->gen, derive(s->seed, r->scen, r->instance, 0x67), dur, doc, r);
  fl = cJSON_AddArrayToObject(doc, "faults");
  if (ft->kind != TWC_NOFAULT)
    cJSON_AddItemToArray(fl, fault_json(ft, ft->mag[r->mag], ft->onset[r->onset]));
  text = cJSON_Print(doc);
  cJSON_Delete(doc);
  if (text == NULL) {
    snprintf(g->err, g->errlen, "out of memory writing %s", r->scenario);
    return TWB_ENOMEM;
  }
  rc = write_text(r->scenario, text, g->err, g->errlen);
  free(text);
  if (rc == 0 && (rc = twp_scenario_load(r->scenario, NULL, g->tmp, msg, sizeof msg)) != 0) {
    snprintf(g->err, g->errlen, "%s", msg);
    rc = TWB_EPARSE;
  }
  return rc;
}

static int prepare(gctx *g)
{
  char sub[TWP_PATH_MAX + 16];
  snprintf(sub, sizeof sub, "%s/scenarios", g->dir);
  if ((mkdir(g->dir, 0777) != 0 && errno != EEXIST) || (mkdir(sub, 0777) != 0 && errno != EEXIST)) {
    snprintf(g->err, g->errlen, "%s: %s", sub, strerror(errno));
    return TWB_EIO;
  }
  for (int i = 0; i < g->s->n_scen; i++) {
    char msg[512];
    if (realpath(g->s->scen[i].path, g->base_abs[i]) == NULL) {
      snprintf(g->err, g->errlen, "%s: %s", g->s->scen[i].path, strerror(errno));
      return TWB_EIO;
    }
    if (twp_scenario_load(g->base_abs[i], NULL, g->tmp, msg, sizeof msg) != 0) {
      snprintf(g->err, g->errlen, "%s", msg);
      return TWB_EPARSE;
    }
    g->base_duration[i] = g->tmp->duration;
  }
  return 0;
}

static size_t count_runs(const twc_spec *s)
{
  size_t per_scen = 0, faults = 0;
  for (int i = 0; i < s->n_scen; i++)
    per_scen += (size_t)(s->scen[i].gen.count > 0 ? s->scen[i].gen.count : 1);
  for (int f = 0; f < s->n_fault; f++)
    faults += (size_t)s->fault[f].n_mag * (size_t)s->fault[f].n_onset;
  return per_scen * faults * (size_t)s->repeat * (size_t)(s->sweep.param >= 0 ? s->sweep.n : 1) *
         (size_t)(s->n_dist - twc_dist_first(s));
}

/* The runs of one grid cell but the disturbance, from *k on: one per network
 * or process fault, after one without any (a baseline, or none given). */
static int fill_dist(gctx *g, twc_run *runs, size_t *k, const twc_run *cell)
{
  const twc_spec *s = g->s;
  int rc = 0, last = s->n_dist > 0 ? s->n_dist - 1 : -1;
  for (int d = twc_dist_first(s); d <= last && rc == 0; d++, (*k)++) {
    twc_run *r = &runs[*k];
    *r = *cell;
    r->index = *k;
    r->dist = d;
    r->seed = derive(s->seed, r->scen, r->instance, r->rep) >> 11; /* < 2^53: exact in JSON */
    rc = write_scenario(g, r);
  }
  return rc;
}

/* The grid, outermost first: sweep value, scenario, instance, fault,
 * magnitude, onset, repetition, network or process fault. */
static int fill(gctx *g, twc_run *runs)
{
  const twc_spec *s = g->s;
  size_t k = 0;
  int rc = 0, nsw = s->sweep.param >= 0 ? s->sweep.n : 1;
  for (int w = 0; w < nsw; w++)
    for (int sc = 0; sc < s->n_scen; sc++)
      for (int in = 0; in < (s->scen[sc].gen.count > 0 ? s->scen[sc].gen.count : 1); in++)
        for (int f = 0; f < s->n_fault; f++)
          for (int m = 0; m < s->fault[f].n_mag; m++)
            for (int o = 0; o < s->fault[f].n_onset; o++)
              for (int rep = 0; rep < s->repeat && rc == 0; rep++) {
                twc_run cell = {.scen = sc, .instance = in, .fault = f, .mag = m, .onset = o, .rep = rep,
                                .sweep = s->sweep.param >= 0 ? w : -1};
                rc = fill_dist(g, runs, &k, &cell);
              }
  return rc;
}

int twc_gen_host_scenario(const twc_run *r, const twc_host *h, char *out, size_t outlen, char *err,
                          size_t errlen)
{
  cJSON *doc = cJSON_CreateObject(), *fleet;
  char *text;
  int rc;
  size_t n = strlen(r->scenario);
  if (doc == NULL) {
    snprintf(err, errlen, "out of memory");
    return TWB_ENOMEM;
  }
  if ((size_t)snprintf(out, outlen, "%.*s-%s.json", (int)(n > 5 ? n - 5 : n), r->scenario, h->name) >= outlen) {
    snprintf(err, errlen, "%s: path too long for host %s", r->scenario, h->name);
    cJSON_Delete(doc);
    return TWB_EIO;
  }
  const char *base = strrchr(r->scenario, '/');
  cJSON_AddStringToObject(doc, "extends", base != NULL ? base + 1 : r->scenario); /* beside it */
  fleet = cJSON_AddObjectToObject(doc, "fleet");
  cJSON_AddNumberToObject(fleet, "base_id", h->first_id);
  cJSON_AddNumberToObject(fleet, "count", h->vehicles);
  cJSON_AddItemToObject(fleet, "stagger", qty(0.0, "s"));
  text = cJSON_Print(doc);
  cJSON_Delete(doc);
  if (text == NULL) {
    snprintf(err, errlen, "out of memory writing %s", out);
    return TWB_ENOMEM;
  }
  rc = write_text(out, text, err, errlen);
  free(text);
  return rc;
}

int twc_gen_runs(const twc_spec *s, const char *dir, twc_run **runs, size_t *n, char *err, size_t errlen)
{
  gctx *g = calloc(1, sizeof *g);
  int rc;
  *runs = NULL;
  *n = 0;
  if (g == NULL || (g->tmp = malloc(sizeof *g->tmp)) == NULL) {
    free(g);
    snprintf(err, errlen, "out of memory");
    return TWB_ENOMEM;
  }
  g->s = s, g->dir = dir, g->err = err, g->errlen = errlen;
  *n = count_runs(s);
  if ((rc = prepare(g)) == 0 && (*runs = calloc(*n ? *n : 1, sizeof **runs)) == NULL) {
    snprintf(err, errlen, "out of memory for %zu runs", *n);
    rc = TWB_ENOMEM;
  }
  if (rc == 0)
    rc = fill(g, *runs);
  if (rc != 0) {
    free(*runs);
    *runs = NULL;
    *n = 0;
  }
  free(g->tmp);
  free(g);
  return rc;
}
