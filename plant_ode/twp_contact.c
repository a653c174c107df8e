/* twp_contact: the tyres' contacts of one step: found on the ground, stated
 * as ODE contact joints (or as unbounded rows for the speculative solve),
 * the wheel drive carried by them, and their forces read back; the tyre
 * fault. */
#include "twp_vehicle_internal.h"

#include <string.h>

#include "twb_math.h"
#include "twp_soft.h"
#include "twp_tyre.h"

/* Length (m) of a row joint's arm (set_row). */
#define ROW_ARM 1.0

/* Stiffness (N/m) the rim adds once the tyre is pressed flat to its section
 * height (both tyre modes): the load then goes from the rim flanges through the
 * folded carcass and tread, about 60 mm of rubber and ply, into the ground.
 * Rubber of about 5 MPa compressive modulus over the rim's footprint (a
 * 0.6 m wide rim over about 0.3 m of patch, 0.18 m^2): E A / t = 5e6 x 0.18
 * / 0.06 = 1.5e7 N/m, about 8 times the tyre's kz. An estimate of the order
 * (docs/plant.md, "Tyre modes"), not fitted to anything. */
#define RIM_STIFFNESS 1.5e7

void twp__find_contacts(twp_vehicle *v)
{
  for (int k = 0; k < 4; k++)
    v->n_contacts[k] = twp_ground_contacts(v->g, v->tyre[k], v->c->r, v->contact_geom[k]);
}

double twp__tyre_mu(const twp_vehicle *v)
{
  return v->c->tyre_mu * v->s->ground.friction;
}

/* Rolling and lateral directions, lever, lean, deflection and slip of wheel
 * k at contact cg. */
static void contact_kinematics(const twp_vehicle *v, int k, const dContactGeom *cg, twp__tyre_contact *tc)
{
  const dReal *c = dGeomGetPosition(v->tyre[k]);
  dVector3 a, u;
  double d[3];
  dBodyVectorToWorld(v->leg[k], v->axle_b[k][0], v->axle_b[k][1], v->axle_b[k][2], a);
  twb_cross(a, cg->normal, tc->roll);
  tc->cosine = twb_unit(tc->roll);
  if (!(tc->cosine > 1e-9)) { /* axle along the normal: the wheel lies flat, any tangent will do */
    dVector3 t1, t2;
    dPlaneSpace(cg->normal, t1, t2);
    memcpy(tc->roll, t1, sizeof tc->roll);
  }
  twb_sub(c, cg->pos, d);
  tc->lever = twb_norm(d);
  twb_cross(cg->normal, tc->roll, tc->lat);
  dBodyGetPointVel(v->leg[k], c[0], c[1], c[2], u);
  tc->vx = twb_dot(u, tc->roll);
  tc->tan_alpha = twb_dot(u, tc->lat) / fmax(fabs(tc->vx), TWP__V_SLIP_MIN);
  tc->depth = cg->depth;
}

/* The lateral row of tyre k at contact tc: its slip compliance (m/(N s)),
 * 0 for a row rigid up to friction (stick mode, or a wheel at rest), or -1
 * for no row at all (fiala mode where the force is zero: a cornering
 * stiffness of 0, or no load). Fiala: the row slips at |vx| / C' per unit
 * force, C' the Fiala force's secant at this step's slip and the last
 * step's load (per contact), so the row's force is the Fiala force at the
 * slip (twp_tyre.h); beyond full sliding the friction bound mu fz holds it. */
static double lateral_slip(const twp_vehicle *v, int k, const twp__tyre_contact *tc)
{
  const twp_tyre_spec *t = &v->s->tyre;
  double fz = v->fn[k] / v->n_contacts[k], secant;
  if (t->mode != TWP_TYRE_FIALA)
    return 0.0;
  secant = fz > 0.0 ? twp_tyre_fiala_secant(t->cornering, twp__tyre_mu(v), fz, tc->tan_alpha) : t->cornering;
  return secant > 0.0 ? fabs(tc->vx) / secant : -1.0;
}

/* How wheel k's drive shapes the friction rows of one of its contacts.
 * Driven (SPEED: the hydrostatic drive holds the wheel at v/r), direction 1
 * is the rolling direction, moving at the wheel's surface speed there
 * (spin x lever x lean) less the tyre's slip (force x speed / slip
 * stiffness), bounded by the friction pyramid or, where the drive's torque
 * limit over the lever is lower than mu times the last step's normal force,
 * by that; direction 2 is lateral, bounded by friction.
 * Coasting or torque-driven, the wheel rolls freely: only the lateral
 * direction is a friction row (a torque is an applied force, drive_force).
 * The lateral row is as lateral_slip says (none, rigid or slipping).
 * A relaxed tyre's bounds are lifted (the speculative solve, twp_solve.c). */
