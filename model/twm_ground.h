/* twm_ground: the ground as a height function z = h(x, y) in frame G: a
 * sloped plane plus blocks and smooth bumps; height and normal queries. */
#ifndef TWM_GROUND_H
#define TWM_GROUND_H

#define TWM_GROUND_MAX_OBSTACLES 16

/* Obstacle kinds. A block is a box with vertical sides standing on the plane
 * (height jumps at its footprint edge); a bump is a smooth raised-cosine
 * hill, h(d) = height (1 + cos(pi d / radius)) / 2 for d < radius, with d the
 * horizontal distance from its centre (C1 continuous, zero outside). */
enum { TWM_OBST_BLOCK = 0, TWM_OBST_BUMP = 1 };

typedef struct twm_obstacle {
  int kind;          /* TWM_OBST_BLOCK or TWM_OBST_BUMP */
  double x, y;       /* m, centre of the footprint in G */
  double half_x;     /* m, block: half length along x; bump: footprint radius */
  double half_y;     /* m, block: half width along y; bump: unused */
  double height;     /* m, added to the plane height (may be negative: a pit) */
} twm_obstacle;

/* Plane z = z0 + slope_x x + slope_y y, plus obstacles on top (heights add;
 * where obstacles overlap the highest one wins). */
typedef struct twm_ground {
  double z0;         /* m, plane height at the G origin */
  double slope_x;    /* 1, dz/dx of the plane */
  double slope_y;    /* 1, dz/dy of the plane */
  int n_obstacles;   /* <= TWM_GROUND_MAX_OBSTACLES */
  twm_obstacle obstacle[TWM_GROUND_MAX_OBSTACLES];
} twm_ground;

/* Level plane z = 0 without obstacles. */
void twm_ground_flat(twm_ground *g);

/* Sets the plane to rise by angle (rad, |angle| < pi/2) in the horizontal
 * direction heading (rad from +x toward +y): z = z0 + tan(angle) (x cos
 * heading + y sin heading). Keeps the obstacles. */
void twm_ground_set_slope(twm_ground *g, double angle, double heading);

/* Appends an obstacle; returns 0, TWB_EINVAL (bad kind, non-positive or
 * non-finite size, non-finite place or height) or TWB_ENOMEM (full). */
int twm_ground_add(twm_ground *g, int kind, double x, double y, double half_x,
                   double half_y, double height);

/* Ground height (m) at (x, y) in G. */
double twm_ground_height(const twm_ground *g, double x, double y);

/* Foot of the ground normal through point c (G): returns the distance (m)
 * from c to the ground along the unit upward normal n at the foot (negative:
 * c below the ground); the foot is c - d n. */
double twm_ground_foot(const twm_ground *g, const double c[3], double n[3]);

/* Unit upward ground normal n at (x, y) in G (from the height gradient; on a
 * block top the plane's normal, the block's sides are not normals). */
void twm_ground_normal(const twm_ground *g, double x, double y, double n[3]);

#endif
