/* twp_sense: what the vehicle's ideal sensors read (IMU, joints, wheels,
 * cylinders) and the simulator's truth (contacts, support polygon, tilt
 * axis, static margin, CoM, tilt), in the frames the wire contract uses. */
#include "twp_vehicle_internal.h"

#include <string.h>

#include "twb_math.h"
#include "twm_attitude.h"
#include "twm_margins.h"
#include "twm_support.h"

/* A wheel carries load when its normal force exceeds this share of m g:
 * 1e-3 is well above ODE's solver residual and far below a wheel's share. */
#define CONTACT_FORCE_FRACTION 1e-3

/* u (in G) in the front frame's axes. */
static void in_front(const twp_vehicle *v, const double u[3], double out[3])
{
  dVector3 r;
  dBodyVectorFromWorld(v->front, u[0], u[1], u[2], r);
  memcpy(out, r, 3 * sizeof out[0]);
}

void twp__point_O(const twp_vehicle *v, double pos[3], double vel[3])
{
  dVector3 p, u;
  dBodyGetRelPointPos(v->front, -v->com_front_O[0], -v->com_front_O[1], -v->com_front_O[2], p);
  dBodyGetRelPointVel(v->front, -v->com_front_O[0], -v->com_front_O[1], -v->com_front_O[2], u);
  if (pos != NULL)
    memcpy(pos, p, 3 * sizeof pos[0]);
  if (vel != NULL)
    memcpy(vel, u, 3 * sizeof vel[0]);
}

double twp__hinge_torque(dJointID j, const dJointFeedback *fb)
{
  dVector3 anchor, axis;
  double r[3], t[3];
  dJointGetHingeAnchor(j, anchor);
  dJointGetHingeAxis(j, axis);
  twb_sub(dBodyGetPosition(dJointGetBody(j, 0)), anchor, r);
  twb_cross(r, fb->f1, t);
  twb_axpy(fb->t1, 1.0, t, t);
  return twb_dot(axis, t);
}

double twp__tilt(const twp_vehicle *v, double *rate)
{
  const dReal *Rm = dBodyGetRotation(v->front), *wd = dBodyGetAngularVel(v->front);
  double n[3], y[3] = {Rm[1], Rm[5], Rm[9]}, z[3] = {Rm[2], Rm[6], Rm[10]}, w[3] = {wd[0], wd[1], wd[2]};
  twp_ground_plane_normal(v->g, n);
  return twm_frame_roll(y, z, n, w, rate);
}

void twp__com_motion(const twp_vehicle *v, double *mass, double com[3], double vel[3])
{
  dBodyID all[TWP_MAX_BODIES];
  double m = 0.0, s[3] = {0, 0, 0}, p[3] = {0, 0, 0};
  int nb = twp__body_list(v, all);
  for (int i = 0; i < nb; i++) {
    dMass bm;
    dBodyGetMass(all[i], &bm);
    m += bm.mass;
    twb_axpy(s, bm.mass, dBodyGetPosition(all[i]), s);
    twb_axpy(p, bm.mass, dBodyGetLinearVel(all[i]), p);
  }
  for (int k = 0; k < 3; k++) {
    com[k] = s[k] / m;
    if (vel != NULL)
      vel[k] = p[k] / m;
  }
  if (mass != NULL)
    *mass = m;
}

void twp_vehicle_com(const twp_vehicle *v, double *mass, double com[3])
{
  twp__com_motion(v, mass, com, NULL);
}

void twp_vehicle_com_O(const twp_vehicle *v, double com_O[3])
{
  double com[3], pO[3], d[3];
  twp_vehicle_com(v, NULL, com);
  twp__point_O(v, pO, NULL);
  twb_sub(com, pO, d);
  in_front(v, d, com_O);
}

