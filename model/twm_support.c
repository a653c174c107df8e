/* twm_support: support polygon (convex hull seen from above), contact plane
 * and the edges as tilt axes with their CoM-to-axis vectors. */
#include "twm_support.h"

#include <math.h>
#include <string.h>

#include "twb_math.h"

/* Relative size below which a cross product counts as zero (collinear). */
#define TWM_SUPPORT_EPS 1e-12

/* z component of (b - a) x (c - a) in the horizontal projection. */
static double cross2(const double a[3], const double b[3], const double c[3])
{
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static double span2(const double a[3], const double b[3])
{
  return hypot(b[0] - a[0], b[1] - a[1]);
}

int twm_support_plane(const double a[3], const double b[3], const double c[3], double n[3])
{
  double ab[3], ac[3];
  twb_sub(b, a, ab);
  twb_sub(c, a, ac);
  twb_cross(ab, ac, n);
  double len = twb_unit(n), scale = twb_norm(ab) * twb_norm(ac);
  if (!(len > TWM_SUPPORT_EPS * scale) || scale == 0.0)
    return TWB_EGEOM;
  if (fabs(n[2]) < TWM_SUPPORT_EPS)
    return TWB_EGEOM;
  if (n[2] < 0.0)
    for (int i = 0; i < 3; i++)
      n[i] = -n[i];
  return TWB_OK;
}

/* Fills the CoM-independent parts of edge i of s from its vertices. */
static void edge_geometry(twm_support *s, int i)
{
  twm_edge *e = &s->edge[i];
  int j = (i + 1) % s->n;
  e->from = s->index[i];
  e->to = s->index[j];
  memcpy(e->p, s->vertex[i], sizeof e->p);
  memcpy(e->q, s->vertex[j], sizeof e->q);
  twb_sub(e->q, e->p, e->axis);
  e->length = twb_unit(e->axis);
  /* Clockwise seen from above, the outside is on the left of the walking
   * direction a_i, so tipping outward is a right-hand turn about -a_i. */
  double sgn = s->clockwise ? -1.0 : 1.0;
  for (int k = 0; k < 3; k++)
    e->tip_axis[k] = sgn * e->axis[k];
  double in[3] = {-e->tip_axis[1], e->tip_axis[0], 0.0}; /* z x u */
  twb_unit(in);
  memcpy(e->inward, in, sizeof e->inward);
}

void twm_support_set_com(twm_support *s, const double com[3])
{
  double best = INFINITY;
  memcpy(s->com, com, sizeof s->com);
  s->critical = 0;
  for (int i = 0; i < s->n; i++) {
    twm_edge *e = &s->edge[i];
    double d[3];
    twb_sub(e->p, com, d);
    twb_axpy(d, -twb_dot(e->axis, d), e->axis, e->l);
    double margin = -twb_dot(d, e->inward); /* (x_c - p) . inward */
    if (margin < best) {
      best = margin;
      s->critical = i;
    }
  }
}

/* Orientation, convexity, plane and edges of the polygon already in s->vertex. */
static int finish_polygon(twm_support *s, const double com[3])
{
  double area2 = 0.0, scale = 0.0;
  for (int i = 0; i < s->n; i++) {
    const double *a = s->vertex[i], *b = s->vertex[(i + 1) % s->n];
    area2 += a[0] * b[1] - b[0] * a[1];
    scale = fmax(scale, span2(a, b));
  }
  if (!(fabs(area2) > TWM_SUPPORT_EPS * scale * scale))
    return TWB_EGEOM;
  s->clockwise = area2 < 0.0;
  for (int i = 0; i < s->n; i++) {
    double c = cross2(s->vertex[i], s->vertex[(i + 1) % s->n], s->vertex[(i + 2) % s->n]);
    if (!(fabs(c) > TWM_SUPPORT_EPS * scale * scale) || (c < 0.0) != s->clockwise)
      return TWB_EGEOM;
  }
  if (twm_support_plane(s->vertex[0], s->vertex[1], s->vertex[2], s->normal) != TWB_OK)
    return TWB_EGEOM;
  for (int i = 0; i < s->n; i++)
    edge_geometry(s, i);
  twm_support_set_com(s, com);
  return TWB_OK;
}

static int points_ok(const double p[][3], int n, const double com[3])
{
  if (!p || !com || n < 0 || n > TWM_SUPPORT_MAX || !twb_finite3(com))
    return 0;
  for (int k = 0; k < n; k++)
    if (!twb_finite3(p[k]))
      return 0;
  return 1;
}

int twm_support_from_polygon(const double p[][3], int n, const double com[3], twm_support *out)
{
  if (!out || !points_ok(p, n, com))
    return TWB_EINVAL;
  if (n < 3)
    return TWB_EGEOM;
  memset(out, 0, sizeof *out);
  out->n = n;
  for (int k = 0; k < n; k++) {
    out->index[k] = k;
    memcpy(out->vertex[k], p[k], sizeof out->vertex[k]);
  }
  return finish_polygon(out, com);
}

/* Lexicographic (x, then y) order of contact indices, insertion sort. */
static void sort_xy(const double p[][3], int *idx, int m)
{
  for (int i = 1; i < m; i++) {
    int v = idx[i], j = i - 1;
    while (j >= 0 && (p[idx[j]][0] > p[v][0] || (p[idx[j]][0] == p[v][0] && p[idx[j]][1] > p[v][1]))) {
      idx[j + 1] = idx[j];
      j--;
    }
    idx[j + 1] = v;
  }
}

/* Andrew's monotone chain on the projected points idx[0..m-1] (sorted):
 * strict hull (collinear points dropped) in clockwise order into hull[]. */
static int hull_clockwise(const double p[][3], const int *idx, int m, int *hull)
{
  int k = 0;
  for (int t = 0; t < m; t++) { /* upper chain, left to right, right turns only */
    while (k >= 2 && cross2(p[hull[k - 2]], p[hull[k - 1]], p[idx[t]]) >= 0.0)
      k--;
    hull[k++] = idx[t];
  }
  int lower = k + 1;
  for (int t = m - 2; t >= 0; t--) { /* lower chain, right to left */
    while (k >= lower && cross2(p[hull[k - 2]], p[hull[k - 1]], p[idx[t]]) >= 0.0)
      k--;
    hull[k++] = idx[t];
  }
  return k - 1; /* the last point repeats the first */
}

int twm_support_build(const double p[][3], const int *in_contact, int n, const double com[3],
                      twm_support *out)
{
  int idx[TWM_SUPPORT_MAX], m = 0, hull[2 * TWM_SUPPORT_MAX];
  if (!out || !points_ok(p, n, com))
    return TWB_EINVAL;
  for (int k = 0; k < n; k++)
    if (!in_contact || in_contact[k])
      idx[m++] = k;
  if (m < 3)
    return TWB_EGEOM;
  sort_xy(p, idx, m);
  int h = hull_clockwise(p, idx, m, hull);
  if (h < 3)
    return TWB_EGEOM;
  memset(out, 0, sizeof *out);
  out->n = h;
  for (int i = 0; i < h; i++) {
    out->index[i] = hull[i];
    memcpy(out->vertex[i], p[hull[i]], sizeof out->vertex[i]);
  }
  return finish_polygon(out, com);
}
