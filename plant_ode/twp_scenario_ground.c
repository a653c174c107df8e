/* twp_scenario_ground: the "ground" section of a scenario file: slope,
 * friction, obstacles, rough height field, tilt table. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "twp_scenario_internal.h"


static void parse_obstacle(twp__sctx *c, const cJSON *o, const char *p, twm_ground *g)
{
  static const char *const keys[] = {"kind", "x", "y", "length", "width", "radius", "height", NULL};
  static const char *const kinds[] = {"block", "bump", NULL};
  const char *k;
  double x, y, len = 0, wid = 0, rad = 0, h;
  int kind = 0;
  char f[96];
  if (!cJSON_IsObject(o)) {
    twp__sc_fail(c, TWB_EPARSE, p, "must be an object");
    return;
  }
  twp__sc_keys(c, o, p, keys);
  k = twp__sc_str(c, o, p, "kind", 1);
  twp__sc_join(f, sizeof f, p, "kind");
  if (k != NULL)
    kind = twp__sc_pick(c, f, k, kinds, 2);
  twp__sc_qty(c, o, p, "x", TWB_LENGTH, -1e4, 1e4, 1, 0, &x);
  twp__sc_qty(c, o, p, "y", TWB_LENGTH, -1e4, 1e4, 1, 0, &y);
  twp__sc_qty(c, o, p, "height", TWB_LENGTH, -2.0, 2.0, 1, 0, &h);
  if (kind == TWM_OBST_BLOCK) {
    twp__sc_qty(c, o, p, "length", TWB_LENGTH, 0.01, 1e3, 1, 0, &len);
    twp__sc_qty(c, o, p, "width", TWB_LENGTH, 0.01, 1e3, 1, 0, &wid);
  } else {
    twp__sc_qty(c, o, p, "radius", TWB_LENGTH, 0.01, 1e2, 1, 0, &rad);
  }
  if (c->rc != 0)
    return;
  if (kind == TWM_OBST_BLOCK && h <= 0.0)
    twp__sc_fail(c, TWB_EPHYS, p, "a block needs a height > 0 (use a bump with negative height for a pit)");
  else if (twm_ground_add(g, kind, x, y, kind == TWM_OBST_BLOCK ? len / 2 : rad, wid / 2, h) != 0)
    twp__sc_fail(c, TWB_EPHYS, p, "cannot add (more than %d obstacles, or a bad size)",
                 TWM_GROUND_MAX_OBSTACLES);
}

static void parse_obstacles(twp__sctx *c, const cJSON *gj, twp_ground_spec *g)
{
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(gj, "obstacles"), *it;
  int i = 0;
  if (a == NULL)
    return;
  if (!cJSON_IsArray(a)) {
    twp__sc_fail(c, TWB_EPARSE, "ground.obstacles", "must be an array");
    return;
  }
  cJSON_ArrayForEach(it, a)
  {
    char p[64];
    snprintf(p, sizeof p, "ground.obstacles[%d]", i++);
    parse_obstacle(c, it, p, &g->shape);
  }
}

static void parse_rough(twp__sctx *c, const cJSON *gj, twp_ground_spec *g)
{
  static const char *const keys[] = {"rms", "wavelength", "seed", NULL};
  const cJSON *o = twp__sc_obj(c, gj, "ground", "rough");
  double seed = 0;
  g->rough_rms = 0.0;
  g->rough_length = 1.0;
  if (o == NULL)
    return;
  twp__sc_keys(c, o, "ground.rough", keys);
  twp__sc_qty(c, o, "ground.rough", "rms", TWB_LENGTH, 0.0, 0.5, 1, 0, &g->rough_rms);
  twp__sc_qty(c, o, "ground.rough", "wavelength", TWB_LENGTH, 0.2, 100.0, 1, 0, &g->rough_length);
  twp__sc_num(c, o, "ground.rough", "seed", 0, 9007199254740991.0, 0, 1, &seed);
  g->rough_seed = (uint64_t)seed;
}

static void parse_extent(twp__sctx *c, const cJSON *gj, twp_ground_spec *g)
{
  static const double def[4] = {-20.0, 80.0, -10.0, 10.0};
  memcpy(g->extent, def, sizeof def);
  if (!twp__sc_array(c, gj, "ground", "extent", TWB_LENGTH, 4, -INFINITY, INFINITY, 0, g->extent))
    return;
  if (!(g->extent[1] > g->extent[0] + 1.0 && g->extent[3] > g->extent[2] + 1.0))
    twp__sc_fail(c, TWB_EPHYS, "ground.extent", "needs x1 > x0 + 1 and y1 > y0 + 1 in [[x0, x1, y0, y1], \"m\"]");
}

static void parse_tilt(twp__sctx *c, const cJSON *gj, twp_ground_spec *g)
{
  static const char *const keys[] = {"rate", "start", "max", NULL};
  const cJSON *o = twp__sc_obj(c, gj, "ground", "tilt");
  g->tilt_rate = 0.0; /* no tilt table */
  g->tilt_start = 0.0;
  g->tilt_max = 0.0;
  if (o == NULL)
    return;
  twp__sc_keys(c, o, "ground.tilt", keys);
  twp__sc_qty(c, o, "ground.tilt", "rate", TWB_ANGULAR_RATE,
              -10.0 * TWB_RAD_PER_DEG, 10.0 * TWB_RAD_PER_DEG, 1, 0, &g->tilt_rate);
  twp__sc_qty(c, o, "ground.tilt", "start", TWB_TIME, 0.0, 1e4, 0, 0, &g->tilt_start);
  twp__sc_qty(c, o, "ground.tilt", "max", TWB_ANGLE,
              0.0, 89.0 * TWB_RAD_PER_DEG, 0, 80.0 * TWB_RAD_PER_DEG, &g->tilt_max);
}

void twp__sc_ground(twp__sctx *c, const cJSON *d, twp_ground_spec *g)
{
  static const char *const keys[] = {"slope", "slope_heading", "friction", "obstacles", "rough",
                                     "extent", "cell", "tilt", NULL};
  const cJSON *gj = twp__sc_obj(c, d, "", "ground");
  double slope = 0, heading = 90.0 * TWB_RAD_PER_DEG;
  memset(g, 0, sizeof *g);
  twm_ground_flat(&g->shape);
  g->friction = 1.0;
  g->cell = 0.1;
  parse_extent(c, gj, g);
  parse_tilt(c, gj, g);
  parse_rough(c, gj, g);
  if (gj == NULL)
    return;
  twp__sc_keys(c, gj, "ground", keys);
  twp__sc_qty(c, gj, "ground", "slope", TWB_ANGLE,
              -45.0 * TWB_RAD_PER_DEG, 45.0 * TWB_RAD_PER_DEG, 0, 0, &slope);
  twp__sc_qty(c, gj, "ground", "slope_heading", TWB_ANGLE,
              -360.0 * TWB_RAD_PER_DEG, 360.0 * TWB_RAD_PER_DEG, 0, 90.0 * TWB_RAD_PER_DEG, &heading);
  twp__sc_num(c, gj, "ground", "friction", 0.05, 5.0, 0, 1.0, &g->friction);
  twp__sc_qty(c, gj, "ground", "cell", TWB_LENGTH, 0.02, 1.0, 0, 0.1, &g->cell);
  twm_ground_set_slope(&g->shape, slope, heading);
  parse_obstacles(c, gj, g);
}