static void drive_surface(const twp_vehicle *v, int k, const double n[3], twp__tyre_contact *tc,
                          dSurfaceParameters *sp)
{
  int relaxed = v->tyre_relaxed[k];
  double mu = twp__tyre_mu(v), lim = v->c->drive_torque_max / (tc->lever * v->n_contacts[k]);
  double lat = lateral_slip(v, k, tc);
  int driven = v->drive[k].mode == TWP_MODE_SPEED;
  tc->two = driven && lat >= 0.0;
  tc->lim1 = driven && lim < mu * v->fn[k] ? lim : 0.0;
  sp->mode = dContactFDir1 | dContactMu2;
  if (driven) {
    memcpy(tc->t1, tc->roll, sizeof tc->t1);
    sp->mode |= dContactMotion1;
    sp->motion1 = v->drive[k].value / v->c->r * tc->lever * tc->cosine;
    if (sp->motion1 != 0.0) { /* slip velocity = force x speed / slip stiffness */
      sp->mode |= dContactSlip1;
      sp->slip1 = fabs(sp->motion1) / v->slip_stiffness;
    }
    if (lat > 0.0) {
      sp->mode |= dContactSlip2;
      sp->slip2 = lat;
    }
  } else {
    twb_cross(n, tc->roll, tc->t1);
    if (lat > 0.0) {
      sp->mode |= dContactSlip1;
      sp->slip1 = lat;
    }
  }
  sp->mu = !driven && lat < 0.0 ? 0.0 : relaxed ? dInfinity : tc->lim1 > 0.0 ? tc->lim1 : mu;
  sp->mu2 = !tc->two ? 0.0 : relaxed ? dInfinity : mu;
  if (!relaxed)
    sp->mode |= (tc->lim1 > 0.0 ? 0 : dContactApprox1_1) | (tc->two ? dContactApprox1_2 : 0);
}

/* A torque-driven wheel pushes at its first contact with T / lever along
 * the rolling direction, at most mu times the last step's normal force (a
 * wheel driven harder spins); its drive torque is what it transmits. */
static void drive_force(twp_vehicle *v, int k)
{
  const twp__tyre_contact *tc = &v->tc[k][0];
  const dReal *p = v->contact_geom[k][0].pos;
  double f;
  if (v->drive[k].mode != TWP_MODE_TORQUE)
    return;
  v->drive_t[k] = 0.0;
  if (v->n_contacts[k] == 0 || !(tc->lever > 0.0))
    return;
  f = twp__clamp(twp__clamp(v->drive[k].value, v->c->drive_torque_max) / tc->lever, twp__tyre_mu(v) * v->fn[k]);
  dBodyAddForceAtPos(v->leg[k], f * tc->roll[0], f * tc->roll[1], f * tc->roll[2], p[0], p[1], p[2]);
  v->drive_t[k] = f * tc->lever;
}

/* Contact i of tyre k as one ODE contact joint. Returns 0 or TWB_EODE. */
static int contact_joint(twp_vehicle *v, int k, int i, const dContact *ct)
{
  dJointID j = dJointCreateContact(v->world, v->contacts, ct);
  if (j == NULL)
    return TWB_EODE;
  dJointAttach(j, v->leg[k], 0);
  dJointSetFeedback(j, &v->fb_contact[k][i]);
  return 0;
}

/* One unbounded constraint row on its leg body at point p (G), through the
 * row joint j (twp_body.c): the velocity of p along the unit vector u equals
 * `rhs` (m/s) with constraint force mixing cfm. A double-ball joint to a
 * world point ROW_ARM behind p along u is exactly that row: its Jacobian is
 * u and (p - CoM) x u, and with ERP 1 its right-hand side is (target -
 * distance) / h, so the target is set to ROW_ARM + rhs h. */
static void set_row(dJointID j, const dReal *p, const double u[3], double rhs, double cfm, double h)
{
  double a[3];
  twb_axpy(p, -ROW_ARM, u, a);
  dJointEnable(j);
  dJointSetDBallAnchor1(j, p[0], p[1], p[2]);
  dJointSetDBallAnchor2(j, a[0], a[1], a[2]);
  dJointSetDBallDistance(j, ROW_ARM + rhs * h);
  dJointSetDBallParam(j, dParamCFM, cfm);
}

