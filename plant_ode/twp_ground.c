/* twp_ground: ODE geoms of the scenario ground and the tyre-ground contact. */
#include "twp_ground.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "twb_math.h"
#include "twm_types.h"
#include "twp_rng.h"

#define ROUGH_WAVES 24      /* cosine waves summed for rough ground */
#define MAX_CONTACTS 8      /* contacts asked of one tyre-block pair */
#define SEARCH_HALF 2       /* nearest-point search grid: (2 SEARCH_HALF + 1)^2 samples under a tyre */
#define REFINE_STEPS 20     /* most Gauss-Newton steps after the grid search */
#define FOOT_TOL 1e-9       /* m, they stop when the distance falls by less */
#define BLOCK_FOOTING 0.5   /* m, blocks reach this far below the plane so no tyre falls into one */

typedef struct wave {
  double kx, ky; /* 1/m, wave vector */
  double phase;  /* rad */
  double amp;    /* m */
} wave;

struct twp_ground {
  twp_ground_spec spec;
  twm_ground smooth;   /* the plane and bumps (blocks are ODE boxes) */
  wave waves[ROUGH_WAVES];
  int n_waves;
  int n_geoms;
  dGeomID geom[TWM_GROUND_MAX_OBSTACLES]; /* boxes of the blocks */
  double *rough;       /* rough-ground height field samples (m), nx * ny, row-major in y */
  int nx, ny;
};

static void make_waves(twp_ground *g)
{
  twp_rng r;
  const twp_ground_spec *s = &g->spec;
  if (s->rough_rms <= 0.0)
    return;
  twp_rng_seed(&r, s->rough_seed);
  g->n_waves = ROUGH_WAVES;
  for (int i = 0; i < ROUGH_WAVES; i++) {
    double dir = 2.0 * TWB_PI * twp_rng_uniform(&r);
    double lambda = s->rough_length * pow(2.0, 2.0 * twp_rng_uniform(&r) - 1.0); /* one octave either side */
    double k = 2.0 * TWB_PI / lambda;
    g->waves[i].kx = k * cos(dir);
    g->waves[i].ky = k * sin(dir);
    g->waves[i].phase = 2.0 * TWB_PI * twp_rng_uniform(&r);
    g->waves[i].amp = s->rough_rms * sqrt(2.0 / ROUGH_WAVES); /* RMS of the sum = rough_rms */
  }
}

/* Adds every wave to the zeroed field: at each sample (x_i, y_j) the sum over
 * the waves, in their order, of amp cos(kx x_i + ky y_j + phase), each cosine
 * from the angle-sum identity
 * cos(a_i + b_j) = cos a_i cos b_j - sin a_i sin b_j with a_i = kx x_i and
 * b_j = ky y_j + phase tabulated once per wave: 2 (nx + ny) trigonometric
 * calls per wave instead of nx ny (the field was most of a short rough-ground
 * run's set-up). Equal to the direct sum to round-off. Returns 0 or TWB_ENOMEM. */
static int fill_rough_field(twp_ground *g)
{
  const twp_ground_spec *s = &g->spec;
  size_t nx = (size_t)g->nx, ny = (size_t)g->ny;
  double *ca = malloc(sizeof(double) * 2 * (nx + ny)), *sa, *cb, *sb;
  if (ca == NULL)
    return TWB_ENOMEM;
  sa = ca + nx;
  cb = sa + nx;
  sb = cb + ny;
  for (int w = 0; w < g->n_waves; w++) {
    const double amp = g->waves[w].amp;
    for (size_t i = 0; i < nx; i++) {
      double a = g->waves[w].kx * (s->extent[0] + (double)i * s->cell);
      ca[i] = cos(a);
      sa[i] = sin(a);
    }
    for (size_t j = 0; j < ny; j++) {
      double b = g->waves[w].ky * (s->extent[2] + (double)j * s->cell) + g->waves[w].phase;
      cb[j] = amp * cos(b);
      sb[j] = amp * sin(b);
    }
    for (size_t j = 0; j < ny; j++)
      for (size_t i = 0; i < nx; i++)
        g->rough[j * nx + i] += ca[i] * cb[j] - sa[i] * sb[j];
  }
  free(ca);
  return 0;
}

/* Samples the rough ground into a height field over the extent. */
static int make_rough_field(twp_ground *g, char *err, size_t errlen)
{
  const twp_ground_spec *s = &g->spec;
  double nxd = ceil((s->extent[1] - s->extent[0]) / s->cell) + 1, nyd = ceil((s->extent[3] - s->extent[2]) / s->cell) + 1;
  if (g->n_waves == 0)
    return 0;
  if (nxd * nyd > 2e7) {
    snprintf(err, errlen, "ground: a height field of %.0f x %.0f samples is too large (ground.cell_m, ground.extent_m)",
             nxd, nyd);
    return TWB_EPHYS;
  }
  g->nx = (int)nxd;
  g->ny = (int)nyd;
  if ((g->rough = calloc((size_t)g->nx * (size_t)g->ny, sizeof(double))) == NULL)
    return TWB_ENOMEM;
  return fill_rough_field(g);
}

