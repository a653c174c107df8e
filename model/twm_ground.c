/* twm_ground: height function and normals of a sloped plane with blocks and
 * raised-cosine bumps (frame G, z up). */
#include "twm_ground.h"

#include <math.h>

#include "twb_math.h"
#include "twm_types.h"

void twm_ground_flat(twm_ground *g)
{
  g->z0 = 0.0;
  g->slope_x = 0.0;
  g->slope_y = 0.0;
  g->n_obstacles = 0;
}

void twm_ground_set_slope(twm_ground *g, double angle, double heading)
{
  double t = tan(angle);
  g->slope_x = t * cos(heading);
  g->slope_y = t * sin(heading);
}

int twm_ground_add(twm_ground *g, int kind, double x, double y, double half_x,
                   double half_y, double height)
{
  if (!g || (kind != TWM_OBST_BLOCK && kind != TWM_OBST_BUMP))
    return TWB_EINVAL;
  if (!isfinite(x) || !isfinite(y) || !isfinite(height) || !(half_x > 0.0) || !isfinite(half_x))
    return TWB_EINVAL;
  if (kind == TWM_OBST_BLOCK && (!(half_y > 0.0) || !isfinite(half_y)))
    return TWB_EINVAL;
  if (g->n_obstacles < 0 || g->n_obstacles >= TWM_GROUND_MAX_OBSTACLES)
    return TWB_ENOMEM;
  twm_obstacle *o = &g->obstacle[g->n_obstacles++];
  o->kind = kind;
  o->x = x;
  o->y = y;
  o->half_x = half_x;
  o->half_y = kind == TWM_OBST_BLOCK ? half_y : half_x;
  o->height = height;
  return TWB_OK;
}

/* Height of obstacle o at (x, y) above the plane and its gradient (dz/dx,
 * dz/dy); returns 0 where (x, y) is outside its footprint. */
static int obstacle_eval(const twm_obstacle *o, double x, double y, double *h, double grad[2])
{
  double dx = x - o->x, dy = y - o->y;
  grad[0] = grad[1] = 0.0;
  if (o->kind == TWM_OBST_BLOCK) {
    if (fabs(dx) > o->half_x || fabs(dy) > o->half_y)
      return 0;
    *h = o->height;
    return 1;
  }
  double d = sqrt(dx * dx + dy * dy), R = o->half_x;
  if (d >= R)
    return 0;
  double k = M_PI / R;
  *h = 0.5 * o->height * (1.0 + cos(k * d));
  if (d > 0.0) { /* dh/dd = -h0 k sin(k d) / 2, along the radial unit vector */
    double dhdd = -0.5 * o->height * k * sin(k * d);
    grad[0] = dhdd * dx / d;
    grad[1] = dhdd * dy / d;
  }
  return 1;
}

/* Height above the plane of the highest obstacle covering (x, y) (0 if
 * none) and that obstacle's gradient. */
static double obstacles_eval(const twm_ground *g, double x, double y, double grad[2])
{
  double best = 0.0;
  int found = 0;
  grad[0] = grad[1] = 0.0;
  for (int i = 0; i < g->n_obstacles && i < TWM_GROUND_MAX_OBSTACLES; i++) {
    double h = 0.0, gr[2];
    if (!obstacle_eval(&g->obstacle[i], x, y, &h, gr))
      continue;
    if (!found || h > best) {
      best = h;
      grad[0] = gr[0];
      grad[1] = gr[1];
      found = 1;
    }
  }
  return best;
}

double twm_ground_height(const twm_ground *g, double x, double y)
{
  double grad[2];
  return g->z0 + g->slope_x * x + g->slope_y * y + obstacles_eval(g, x, y, grad);
}

void twm_ground_normal(const twm_ground *g, double x, double y, double n[3])
{
  double grad[2];
  (void)obstacles_eval(g, x, y, grad);
  double gx = g->slope_x + grad[0], gy = g->slope_y + grad[1];
  double len = sqrt(gx * gx + gy * gy + 1.0);
  n[0] = -gx / len;
  n[1] = -gy / len;
  n[2] = 1.0 / len;
}

#define FOOT_ITERS 12
#define FOOT_TOL 1e-10 /* m */

/* Iterate "drop c onto the tangent plane at the current foot" (exact on a
 * plane in one step). */
double twm_ground_foot(const twm_ground *g, const double c[3], double n[3])
{
  double x = c[0], y = c[1], d = 0.0;
  for (int it = 0; it < FOOT_ITERS; it++) {
    double s[3] = {x, y, twm_ground_height(g, x, y)}, diff[3];
    twm_ground_normal(g, x, y, n);
    twb_axpy(c, -1.0, s, diff);
    d = twb_dot(diff, n);
    double nx = c[0] - d * n[0], ny = c[1] - d * n[1];
    double step = fabs(nx - x) + fabs(ny - y);
    x = nx;
    y = ny;
    if (step < FOOT_TOL)
      break;
  }
  return d;
}
