/* twp_body: the vehicle's ODE bodies, hinges, row joints and tyre geoms as
 * they are placed at the start, and the payload a fault adds. Geometry
 * convention: twm_types.h. */
#include "twp_vehicle_internal.h"

#include <string.h>

#include "twb_math.h"
#include "twm_kin.h"

/* Radius (m) of the payload's inertia sphere: a compact load (logs in a bunk). */
#define PAYLOAD_RADIUS 0.25

/* Initial attitude: z along the ground normal at (x, y), x the heading made
 * perpendicular to it. */
static void initial_rotation(const twp_ground *g, double yaw, double R[3][3])
{
  double n[3], x[3] = {cos(yaw), sin(yaw), 0.0}, y[3];
  twp_ground_plane_normal(g, n);
  twb_axpy(x, -twb_dot(x, n), n, x);
  twb_unit(x);
  twb_cross(n, x, y);
  for (int i = 0; i < 3; i++) {
    R[i][0] = x[i];
    R[i][1] = y[i];
    R[i][2] = n[i];
  }
}

/* Height of O so that the lowest tyre touches the ground, pressed in by the
 * mean static tyre deflection m g / (4 kz): the machine starts near rest. */
static double initial_height(const twp_vehicle *v, const double R[3][3], const double xy[2],
                             const double centre_O[4][3])
{
  const twm_chassis *c = v->c;
  double n[3], z = -INFINITY, m = c->front.mass + c->rear.mass + 4.0 * (c->leg.mass + c->wheel.mass);
  twp_ground_plane_normal(v->g, n);
  for (int k = 0; k < 4; k++) {
    double cG[3];
    twb_mv(R, centre_O[k], cG);
    double zk = twp_ground_height(v->g, xy[0] + cG[0], xy[1] + cG[1]) + v->c->r / n[2] - cG[2];
    z = fmax(z, zk);
  }
  return z - m * c->gravity / (4.0 * c->tyre_kz) / n[2];
}

/* out = R times the rotation part of the pose T. */
static void turn(const double R[3][3], const double T[4][4], double out[3][3])
{
  for (int j = 0; j < 3; j++) {
    double col[3] = {T[0][j], T[1][j], T[2][j]};
    twb_mv(R, col, col);
    for (int i = 0; i < 3; i++)
      out[i][j] = col[i];
  }
}

static void to_dmatrix(const double R[3][3], dMatrix3 M)
{
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++)
      M[4 * i + j] = R[i][j];
    M[4 * i + 3] = 0.0;
  }
}

/* Mass properties of part b (given in its own frame, mirrored by the
 * diagonal M) whose frame origin sits at o in the frame m is given in. */
static void part_mass(const twm_body *b, const double M[3], const double o[3], dMass *m)
{
  dMassSetParameters(m, b->mass, 0, 0, 0, b->inertia[0][0], b->inertia[1][1], b->inertia[2][2],
                     M[0] * M[1] * b->inertia[0][1], M[0] * M[2] * b->inertia[0][2], M[1] * M[2] * b->inertia[1][2]);
  dMassTranslate(m, o[0] + M[0] * b->com[0], o[1] + M[1] * b->com[1], o[2] + M[2] * b->com[2]);
}

/* A body of mass m (given in a frame of rotation Rg and origin og in G),
 * placed with its origin at the CoM as ODE requires. */
static dBodyID place_body(twp_vehicle *v, dMass *m, const double Rg[3][3], const double og[3])
{
  dBodyID body = dBodyCreate(v->world);
  double com_l[3] = {m->c[0], m->c[1], m->c[2]}, p[3];
  dMatrix3 R;
  dMassTranslate(m, -com_l[0], -com_l[1], -com_l[2]);
  twb_mv(Rg, com_l, p);
  twb_axpy(og, 1.0, p, p);
  dBodySetMass(body, m);
  dBodySetPosition(body, p[0], p[1], p[2]);
  to_dmatrix(Rg, R);
  dBodySetRotation(body, R);
  return body;
}

/* A body of mass properties b (mirrored by M) whose frame has rotation Rg
 * and origin og in G. */
static dBodyID make_body(twp_vehicle *v, const twm_body *b, const double M[3], const double Rg[3][3],
                         const double og[3])
{
  static const double zero[3] = {0, 0, 0};
  dMass m;
  part_mass(b, M, zero, &m);
  return place_body(v, &m, Rg, og);
}

/* Leg arm k and its wheel as one body: the arm's frame (rotation Rg, origin
 * piv in G) and the wheel's, turned alike, at the wheel centre ctr. The
 * wheel's whole inertia moves with the arm; only its spin is left out (see
 * twp_contact.c and docs/plant.md). */