/* Contact i of tyre k as the rows an ODE contact joint would make of ct
 * (ODE's contact.cpp: the normal's push-out k depth capped by the world's
 * correcting velocity, the friction directions t1 and n x t1 with their
 * surface velocity and slip, each only where its mu is above 0), all
 * unbounded. ODE's direct solver factors
 * unbounded rows at once but pivots each bounded one, and a contact
 * normal is always bounded (no pull), so the speculative solve states the
 * contacts this way; twp_solve.c accepts it only if every normal force
 * came out pushing. */
static void contact_rows(twp_vehicle *v, int k, int i, const dContact *ct, double h)
{
  const dSurfaceParameters *sp = &ct->surface;
  const dReal *n = ct->geom.normal, *t1 = ct->fdir1, *p = ct->geom.pos;
  double t2[3], depth = ct->geom.depth - dWorldGetContactSurfaceLayer(v->world);
  double push = fmin(sp->soft_erp / h * fmax(depth, 0.0), dWorldGetContactMaxCorrectingVel(v->world));
  double cfm = dWorldGetCFM(v->world);
  dJointID *j = v->row_j[k][i];
  int r = 1;
  twb_cross(n, t1, t2);
  set_row(j[0], p, n, push, sp->soft_cfm, h);
  if (sp->mu > 0.0)
    set_row(j[r++], p, t1, sp->mode & dContactMotion1 ? sp->motion1 : 0.0,
            sp->mode & dContactSlip1 ? sp->slip1 : cfm, h);
  if (sp->mu2 > 0.0)
    set_row(j[r++], p, t2, 0.0, sp->mode & dContactSlip2 ? sp->slip2 : cfm, h);
  v->n_rows[k][i] = r;
}

void twp__clear_contacts(twp_vehicle *v)
{
  dJointGroupEmpty(v->contacts);
  for (int k = 0; k < 4; k++)
    for (int i = 0; i < 2; i++)
      for (int r = 0; r < 3; r++)
        dJointDisable(v->row_j[k][i][r]);
}

void twp__gather_rows(twp_vehicle *v)
{
  for (int k = 0; k < 4; k++)
    for (int i = 0; i < (v->tyre_relaxed[k] ? v->n_contacts[k] : 0); i++) {
      dReal *f = v->fb_contact[k][i].f1;
      f[0] = f[1] = f[2] = 0.0;
      for (int r = 0; r < v->n_rows[k][i]; r++)
        twb_axpy(f, 1.0, v->fb_row[k][i][r].f1, f);
    }
}

/* Contact i of tyre k where its rim bottoms (in both tyre modes; no
 * shipped stick-mode run reaches the section height): the softness of
 * tyre and rim together into soft, its depth moved by the spring's offset
 * (twp_tyre_spring_at). Returns 0 or TWB_EODE. */
static int bottom_out(twp_vehicle *v, int k, double h, dContact *ct, twp_soft *soft)
{
  twp_tyre_spring sp;
  double f = v->tyre_factor[k];
  if (!twp_tyre_spring_at(v->c->tyre_kz * f, RIM_STIFFNESS, v->c->tyre_section_height, ct->geom.depth, &sp))
    return 0;
  v->bottomed[k] = 1;
  ct->geom.depth -= sp.offset;
  return twp_soft_from_spring(h, sp.k, v->tyre_cz * f, soft) != 0 ? TWB_EODE : 0;
}

/* Contact joints for the contacts found: soft tyres on leg body k (the rim
 * bottoming, bottom_out), the friction pyramid scaled by the normal force in
 * the wheel's rolling and lateral directions, the drive (drive_surface,
 * drive_force); a tyre in tyre_relaxed is stated as unbounded rows instead
 * (contact_rows). */
