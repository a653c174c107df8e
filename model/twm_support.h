/* twm_support: support polygon of the wheels in contact, contact plane, and
 * every polygon edge as a candidate tilt axis with its CoM-to-axis vector
 * (the stability pyramid). Frame G, z up, SI units. */
#ifndef TWM_SUPPORT_H
#define TWM_SUPPORT_H

#include "twm_types.h"

#define TWM_SUPPORT_MAX 4 /* most contact points (one per wheel) */

/* One polygon edge i, from vertex i to vertex i+1 (mod n), as a tilt axis. */
typedef struct twm_edge {
  int from, to;        /* contact indices (into the caller's array) of the two ends */
  double p[3];         /* m, start point p_i in G */
  double q[3];         /* m, end point p_(i+1) in G */
  double axis[3];      /* 1, a_i = unit(p_(i+1) - p_i) */
  double tip_axis[3];  /* 1, u_i: right-hand rotation about u_i tips the body outward over this edge */
  double inward[3];    /* 1, horizontal unit normal of the edge's ground projection, toward the polygon */
  double length;       /* m, |p_(i+1) - p_i| */
  double l[3];         /* m, CoM-to-axis vector l_i = P_i (p_i - x_c), P_i = I - a_i a_i^T */
} twm_edge;

/* Support polygon with its edges, for one CoM position. */
typedef struct twm_support {
  int n;                             /* vertices = edges, 3..4 */
  int index[TWM_SUPPORT_MAX];        /* contact index of each vertex, in polygon order */
  double vertex[TWM_SUPPORT_MAX][3]; /* m, vertices in G */
  int clockwise;                     /* 1: vertex order is clockwise seen from above, 0: counter-clockwise */
  double normal[3];                  /* 1, upward unit normal of the contact plane of vertices 0, 1, 2 */
  double com[3];                     /* m, CoM x_c in G the l vectors were computed for */
  twm_edge edge[TWM_SUPPORT_MAX];
  int critical;                      /* edge whose projected distance to the CoM projection is least
                                        (the static critical edge; twm_margins picks by force angle) */
} twm_support;

/* Support polygon of the contact points p[0..n-1] (n <= 4) whose in_contact[k]
 * is non-zero (in_contact NULL: all): their convex hull in the horizontal
 * projection, ordered clockwise seen from above (points inside the hull of
 * the others are dropped), with each edge as tilt axis for the CoM com.
 * Returns 0, TWB_EINVAL (NULL, n out of 0..4, non-finite value) or
 * TWB_EGEOM (fewer than 3 contacts, or all on one line). */
int twm_support_build(const double p[][3], const int *in_contact, int n, const double com[3],
                      twm_support *out);

/* As twm_support_build, but the n (3..4) points are already in polygon order
 * (either orientation; edge i joins point i and i+1) and are kept in that
 * order and numbering. Returns TWB_EGEOM also when the projected polygon is
 * not strictly convex. */
int twm_support_from_polygon(const double p[][3], int n, const double com[3], twm_support *out);

/* Recomputes the CoM-dependent parts (l_i, critical) of s for a new CoM. */
void twm_support_set_com(twm_support *s, const double com[3]);

/* Upward unit normal of the plane through three points; returns 0 or
 * TWB_EGEOM when they are (nearly) collinear or the plane is vertical. */
int twm_support_plane(const double a[3], const double b[3], const double c[3], double n[3]);

#endif