static dBodyID make_leg_body(twp_vehicle *v, const double M[3], const double Rg[3][3], const double piv[3],
                             const double ctr[3])
{
  static const double zero[3] = {0, 0, 0};
  double d[3], ctr_l[3];
  dMass ml, mw;
  twb_sub(ctr, piv, d);
  twb_mtv(Rg, d, ctr_l);
  part_mass(&v->c->leg, M, zero, &ml);
  part_mass(&v->c->wheel, M, ctr_l, &mw);
  dMassAdd(&ml, &mw);
  return place_body(v, &ml, Rg, piv);
}

static dJointID make_hinge(twp_vehicle *v, dBodyID b1, dBodyID b2, const double anchor[3], const double axis[3])
{
  dJointID j = dJointCreateHinge(v->world, 0);
  dJointAttach(j, b1, b2);
  dJointSetHingeAnchor(j, anchor[0], anchor[1], anchor[2]);
  dJointSetHingeAxis(j, axis[0], axis[1], axis[2]);
  return j;
}

static void set_stops(dJointID j, double lo, double hi)
{
  /* hi first: ODE ignores a lo stop above the current hi */
  dJointSetHingeParam(j, dParamHiStop, hi);
  dJointSetHingeParam(j, dParamLoStop, lo);
  dJointSetHingeParam(j, dParamHiStop, hi);
}

/* The front and rear frames (attitude R, O at t in G) and the articulation. */
static void build_frames(twp_vehicle *v, const twm_joints *j0, const double R[3][3], const double t[3])
{
  static const double id[3] = {1, 1, 1};
  double Tr[4][4], Rrear[3][3], z[3] = {R[0][2], R[1][2], R[2][2]};
  twm_kin_rear_transform(j0->gamma, Tr);
  turn(R, TWM_CT44(Tr), Rrear);
  v->front = make_body(v, &v->c->front, id, R, t);
  v->rear = make_body(v, &v->c->rear, id, TWB_CM33(Rrear), t);
  v->artic = make_hinge(v, v->rear, v->front, t, z);
  set_stops(v->artic, -v->c->artic_max - j0->gamma, v->c->artic_max - j0->gamma);
  dJointSetFeedback(v->artic, &v->fb_artic);
  memcpy(v->com_front_O, v->c->front.com, sizeof v->com_front_O);
}

/* Leg k's row joints for the speculative solve (twp_contact.c): created
 * once, attached to the leg and the world, disabled until a step uses them.
 * Returns 0 or TWB_ENOMEM. */
static int make_rows(twp_vehicle *v, int k)
{
  for (int i = 0; i < 2; i++)
    for (int r = 0; r < 3; r++) {
      dJointID j = dJointCreateDBall(v->world, 0);
      if (j == NULL)
        return TWB_ENOMEM;
      dJointAttach(j, v->leg[k], 0);
      dJointSetDBallParam(j, dParamERP, 1.0);
      dJointSetFeedback(j, &v->fb_row[k][i][r]);
      dJointDisable(j);
      v->row_j[k][i][r] = j;
    }
  return 0;
}

/* Leg k's swing axis w_k (from w0, its value at gamma = 0) and the axle (O's
 * y) in G: they turn with leg k's frame (attitude R of O), not with the swing. */
static void leg_axes(const twm_joints *j0, int k, const double R[3][3], const double w0[3], double axis[3],
                     double axle[3])
{
  static const double y[3] = {0, 1, 0};
  double Tf[4][4], Rf[3][3];
  twm_kin_rear_transform(k == TWM_FL || k == TWM_FR ? 0.0 : j0->gamma, Tf);
  turn(R, TWM_CT44(Tf), Rf);
  twb_mv(TWB_CM33(Rf), w0, axis);
  twb_mv(TWB_CM33(Rf), y, axle);
}

/* Leg arm k with wheel k (centre centre_O in O), its hinge, its row joints,
 * the axle and the tyre geom, for the frames' attitude R and O at t in G.
 * Returns 0 or TWB_ENOMEM. */