int twp__make_contacts(twp_vehicle *v, double h)
{
  const twm_chassis *c = v->c;
  for (int k = 0; k < 4; k++) {
    twp_soft soft;
    v->bottomed[k] = 0;
    if (v->n_contacts[k] == 0)
      continue;
    if (twp_soft_from_spring(h, c->tyre_kz * v->tyre_factor[k], v->tyre_cz * v->tyre_factor[k], &soft) != 0)
      return TWB_EODE;
    for (int i = 0; i < v->n_contacts[k]; i++) {
      dContact ct;
      twp_soft s = soft;
      twp__tyre_contact *tc = &v->tc[k][i];
      memset(&ct, 0, sizeof ct);
      ct.geom = v->contact_geom[k][i];
      contact_kinematics(v, k, &ct.geom, tc);
      drive_surface(v, k, ct.geom.normal, tc, &ct.surface);
      if (bottom_out(v, k, h, &ct, &s) != 0)
        return TWB_EODE;
      ct.surface.mode |= dContactSoftERP | dContactSoftCFM;
      ct.surface.soft_erp = s.erp;
      ct.surface.soft_cfm = s.cfm;
      memcpy(ct.fdir1, tc->t1, sizeof tc->t1);
      if (v->tyre_relaxed[k])
        contact_rows(v, k, i, &ct, h);
      else if (contact_joint(v, k, i, &ct) != 0)
        return TWB_EODE;
    }
    drive_force(v, k);
  }
  return 0;
}

/* Spin rate (rad/s) of wheel k rolling with the ground at its first contact. */
static double rolling_rate(const twp_vehicle *v, int k)
{
  const twp__tyre_contact *tc = &v->tc[k][0];
  const dReal *p = v->contact_geom[k][0].pos;
  double den = tc->lever * tc->cosine;
  dVector3 u;
  dBodyGetPointVel(v->leg[k], p[0], p[1], p[2], u);
  return den > 1e-6 ? twb_dot(u, tc->roll) / den : v->spin_rate[k];
}

/* Wheel k's drive torque and spin after the step. SPEED holds the wheel at
 * its commanded rate unless the torque limit holds the tyre back; then, and
 * coasting or torque-driven, a wheel on the ground rolls with it and a
 * lifted one keeps its spin (no bearing friction). */
static void read_drive(twp_vehicle *v, int k)
{
  const twp__wheel_drive *d = &v->drive[k];
  int limited = 0, speed = d->mode == TWP_MODE_SPEED;
  if (d->mode != TWP_MODE_TORQUE)
    v->drive_t[k] = 0.0;
  for (int i = 0; i < v->n_contacts[k] && speed; i++) {
    const twp__tyre_contact *tc = &v->tc[k][i];
    double f = twb_dot(v->fb_contact[k][i].f1, tc->roll);
    v->drive_t[k] += f * tc->lever;
    limited |= tc->lim1 > 0.0 && fabs(f) >= tc->lim1 * (1.0 - 1e-6);
  }
  if (speed && !limited)
    v->spin_rate[k] = d->value / v->c->r;
  else if (v->n_contacts[k] > 0)
    v->spin_rate[k] = rolling_rate(v, k);
}

/* Normal forces and contact points (a tyre touching twice reports the sum
 * and the point that carries more), the forces along the wheel's directions,
 * its slip and deflection, the drive's torque and the wheel's spin. */
void twp__read_contacts(twp_vehicle *v)
{
  for (int k = 0; k < 4; k++) {
    double best = -INFINITY;
    v->touching[k] = v->n_contacts[k] > 0;
    v->fn[k] = v->f_roll[k] = v->f_lat[k] = v->deflection[k] = 0.0;
    v->tan_alpha[k] = v->touching[k] ? v->tc[k][0].tan_alpha : 0.0;
    for (int i = 0; i < v->n_contacts[k]; i++) {
      const dContactGeom *cg = &v->contact_geom[k][i];
      const twp__tyre_contact *tc = &v->tc[k][i];
      double f = twb_dot(v->fb_contact[k][i].f1, cg->normal);
      v->fn[k] += f;
      v->f_roll[k] += twb_dot(v->fb_contact[k][i].f1, tc->roll);
      v->f_lat[k] += twb_dot(v->fb_contact[k][i].f1, tc->lat);
      v->deflection[k] = fmax(v->deflection[k], tc->depth);
      if (f > best) {
        best = f;
        memcpy(v->contact_pos[k], cg->pos, sizeof v->contact_pos[k]);
      }
    }
    read_drive(v, k);
  }
  twp__clear_contacts(v);
}

void twp_vehicle_tyre(const twp_vehicle *v, int k, twp_tyre_state *out)
{
  *out = (twp_tyre_state){v->fn[k], v->f_roll[k], v->f_lat[k], v->tan_alpha[k], v->deflection[k], v->bottomed[k]};
}

int twp_vehicle_tyre_factor(twp_vehicle *v, int wheel, double factor)
{
  if (wheel < 0 || wheel > 3 || !(factor > 0.0 && factor <= 1.0))
    return TWB_EINVAL;
  v->tyre_factor[wheel] = factor;
  return 0;
}
