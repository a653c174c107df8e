/* twp_ground: the ground the tyres touch: the model library's plane or slope
 * with bumps, a sampled height field of rough ground (bilinear), and blocks
 * as ODE boxes; the tyre contact query and the tilt table's gravity. The
 * ground is static and read-only: one serves a whole fleet. */
#ifndef TWP_GROUND_H
#define TWP_GROUND_H

#include <stddef.h>

#include <ode/ode.h>

#include "twp_scenario.h"

typedef struct twp_ground twp_ground;

/* Builds the ground of spec (copied). Returns 0, or TWB_ENOMEM / TWB_EPHYS
 * with a one-line reason in err. The caller frees it with twp_ground_destroy. */
int twp_ground_create(const twp_ground_spec *spec, twp_ground **out, char *err, size_t errlen);

void twp_ground_destroy(twp_ground *g);

/* Height (m) of the ground surface at (x, y) in G, rough ground included. */
double twp_ground_height(const twp_ground *g, double x, double y);

/* Upward unit normal of the base plane (slope without obstacles), in G. */
void twp_ground_plane_normal(const twp_ground *g, double n[3]);

/* Contacts of a tyre (a sphere geom of radius r, m) with the ground: at most
 * one with the smooth surface (its nearest point) and one with the blocks
 * (the deepest). Returns how many were written to out (0..2); normals point
 * out of the ground toward the tyre centre, depth in m. */
int twp_ground_contacts(const twp_ground *g, dGeomID tyre, double r, dContactGeom out[2]);

/* Table tilt angle (rad, about G's x axis, left side up for positive) at time
 * t (s) after the vehicle's start: 0 without a tilt table. */
double twp_ground_tilt(const twp_ground_spec *spec, double t);

/* Rate (rad/s) of that tilt at time t: the table's angular velocity about
 * G's x axis over the step starting at t. */
double twp_ground_tilt_rate(const twp_ground_spec *spec, double t);

/* Gravity vector in G (m/s^2) of magnitude gmag at table tilt phi (rad):
 * tilting the ground by phi about x is the same as tilting gravity by -phi. */
void twp_ground_gravity(double gmag, double phi, double out[3]);

#endif