/* Bilinear rough height (m) and its gradient at (x, y); clamped at the edges. */
static double rough_at(const twp_ground *g, double x, double y, double grad[2])
{
  double u, w, h00, h10, h01, h11;
  int i, j;
  grad[0] = grad[1] = 0.0;
  if (g->rough == NULL)
    return 0.0;
  u = (x - g->spec.extent[0]) / g->spec.cell;
  w = (y - g->spec.extent[2]) / g->spec.cell;
  u = fmax(0.0, fmin(u, g->nx - 1.000001));
  w = fmax(0.0, fmin(w, g->ny - 1.000001));
  i = (int)u;
  j = (int)w;
  u -= i;
  w -= j;
  h00 = g->rough[(size_t)j * g->nx + i];
  h10 = g->rough[(size_t)j * g->nx + i + 1];
  h01 = g->rough[(size_t)(j + 1) * g->nx + i];
  h11 = g->rough[(size_t)(j + 1) * g->nx + i + 1];
  grad[0] = ((h10 - h00) * (1 - w) + (h11 - h01) * w) / g->spec.cell;
  grad[1] = ((h01 - h00) * (1 - u) + (h11 - h10) * u) / g->spec.cell;
  return h00 * (1 - u) * (1 - w) + h10 * u * (1 - w) + h01 * (1 - u) * w + h11 * u * w;
}

/* Height of the smooth surface (plane, bumps, rough; no blocks) and its upward normal. */
static double surface(const twp_ground *g, double x, double y, double n[3])
{
  double grad[2], h = twm_ground_height(&g->smooth, x, y) + rough_at(g, x, y, grad);
  if (n != NULL) {
    double m[3], gx, gy; /* gx, gy: the slopes dh/dx, dh/dy */
    twm_ground_normal(&g->smooth, x, y, m);
    gx = -m[0] / m[2] + grad[0];
    gy = -m[1] / m[2] + grad[1];
    n[0] = -gx;
    n[1] = -gy;
    n[2] = 1.0;
    twb_unit(n);
  }
  return h;
}

double twp_ground_height(const twp_ground *g, double x, double y)
{
  double h = surface(g, x, y, NULL);
  for (int i = 0; i < g->spec.shape.n_obstacles; i++) {
    const twm_obstacle *o = &g->spec.shape.obstacle[i];
    if (o->kind == TWM_OBST_BLOCK && fabs(x - o->x) <= o->half_x && fabs(y - o->y) <= o->half_y)
      h = fmax(h, twm_ground_height(&g->smooth, o->x, o->y) + o->height);
  }
  return h;
}

void twp_ground_plane_normal(const twp_ground *g, double n[3])
{
  double len = sqrt(1.0 + g->spec.shape.slope_x * g->spec.shape.slope_x + g->spec.shape.slope_y * g->spec.shape.slope_y);
  n[0] = -g->spec.shape.slope_x / len;
  n[1] = -g->spec.shape.slope_y / len;
  n[2] = 1.0 / len;
}

/* Rotation whose z column is n and whose x column is G's x made
 * perpendicular to n (n must not be along x). */
static void frame_of_normal(const double n[3], dMatrix3 R)
{
  double x[3] = {1.0 - n[0] * n[0], -n[0] * n[1], -n[0] * n[2]}, y[3];
  twb_unit(x);
  twb_cross(n, x, y);
  for (int i = 0; i < 3; i++) {
    R[4 * i + 0] = x[i];
    R[4 * i + 1] = y[i];
    R[4 * i + 2] = n[i];
    R[4 * i + 3] = 0.0;
  }
}

static int add_block(twp_ground *g, const twm_obstacle *o)
{
  double n[3], p[3] = {o->x, o->y, twm_ground_height(&g->smooth, o->x, o->y)};
  double h = o->height + BLOCK_FOOTING;
  dMatrix3 R;
  dGeomID box;
  twp_ground_plane_normal(g, n);
  if ((box = dCreateBox(0, 2.0 * o->half_x, 2.0 * o->half_y, h)) == NULL)
    return TWB_ENOMEM;
  frame_of_normal(n, R);
  /* top face centre `height` above the plane along its normal, sides normal to the plane */
  twb_axpy(p, o->height - 0.5 * h, n, p);
  dGeomSetPosition(box, p[0], p[1], p[2]);
  dGeomSetRotation(box, R);
  g->geom[g->n_geoms++] = box;
  return 0;
}