void twp_vehicle_wheel_centres_O(const twp_vehicle *v, double centre_O[4][3])
{
  double pO[3];
  twp__point_O(v, pO, NULL);
  for (int k = 0; k < 4; k++) {
    double d[3];
    twb_sub(dGeomGetPosition(v->tyre[k]), pO, d); /* from O to the axle centre */
    in_front(v, d, centre_O[k]);
  }
}

/* The IMU's inertial frame is the gravity frame (gravity along -z), which the
 * tilt table's frame G is turned from by phi about x: q_W = q_x(phi) q_G
 * (quaternions w, x, y, z), and the table turns at phi_dot about x. */
static void imu_attitude(double phi, const dReal *q, double att[4])
{
  double c = cos(0.5 * phi), s = sin(0.5 * phi);
  att[0] = c * q[0] - s * q[1];
  att[1] = c * q[1] + s * q[0];
  att[2] = c * q[2] - s * q[3];
  att[3] = c * q[3] + s * q[2];
}

static void sense_state(const twp_vehicle *v, tiltwin_ChassisState *st)
{
  const dReal *q = dBodyGetQuaternion(v->front), *w = dBodyGetAngularVel(v->front);
  /* the gyro senses the body's rate relative to the table plus the table's own */
  double rate[3] = {w[0] + v->phi_dot, w[1], w[2]}, vO[3], sf[3];
  imu_attitude(v->phi, q, st->att_q);
  in_front(v, rate, st->gyro);
  twp__point_O(v, NULL, vO);
  in_front(v, vO, st->vel);
  twb_sub(v->aO, v->gvec, sf);
  in_front(v, sf, st->accel);
  st->artic_angle = twp__artic_angle(v);
  st->artic_rate = dJointGetHingeAngleRate(v->artic);
  st->steer_torque = twp__hinge_torque(v->artic, &v->fb_artic);
  for (int k = 0; k < 4; k++) {
    st->leg_angle[k] = twp__leg_angle(v, k);
    st->leg_rate[k] = dJointGetHingeAngleRate(v->leg_j[k]);
    st->leg_length[k] = v->c->L1;
    st->wheel_speed[k] = v->spin_rate[k];
    st->drive_torque[k] = v->drive_t[k];
    st->leg_cyl_force[k] = twp__hinge_torque(v->leg_j[k], &v->fb_leg[k]) / v->c->leg_cyl_lever;
  }
  st->status = 0;
}

/* o = R_x(phi) p: into the frame where the tilted gravity points down (o
 * may alias p). */
static void rot_x(double phi, const double p[3], double o[3])
{
  double c = cos(phi), s = sin(phi), y = p[1], z = p[2];
  o[0] = p[0];
  o[1] = c * y - s * z;
  o[2] = s * y + c * z;
}

/* The tilt axis, by the twin's rule (twm_margins_tip_axis). With only two
 * wheels loaded the static margin is that edge's. p and cg in the gravity
 * frame. */
static void truth_axis(const twp_vehicle *v, const double p[4][3], const int in_contact[4], const double cg[3],
                       double mass, tiltwin_PlantTruth *tr)
{
  twm_support foot;
  twm_margins mg;
  twm_margin_input in = twm_margin_input_default();
  int e;
  if (twm_support_build(p, NULL, 4, cg, &foot) != 0)
    return;
  in.mass = mass;
  in.gravity = v->c->gravity;
  rot_x(v->phi, dBodyGetAngularVel(v->front), in.omega); /* the front frame's motion, for the tilting energy */
  rot_x(v->phi, dBodyGetLinearVel(v->front), in.vel);
  in.edge_slides = twp_vehicle_tyres_slide(v);
  in.has_wheel_loads = 1; /* where the ground holds an edge, for tyres that slide */
  for (int k = 0; k < 4; k++)
    in.wheel_load[k] = tr->normal_force[k];
  /* the axis under gravity alone (the twin's rule), its margin under the
   * true load */
  if (twm_margins_compute(&foot, &in, &mg) != 0)
    return;
  e = twm_margins_tip_axis(&foot, &mg, in_contact, NULL);
  rot_x(v->phi, v->acom, in.accel);
  if (twm_margins_compute(&foot, &in, &mg) != 0)
    return;
  tr->dyn_energy_margin = mg.edge[e].dyn_energy;
  tr->axis_wheels[0] = (uint8_t)foot.edge[e].from;
  tr->axis_wheels[1] = (uint8_t)foot.edge[e].to;
  memcpy(tr->axis_point, foot.edge[e].p, sizeof tr->axis_point); /* in the gravity frame, G */
  memcpy(tr->axis_dir, foot.edge[e].tip_axis, sizeof tr->axis_dir);
  if (tr->polygon_n == 2)
    tr->static_margin = mg.edge[e].static_margin;
}

