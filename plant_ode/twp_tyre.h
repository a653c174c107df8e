/* twp_tyre: the tyre's force laws that need no ODE: the Fiala lateral force
 * and the rim's bottoming spring. twp_contact.c states them as contact rows;
 * tests check them against their closed forms. */
#ifndef TWP_TYRE_H
#define TWP_TYRE_H

/* Lateral force (N) of a Fiala tyre (the ADAMS Fiala tyre's lateral law)
 * with cornering stiffness c_alpha (N/rad, >= 0), friction coefficient mu
 * (1, > 0) and normal load fz (N) at the lateral slip tan_alpha (1: lateral
 * over longitudinal speed of the wheel centre). It opposes the slip:
 * -mu fz (1 - H^3) sgn(tan_alpha), H = 1 - c_alpha |tan_alpha| / (3 mu fz),
 * and -mu fz sgn(tan_alpha) once H <= 0 (the whole patch slides). Its slope
 * at zero slip is -c_alpha. Returns 0 for fz <= 0 or c_alpha == 0. */
double twp_tyre_fiala_lateral(double c_alpha, double mu, double fz, double tan_alpha);

/* The Fiala force's secant |F(tan_alpha)| / |tan_alpha| (N/rad): c_alpha at
 * zero slip, mu fz / |tan_alpha| where the patch slides, 0 where the force
 * is (c_alpha == 0, fz <= 0). A lateral row with slip |v_x| / secant gives
 * the Fiala force at that slip. */
double twp_tyre_fiala_secant(double c_alpha, double mu, double fz, double tan_alpha);

/* The normal force law with the rim bottoming as one linear spring of a
 * contact: F = k (depth - offset) with k (N/m) and offset (m). */
typedef struct twp_tyre_spring {
  double k;      /* N/m */
  double offset; /* m, subtracted from the contact's depth */
} twp_tyre_spring;

/* For a tyre of stiffness kz (N/m) with section height section (m) on a rim
 * of stiffness k_rim (N/m) at deflection depth (m): below the section height
 * {kz, 0}; at or beyond it the rim bottoms and both springs carry,
 * {kz + k_rim, section k_rim / (kz + k_rim)} (continuous at the section
 * height). Returns 1 when bottomed, else 0. */
int twp_tyre_spring_at(double kz, double k_rim, double section, double depth, twp_tyre_spring *out);

#endif