static void split_obstacles(twp_ground *g)
{
  g->smooth = g->spec.shape;
  g->smooth.n_obstacles = 0;
  for (int i = 0; i < g->spec.shape.n_obstacles; i++)
    if (g->spec.shape.obstacle[i].kind == TWM_OBST_BUMP)
      g->smooth.obstacle[g->smooth.n_obstacles++] = g->spec.shape.obstacle[i];
}

int twp_ground_create(const twp_ground_spec *spec, twp_ground **out, char *err, size_t errlen)
{
  twp_ground *g = calloc(1, sizeof *g);
  int rc = 0;
  if (g == NULL)
    return TWB_ENOMEM;
  g->spec = *spec;
  make_waves(g);
  split_obstacles(g);
  rc = make_rough_field(g, err, errlen);
  for (int i = 0; rc == 0 && i < spec->shape.n_obstacles; i++)
    if (spec->shape.obstacle[i].kind == TWM_OBST_BLOCK)
      rc = add_block(g, &spec->shape.obstacle[i]);
  if (rc != 0) {
    if (rc == TWB_ENOMEM)
      snprintf(err, errlen, "out of memory building the ground");
    twp_ground_destroy(g);
    return rc;
  }
  *out = g;
  return 0;
}

void twp_ground_destroy(twp_ground *g)
{
  if (g == NULL)
    return;
  for (int i = 0; i < g->n_geoms; i++)
    dGeomDestroy(g->geom[i]);
  free(g->rough);
  free(g);
}

/* Whether the plane alone decides the contact of a sphere (c, r): no rough
 * ground and no bump within reach. */
static int plane_only(const twp_ground *g, const double c[3], double r)
{
  if (g->rough != NULL)
    return 0;
  for (int i = 0; i < g->smooth.n_obstacles; i++) {
    const twm_obstacle *o = &g->smooth.obstacle[i];
    if (hypot(c[0] - o->x, c[1] - o->y) < o->half_x + r)
      return 0;
  }
  return 1;
}

static int plane_contact(const twp_ground *g, const double c[3], double r, dContactGeom *out)
{
  double n[3], cz[3] = {c[0], c[1], c[2] - g->spec.shape.z0}, d;
  twp_ground_plane_normal(g, n);
  d = twb_dot(n, cz); /* the centre's height over the plane */
  if (d >= r)
    return 0;
  twb_axpy(c, -d, n, out->pos);
  memcpy(out->normal, n, sizeof n);
  out->depth = r - d;
  return 1;
}

static double dist_to(const double c[3], const double p[3])
{
  double d[3];
  twb_sub(c, p, d);
  return twb_norm(d);
}

/* One damped Gauss-Newton step toward the foot point of c on the surface
 * from (x, y): minimises |c - (x, y, h(x, y))|. Returns the new distance
 * and moves q when it is smaller, else returns best unchanged. */
static double gauss_newton(const twp_ground *g, const double c[3], double q[3], double best)
{
  double n[3], hx, hy, rx, ry, rz, a, b, d, det, dx, dy;
  surface(g, q[0], q[1], n);
  hx = -n[0] / n[2];
  hy = -n[1] / n[2];
  rx = c[0] - q[0];
  ry = c[1] - q[1];
  rz = c[2] - q[2];
  a = rx + hx * rz;
  b = ry + hy * rz;
  det = (1.0 + hx * hx) * (1.0 + hy * hy) - hx * hx * hy * hy;
  dx = ((1.0 + hy * hy) * a - hx * hy * b) / det;
  dy = ((1.0 + hx * hx) * b - hx * hy * a) / det;
  for (double s = 1.0; s > 1.0 / 64.0; s *= 0.5) { /* backtrack until the distance falls */
    double p[3] = {q[0] + s * dx, q[1] + s * dy};
    p[2] = surface(g, p[0], p[1], NULL);
    if ((d = dist_to(c, p)) < best) {
      memcpy(q, p, sizeof p);
      return d;
    }
  }
  return best;
}

/* The start grid's offsets (i, j) in units of r / SEARCH_HALF, nearest to
 * the centre first (ties in row-major order). */
static const signed char GRID[][2] = {
    {0, 0},   {-1, 0},  {0, -1}, {0, 1},  {1, 0},   {-1, -1}, {-1, 1},  {1, -1}, {1, 1},
    {-2, 0},  {0, -2},  {0, 2},  {2, 0},  {-2, -1}, {-2, 1},  {-1, -2}, {-1, 2}, {1, -2},
    {1, 2},   {2, -1},  {2, 1},  {-2, -2}, {-2, 2}, {2, -2},  {2, 2}};