/* Support polygon, critical axis and static margin, in the gravity frame. */
static void truth_support(const twp_vehicle *v, const int in_contact[4], const double com[3], double mass,
                          tiltwin_PlantTruth *tr)
{
  double p[4][3], cg[3];
  twm_support sup;
  twm_margins mg;
  twm_margin_input in = twm_margin_input_default();
  int n = 0;
  for (int k = 0; k < 4; k++)
    rot_x(v->phi, tr->contact[k], p[k]);
  rot_x(v->phi, com, cg);
  tr->static_margin = tr->dyn_energy_margin = NAN;
  for (int i = 0; i < 3; i++)
    tr->axis_point[i] = tr->axis_dir[i] = NAN;
  if (twm_support_build(TWB_CM33(p), in_contact, 4, cg, &sup) != 0) {
    for (int k = 0; k < 4; k++)
      if (in_contact[k])
        tr->polygon[n++] = (uint8_t)k;
    tr->polygon_n = (uint8_t)n;
    truth_axis(v, TWB_CM33(p), in_contact, cg, mass, tr);
    return;
  }
  tr->polygon_n = (uint8_t)sup.n;
  for (int i = 0; i < sup.n; i++)
    tr->polygon[i] = (uint8_t)sup.index[i];
  in.mass = mass;
  in.gravity = v->c->gravity;
  if (twm_margins_compute(&sup, &in, &mg) == 0)
    tr->static_margin = mg.static_margin;
  truth_axis(v, TWB_CM33(p), in_contact, cg, mass, tr);
}

static void sense_truth(const twp_vehicle *v, tiltwin_PlantTruth *tr)
{
  double mass, com[3], n[3];
  int in_contact[4];
  twp_vehicle_com(v, &mass, com);
  twp_ground_plane_normal(v->g, n);
  for (int k = 0; k < 4; k++) {
    in_contact[k] = v->touching[k] && v->fn[k] > CONTACT_FORCE_FRACTION * mass * v->c->gravity;
    tr->in_contact[k] = in_contact[k] != 0;
    tr->normal_force[k] = v->touching[k] ? v->fn[k] : 0.0;
    if (v->touching[k])
      memcpy(tr->contact[k], v->contact_pos[k], sizeof tr->contact[k]);
    else /* the point under the tyre's centre */
      twb_axpy(dGeomGetPosition(v->tyre[k]), -v->c->r, n, tr->contact[k]);
  }
  memcpy(tr->com, com, sizeof tr->com);
  tr->tilt_angle = twp__tilt(v, &tr->tilt_rate);
  truth_support(v, in_contact, com, mass, tr);
  /* The contract's G has gravity along -z: on the tilt table (gravity tilted
   * by phi about x) that is the simulation's frame turned by phi. */
  for (int k = 0; k < 4; k++)
    rot_x(v->phi, tr->contact[k], tr->contact[k]);
  rot_x(v->phi, com, tr->com);
}

void twp_vehicle_sense(const twp_vehicle *v, tiltwin_ChassisState *st, tiltwin_PlantTruth *tr)
{
  if (st != NULL)
    sense_state(v, st);
  if (tr != NULL)
    sense_truth(v, tr);
}