static int build_leg(twp_vehicle *v, int k, const twm_joints *j0, const double R[3][3], const double t[3],
                     const double centre_O[3])
{
  const twm_chassis *c = v->c;
  double T[4][4], Rg[3][3], piv_O[3], piv[3], ctr[3], w0[3], P0[3], axis[3], axle[3];
  double s = (k == TWM_FL || k == TWM_FR) ? 1.0 : -1.0, l = (k == TWM_FL || k == TWM_RL) ? 1.0 : -1.0;
  double M[3] = {s, l, 1.0};
  dBodyID frame = s > 0 ? v->front : v->rear;
  dVector3 ab;
  int rc;
  twm_kin_leg_transform(c, j0, k, T);
  twm_kin_pivot0(c, k, P0, w0);
  for (int i = 0; i < 3; i++)
    piv_O[i] = T[i][3];
  turn(R, TWM_CT44(T), Rg);
  twb_mv(R, piv_O, piv);
  twb_mv(R, centre_O, ctr);
  twb_axpy(piv, 1.0, t, piv);
  twb_axpy(ctr, 1.0, t, ctr);
  v->leg[k] = make_leg_body(v, M, TWB_CM33(Rg), piv, ctr);
  leg_axes(j0, k, R, w0, axis, axle);
  v->leg_j[k] = make_hinge(v, v->leg[k], frame, piv, axis);
  set_stops(v->leg_j[k], c->leg_angle_min - j0->theta[k], c->leg_angle_max - j0->theta[k]);
  dJointSetFeedback(v->leg_j[k], &v->fb_leg[k]);
  if ((rc = make_rows(v, k)) != 0)
    return rc;
  dBodyVectorFromWorld(v->leg[k], axle[0], axle[1], axle[2], ab);
  memcpy(v->axle_b[k], ab, sizeof v->axle_b[k]);
  if ((v->tyre[k] = dCreateSphere(0, c->r)) == NULL)
    return TWB_ENOMEM;
  dGeomSetBody(v->tyre[k], v->leg[k]);
  dGeomSetOffsetWorldPosition(v->tyre[k], ctr[0], ctr[1], ctr[2]);
  return 0;
}

int twp__build_bodies(twp_vehicle *v, const twm_joints *j0, const double centre_O[4][3], double R[3][3])
{
  double t[3];
  int rc;
  initial_rotation(v->g, v->s->yaw, R);
  t[0] = v->s->pos[0];
  t[1] = v->s->pos[1];
  t[2] = initial_height(v, TWB_CM33(R), v->s->pos, centre_O);
  build_frames(v, j0, TWB_CM33(R), t);
  for (int k = 0; k < 4; k++)
    if ((rc = build_leg(v, k, j0, TWB_CM33(R), t, centre_O[k])) != 0)
      return rc;
  return 0;
}

int twp__body_list(const twp_vehicle *v, dBodyID b[TWP_MAX_BODIES])
{
  dBodyID all[TWP_MAX_BODIES] = {v->front, v->rear, v->leg[0], v->leg[1], v->leg[2], v->leg[3], v->payload};
  memcpy(b, all, sizeof all);
  return v->payload != NULL ? TWP_MAX_BODIES : TWP_MAX_BODIES - 1;
}

static void remove_payload(twp_vehicle *v)
{
  if (v->payload_j != NULL)
    dJointDestroy(v->payload_j);
  if (v->payload != NULL)
    dBodyDestroy(v->payload);
  v->payload_j = NULL;
  v->payload = NULL;
  v->payload_mass = 0.0;
}

int twp_vehicle_payload(twp_vehicle *v, double mass, const double pos[3])
{
  dVector3 p, u;
  const dReal *w;
  dMass m;
  double rel[3];
  if (!(mass >= 0.0) || !isfinite(mass))
    return TWB_EINVAL;
  remove_payload(v);
  if (mass == 0.0)
    return 0;
  twb_sub(pos, v->com_front_O, rel);
  if ((v->payload = dBodyCreate(v->world)) == NULL || (v->payload_j = dJointCreateFixed(v->world, 0)) == NULL) {
    remove_payload(v);
    return TWB_ENOMEM;
  }
  dMassSetSphereTotal(&m, mass, PAYLOAD_RADIUS);
  dBodySetMass(v->payload, &m);
  dBodyGetRelPointPos(v->front, rel[0], rel[1], rel[2], p);
  dBodyGetRelPointVel(v->front, rel[0], rel[1], rel[2], u);
  w = dBodyGetAngularVel(v->front);
  dBodySetPosition(v->payload, p[0], p[1], p[2]);
  dBodySetRotation(v->payload, dBodyGetRotation(v->front));
  dBodySetLinearVel(v->payload, u[0], u[1], u[2]);
  dBodySetAngularVel(v->payload, w[0], w[1], w[2]);
  dJointAttach(v->payload_j, v->payload, v->front);
  dJointSetFixed(v->payload_j);
  v->payload_mass = mass;
  return 0;
}