#define GRID_N ((int)(sizeof GRID / sizeof GRID[0]))
_Static_assert(GRID_N == (2 * SEARCH_HALF + 1) * (2 * SEARCH_HALF + 1), "GRID lists the whole start grid");

/* Nearest point q of the smooth surface to c: the best of a grid of
 * (2 SEARCH_HALF + 1)^2 samples under the sphere (the surface may have
 * several local minima), refined by Gauss-Newton to FOOT_TOL. The samples
 * are visited nearest to the centre first: a sample's distance from c is at
 * least its horizontal offset, so once that offset reaches the best
 * distance found no later sample can be closer and the rest are skipped
 * (a tyre on the ground visits 9 of the 25; the result is the same). */
static double nearest_surface(const twp_ground *g, const double c[3], double r, double q[3])
{
  double best = INFINITY, d;
  for (int k = 0; k < GRID_N; k++) {
    double dx = r * GRID[k][0] / SEARCH_HALF, dy = r * GRID[k][1] / SEARCH_HALF, p[3];
    if (dx * dx + dy * dy >= best * best)
      break;
    p[0] = c[0] + dx;
    p[1] = c[1] + dy;
    p[2] = surface(g, p[0], p[1], NULL);
    if ((d = dist_to(c, p)) < best) {
      best = d;
      memcpy(q, p, sizeof p);
    }
  }
  for (int it = 0; it < REFINE_STEPS; it++) {
    double before = best;
    best = gauss_newton(g, c, q, best);
    if (before - best < FOOT_TOL)
      break;
  }
  return best;
}

static int surface_contact(const twp_ground *g, const double c[3], double r, dContactGeom *out)
{
  double q[3], d, n[3];
  if (plane_only(g, c, r))
    return plane_contact(g, c, r, out);
  if (c[2] <= surface(g, c[0], c[1], n)) { /* centre below the surface: push out along its normal */
    memcpy(out->pos, c, 3 * sizeof c[0]);
    memcpy(out->normal, n, sizeof n);
    out->depth = r;
    return 1;
  }
  if ((d = nearest_surface(g, c, r, q)) >= r || d <= 0.0)
    return 0;
  memcpy(out->pos, q, sizeof q);
  twb_sub(c, q, out->normal); /* of length d */
  twb_unit(out->normal);
  out->depth = r - d;
  return 1;
}

/* Deepest contact of the tyre with the blocks. */
static int block_contact(const twp_ground *g, dGeomID geom, dContactGeom *best)
{
  dContactGeom c[MAX_CONTACTS];
  const dReal *centre = dGeomGetPosition(geom);
  int found = 0;
  for (int i = 0; i < g->n_geoms; i++) {
    int n = dCollide(geom, g->geom[i], MAX_CONTACTS, c, sizeof c[0]);
    for (int k = 0; k < n; k++) {
      if (found && c[k].depth <= best->depth)
        continue;
      *best = c[k];
      found = 1;
    }
  }
  if (found) {
    double to_centre[3];
    twb_sub(centre, best->pos, to_centre);
    if (twb_dot(to_centre, best->normal) < 0.0)
      for (int i = 0; i < 3; i++)
        best->normal[i] = -best->normal[i];
  }
  return found;
}

int twp_ground_contacts(const twp_ground *g, dGeomID tyre, double r, dContactGeom out[2])
{
  const dReal *p = dGeomGetPosition(tyre);
  double c[3] = {p[0], p[1], p[2]};
  int n = 0;
  memset(out, 0, 2 * sizeof out[0]);
  if (surface_contact(g, c, r, &out[n])) {
    out[n].g1 = tyre;
    out[n].side1 = out[n].side2 = -1;
    n++;
  }
  if (block_contact(g, tyre, &out[n]))
    n++;
  return n;
}

double twp_ground_tilt(const twp_ground_spec *spec, double t)
{
  double phi;
  if (spec->tilt_rate == 0.0 || t <= spec->tilt_start)
    return 0.0;
  phi = spec->tilt_rate * (t - spec->tilt_start);
  return fmax(-spec->tilt_max, fmin(spec->tilt_max, phi));
}

double twp_ground_tilt_rate(const twp_ground_spec *spec, double t)
{
  double phi = twp_ground_tilt(spec, t);
  if (spec->tilt_rate == 0.0 || t < spec->tilt_start || fabs(phi) >= spec->tilt_max)
    return 0.0;
  return spec->tilt_rate;
}

void twp_ground_gravity(double gmag, double phi, double out[3])
{
  out[0] = 0.0;
  out[1] = -gmag * sin(phi);
  out[2] = -gmag * cos(phi);
}
