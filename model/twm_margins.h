/* twm_margins: tip-over stability margins per support-polygon edge and
 * overall (minimum): static margin, energy stability margin (J) and its
 * normalised form (m), force-angle measure with inertial loads, dynamic
 * energy margin, SSF, LTR. Definitions: docs/model.md. Frame G, z up, SI. */
#ifndef TWM_MARGINS_H
#define TWM_MARGINS_H

#include "twb_math.h"
#include "twm_support.h"

/* Beyond this roll (rad, the front frame's from the ground plane) the lifted
 * wheels' ground points pass the loaded edge and a footprint's margins lose
 * their meaning; who follows or compares them stops there. A machine that
 * tips has crossed its axis long before (the shipped chassis' static tip
 * angles are below 40 deg). */
#define TWM_FOOTPRINT_ROLL_MAX (45.0 * TWB_RAD_PER_DEG)

/* What the margins need besides the polygon. Start from
 * twm_margin_input_default() and fill in what you know. */
typedef struct twm_margin_input {
  double mass;          /* kg, > 0 */
  double gravity;       /* m/s^2, magnitude of g = (0, 0, -gravity) in G */
  double accel[3];      /* m/s^2, CoM acceleration in G (inertial load) */
  double force[3];      /* N, external force on the body besides gravity and the support */
  double moment[3];     /* N m, net moment about the CoM the support must carry
                           (external moments minus dH/dt) */
  double inertia[3][3]; /* kg m^2, about the CoM, G axes (zeros: point mass) */
  double vel[3];        /* m/s, CoM velocity in G (dynamic energy margin) */
  double omega[3];      /* rad/s, body angular velocity in G (dynamic energy margin) */
  int edge_slides;      /* 1: the tyres make no lateral force (no cornering stiffness), so a
                           landing on an edge does not stop it sliding sideways: that slide
                           is no tilting momentum about the edge (0: they grip, it is) */
  int has_wheel_loads;  /* 1 when wheel_load holds measured loads */
  double wheel_load[TWM_NWHEELS]; /* N, normal load per wheel, order FL, FR, RL, RR (LTR; with
                                     edge_slides, where the ground holds an edge) */
} twm_margin_input;

/* All margins of one edge. Positive means stable for every signed one. */
typedef struct twm_edge_margin {
  double static_margin;  /* m, signed horizontal distance CoM projection -> edge line (McGhee-Frank) */
  double tip_angle;      /* rad, rotation about the edge that puts the CoM in its vertical plane */
  double nesm;           /* m, CoM rise to that plane (normalised ESM), negative past it */
  double esm;            /* J, m g nesm (Messuri-Klein) */
  double force_angle;    /* rad, theta_i of Papadopoulos-Rey, positive: force line inside */
  double force_angle_measure; /* N m rad, beta_i = theta_i |d_i| |f_i*| */
  double axis_inertia;   /* kg m^2, I_a = u^T I_c u + m |u x (x_c - p_i)|^2 */
  double axis_momentum;  /* kg m^2/s, angular momentum about the edge, positive tipping outward */
  double dyn_energy;     /* J, the esm under the effective load f = m (g - a) + force, less
                            L^2 / (2 I_a) when L > 0 (tipping outward) */
  double ssf;            /* 1, static stability factor of this edge: horizontal / vertical CoM offset */
} twm_edge_margin;

typedef struct twm_margins {
  int n;                              /* edges */
  twm_edge_margin edge[TWM_SUPPORT_MAX];
  int critical_edge;                  /* least force-angle measure */
  double static_margin;               /* m, minimum over edges */
  double nesm;                        /* m, minimum */
  double esm;                         /* J, minimum */
  double force_angle;                 /* rad, minimum */
  double force_angle_measure;         /* N m rad, minimum */
  double dyn_energy;                  /* J, minimum */
  double ssf;                         /* 1, minimum */
  double ltr;                         /* 1, (F_R - F_L) / (F_R + F_L); NaN without wheel loads */
} twm_margins;

/* Defaults: mass 0 (must be set), gravity 9.81, everything else zero. */
twm_margin_input twm_margin_input_default(void);

/* Margins of every edge of s (whose CoM is taken from s->com) for the loads
 * in in. Returns 0, TWB_EINVAL (NULL, non-finite input) or TWB_EPHYS
 * (mass <= 0, gravity <= 0, or a net support force that is zero). */
int twm_margins_compute(const twm_support *s, const twm_margin_input *in, twm_margins *out);

/* The dynamic part of twm_margins_compute alone: per edge axis_inertia,
 * axis_momentum and dyn_energy, the same bits; every other field of out
 * zero, the overall minima not formed. For who only picks a tip edge
 * (twm_margins_tip_edge) or needs an edge's momentum: no atan2, tan, acos
 * of the other margins. motion: NULL, or margins of s for the same motion
 * as in's (inertia, rates, velocity, wheel loads, edge_slides; any accel or
 * force), whose axis inertia and momentum are then taken as they are
 * instead of computed again (the same bits); out must not be motion.
 * Returns what twm_margins_compute returns; TWB_EINVAL for a motion of
 * another polygon (another edge count). */
int twm_margins_dynamic(const twm_support *s, const twm_margin_input *in, const twm_margins *motion,
                        twm_margins *out);

/* The edge of s the chassis would tip over first: the least dynamic energy
 * margin (the energy still needed to tip over the edge, less the tilting
 * energy already heading there); edges within 1e-4 of it (relative: a few
 * joules of tens of kJ, below what the estimate can resolve) tie, and the
 * lowest pair of contact indices wins, so the twin and the plant's truth
 * name the same edge of a symmetric machine. m holds the margins of s.
 * Returns the edge index. */
int twm_margins_tip_edge(const twm_support *s, const twm_margins *m);

/* The tilt axis the chassis would tip over first, the one rule of the twin
 * and of the plant's truth: an edge of the footprint foot (the polygon of all
 * four contacts; m its margins), since over a diagonal of a triangle of loaded
 * wheels the chassis only rocks until the lifted wheel lands. With exactly two
 * wheels in contact (in_contact: 1 per loaded wheel) it is the edge through
 * them, where the footprint has one (*on_pair = 1, else 0); otherwise
 * twm_margins_tip_edge. on_pair may be NULL. Returns the edge index. */
int twm_margins_tip_axis(const twm_support *foot, const twm_margins *m, const int in_contact[TWM_NWHEELS],
                         int *on_pair);

#endif
