/* twp_vehicle: the ODE model of one chassis (bodies, joints, motors, tyres),
 * its actuator control, sensors and truth. Geometry convention: twm_types.h. */
#include "twp_vehicle.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <ode/ode.h>

#include "twm_kin.h"
#include "twm_margins.h"
#include "twm_support.h"
#include "twp_ode.h"
#include "twp_soft.h"

/* Position loop gain of the hydraulic servos (leg cylinders, steering) in
 * HOLD and POSITION modes, 1/s: a 0.1 s time constant, typical of a
 * proportional-valve cylinder servo, well below the tyre-mass bounce
 * frequency (about 20 rad/s) so holding does not excite it. */
#define SERVO_GAIN 10.0
/* A wheel carries load when its normal force exceeds this share of m g:
 * 1e-3 is well above ODE's solver residual and far below a wheel's share. */
#define CONTACT_FORCE_FRACTION 1e-3
/* Before time 0 the machine settles at rest into static equilibrium on its
 * tyres (brakes on, legs held) for SETTLE_TIME with velocity damping of
 * time constant SETTLE_TAU, so a run starts from rest on the ground instead
 * of from a drop; the damping is then off. The settling only has to reach
 * the static equilibrium, which the soft tyres (ERP and CFM from their
 * stiffness and damping for the step used, twp_soft) and the held joints
 * make the same at any step, so it steps at SETTLE_STEP (or the scenario's
 * step if longer): 100 steps instead of 500 at 1 ms. The tyres' vertical
 * mode (about 3.3 Hz) is resolved with 60 steps a period. */
#define SETTLE_TIME 0.5   /* s */
#define SETTLE_TAU 0.1    /* s */
#define SETTLE_STEP 0.005 /* s */
/* Longitudinal slip stiffness of a tyre per unit of its load, 1 (force per
 * unit slip over normal force): the slope at zero slip of the Brixius
 * traction equation for off-road tyres (ASABE D497), 0.88 x 7.5 (1 -
 * exp(-0.1 Bn)), which is 6.6 on firm ground (large mobility number Bn). It
 * is taken at the wheel's static share of the weight, m g / 4. */
#define TYRE_SLIP_PER_LOAD 6.6
/* Radius (m) of the payload's inertia sphere: a compact load (logs in a bunk). */
#define PAYLOAD_RADIUS 0.25

typedef struct joint_ctl {
  int mode;        /* TWP_MODE_HOLD..TWP_MODE_ACCEL */
  double value;    /* rad (hold, position), rad/s (rate), rad/s^2 (accel) */
  double t_end;    /* s, when the action ends and the joint holds */
  double rate_cmd; /* rad/s, integrated rate of an ACCEL action */
  int commanded;   /* an outside command owns the joint */
} joint_ctl;

typedef struct wheel_drive {
  int mode;        /* TWP_MODE_SPEED, _TORQUE or _COAST */
  double value;    /* m/s or N m */
  double t_end;    /* s, when the action ends and the wheel coasts */
  int commanded;
} wheel_drive;

/* One tyre contact as the step builds it (see make_contacts). */
typedef struct tyre_contact {
  double roll[3]; /* 1, rolling direction: axle x n, normalised */
  double lever;   /* m, wheel centre to contact point (the loaded rolling radius) */
  double cosine;  /* 1, |axle x n|: 1 unless the wheel leans against the surface */
  double t1[3];   /* 1, ODE's friction direction 1: roll when driven, else lateral */
  double lim1;    /* N, absolute bound of direction 1, or 0: mu times the normal force */
  int two;        /* direction 2 (n x t1) is a friction row too */
} tyre_contact;

struct twp_vehicle {
  const twm_chassis *c;
  const twp_scenario *s;
  const twp_ground *g;
  uint32_t id;
  dWorldID world;
  dJointGroupID contacts;
  dBodyID front, rear, leg[4], payload; /* leg k carries wheel k (its spin is kinematic) */
  dGeomID tyre[4];              /* wheel k's sphere, on leg body k */
  dJointID artic, leg_j[4], payload_j;
  dJointFeedback fb_artic, fb_leg[4], fb_contact[4][2];
  dJointFeedback fb_row[4][2][3]; /* the speculative solve's rows of each contact (normal, t1, t2) */
  dJointID row_j[4][2][3];      /* their double-ball joints on leg k, disabled while unused (contact_rows) */
  int n_rows[4][2];             /* how many of them */
  dContactGeom contact_geom[4][2];
  tyre_contact tc[4][2];
  double axle_b[4][3];          /* 1, wheel k's axle in leg body k's frame */
  double spin_rate[4];          /* rad/s, wheel spin relative to its leg (positive drives forward) */
  double drive_t[4];            /* N m, drive torque: the tyre's force along its rolling direction times its lever */
  double slip_stiffness;        /* N, tyre longitudinal slip stiffness (force per unit slip), TYRE_SLIP_PER_LOAD */
  int n_contacts[4];            /* contact joints of each tyre in this step (0..2) */
  double gamma0, theta0[4];     /* rad, joint angles at creation (hinge zero) */
  double com_front_O[3];        /* m, front frame CoM in O */
  joint_ctl leg_ctl[4], steer_ctl;
  wheel_drive drive[4];
  unsigned char started[TWP_MAX_ACTIONS];
  int stalled[4];
  double leg_factor[4];         /* 1, cylinder force factor */
  double tyre_factor[4];        /* 1, tyre stiffness and damping factor */
  double payload_mass;          /* kg */
  long long n;                  /* steps taken */
  double phi;                   /* rad, table tilt */
  double phi_dot;               /* rad/s, its rate */
  double gvec[3];               /* m/s^2, gravity in G */
  double vO_prev[3];            /* m/s, velocity of O in G at the previous step */
  double aO[3];                 /* m/s^2, acceleration of O in G over the last step */
  int touching[4];              /* a contact joint existed in the last step */
  double contact_pos[4][3];     /* m, contact points in G */
  double fn[4];                 /* N, normal forces */
  unsigned long ode_seed;       /* ODE's own RNG (quickstep ordering), per vehicle */
  double motor_fmax[5];         /* N m, force limits of the motors this step (speculative step) */
  double motor_q[5];            /* rad, their hinge angles at the start of this step (apply_actuators) */
  unsigned char relaxed[5];     /* motor i's limit was lifted for the first solve */
  unsigned char tyre_relaxed[4]; /* tyre k's contacts were unbounded rows in it */
  int hold[5 + 4];              /* steps left in which motor i (0..4) / tyre k (5 + k) keeps its bounds in it */
  twp_solver_stats solver;      /* speculative solves kept and failed */
  twp_ode_diag diag;
};

/* ------------------------------------------------------------ small vector helpers */

static double dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double o[3])
{
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
}

static void mat_vec(double R[3][3], const double v[3], double o[3])
{
  for (int i = 0; i < 3; i++)
    o[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
}

static void mat_mul(double A[3][3], double B[3][3], double C[3][3])
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
}

static void to_dmatrix(double R[3][3], dMatrix3 M)
{
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++)
      M[4 * i + j] = R[i][j];
    M[4 * i + 3] = 0.0;
  }
}

static void copy3(const dReal *src, double dst[3])
{
  dst[0] = src[0];
  dst[1] = src[1];
  dst[2] = src[2];
}

/* ------------------------------------------------------------ construction */

/* Initial attitude: z along the ground normal at (x, y), x the heading made
 * perpendicular to it. */
static void initial_rotation(const twp_ground *g, double yaw, double R[3][3])
{
  double n[3], x[3] = {cos(yaw), sin(yaw), 0.0}, y[3], d;
  twp_ground_plane_normal(g, n);
  d = dot3(x, n);
  for (int i = 0; i < 3; i++)
    x[i] -= d * n[i];
  d = sqrt(dot3(x, x));
  for (int i = 0; i < 3; i++)
    x[i] /= d;
  cross3(n, x, y);
  for (int i = 0; i < 3; i++) {
    R[i][0] = x[i];
    R[i][1] = y[i];
    R[i][2] = n[i];
  }
}

/* Height of O so that the lowest tyre touches the ground, pressed in by the
 * mean static tyre deflection m g / (4 kz): the machine starts near rest. */
static double initial_height(const twp_vehicle *v, double R[3][3], const double xy[2],
                             double centre_O[4][3])
{
  const twm_chassis *c = v->c;
  double n[3], z = -INFINITY, m = c->front.mass + c->rear.mass + 4.0 * (c->leg.mass + c->wheel.mass);
  twp_ground_plane_normal(v->g, n);
  for (int k = 0; k < 4; k++) {
    double cG[3];
    mat_vec(R, centre_O[k], cG);
    double zk = twp_ground_height(v->g, xy[0] + cG[0], xy[1] + cG[1]) + v->c->r / n[2] - cG[2];
    z = fmax(z, zk);
  }
  return z - m * c->gravity / (4.0 * c->tyre_kz) / n[2];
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
static dBodyID place_body(twp_vehicle *v, dMass *m, double Rg[3][3], const double og[3])
{
  dBodyID body = dBodyCreate(v->world);
  double com_l[3] = {m->c[0], m->c[1], m->c[2]}, com_g[3];
  dMatrix3 R;
  dMassTranslate(m, -com_l[0], -com_l[1], -com_l[2]);
  mat_vec(Rg, com_l, com_g);
  dBodySetMass(body, m);
  dBodySetPosition(body, og[0] + com_g[0], og[1] + com_g[1], og[2] + com_g[2]);
  to_dmatrix(Rg, R);
  dBodySetRotation(body, R);
  return body;
}

/* A body of mass properties b (mirrored by M) whose frame has rotation Rg
 * and origin og in G. */
static dBodyID make_body(twp_vehicle *v, const twm_body *b, const double M[3], double Rg[3][3],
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
 * make_contacts and docs/plant.md). */
static dBodyID make_leg_body(twp_vehicle *v, const double M[3], double Rg[3][3], const double piv[3],
                             const double ctr[3])
{
  static const double zero[3] = {0, 0, 0};
  double d[3], ctr_l[3];
  dMass ml, mw;
  for (int i = 0; i < 3; i++)
    d[i] = ctr[i] - piv[i];
  for (int i = 0; i < 3; i++)
    ctr_l[i] = Rg[0][i] * d[0] + Rg[1][i] * d[1] + Rg[2][i] * d[2]; /* Rg^T d */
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

static void build_frames(twp_vehicle *v, const twm_joints *j0, double R[3][3], const double t[3])
{
  static const double id[3] = {1, 1, 1};
  double Tr[4][4], Rr[3][3], Rrear[3][3], z[3] = {R[0][2], R[1][2], R[2][2]};
  twm_kin_rear_transform(j0->gamma, Tr);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      Rr[i][k] = Tr[i][k];
  mat_mul(R, Rr, Rrear);
  v->front = make_body(v, &v->c->front, id, R, t);
  v->rear = make_body(v, &v->c->rear, id, Rrear, t);
  v->artic = make_hinge(v, v->rear, v->front, t, z);
  set_stops(v->artic, -v->c->artic_max - j0->gamma, v->c->artic_max - j0->gamma);
  dJointSetFeedback(v->artic, &v->fb_artic);
  memcpy(v->com_front_O, v->c->front.com, sizeof v->com_front_O);
}

/* Leg k's row joints for the speculative solve (contact_rows): created once,
 * attached to the leg and the world, disabled until a step uses them.
 * Returns 0 or -1. */
static int make_rows(twp_vehicle *v, int k)
{
  for (int i = 0; i < 2; i++)
    for (int r = 0; r < 3; r++) {
      dJointID j = dJointCreateDBall(v->world, 0);
      if (j == NULL)
        return -1;
      dJointAttach(j, v->leg[k], 0);
      dJointSetDBallParam(j, dParamERP, 1.0);
      dJointSetFeedback(j, &v->fb_row[k][i][r]);
      dJointDisable(j);
      v->row_j[k][i][r] = j;
    }
  return 0;
}

/* Leg arm k with wheel k, its hinge, the axle and the tyre geom. */
static int build_leg(twp_vehicle *v, int k, const twm_joints *j0, double R[3][3], const double t[3],
                     const double centre_O[3])
{
  const twm_chassis *c = v->c;
  double T[4][4], Rl[3][3], Rg[3][3], piv_O[3], piv[3], ctr[3], w0[3], P0[3], axis[3], axle[3];
  double s = (k == TWM_FL || k == TWM_FR) ? 1.0 : -1.0, l = (k == TWM_FL || k == TWM_RL) ? 1.0 : -1.0;
  double M[3] = {s, l, 1.0}, y[3] = {0, 1, 0}, yr[3];
  dBodyID frame = s > 0 ? v->front : v->rear;
  twm_kin_leg_transform(c, j0, k, T);
  twm_kin_pivot0(c, k, P0, w0);
  for (int i = 0; i < 3; i++) {
    for (int m = 0; m < 3; m++)
      Rl[i][m] = T[i][m];
    piv_O[i] = T[i][3];
  }
  mat_mul(R, Rl, Rg);
  mat_vec(R, piv_O, piv);
  mat_vec(R, centre_O, ctr);
  for (int i = 0; i < 3; i++) {
    piv[i] += t[i];
    ctr[i] += t[i];
  }
  v->leg[k] = make_leg_body(v, M, Rg, piv, ctr);
  /* the swing axis w_k and the axle (O's y) turn with the frame, not with the swing */
  {
    double Tr[4][4], Rf[3][3], Rfg[3][3];
    twm_kin_rear_transform(s > 0 ? 0.0 : j0->gamma, Tr);
    for (int i = 0; i < 3; i++)
      for (int m = 0; m < 3; m++)
        Rf[i][m] = Tr[i][m];
    mat_mul(R, Rf, Rfg);
    mat_vec(Rfg, w0, axis);
    mat_vec(Rfg, y, yr);
    memcpy(axle, yr, sizeof axle);
  }
  v->leg_j[k] = make_hinge(v, v->leg[k], frame, piv, axis);
  set_stops(v->leg_j[k], c->leg_angle_min - j0->theta[k], c->leg_angle_max - j0->theta[k]);
  dJointSetFeedback(v->leg_j[k], &v->fb_leg[k]);
  if (make_rows(v, k) != 0)
    return TWB_ENOMEM;
  {
    dVector3 ab;
    dBodyVectorFromWorld(v->leg[k], axle[0], axle[1], axle[2], ab);
    copy3(ab, v->axle_b[k]);
  }
  if ((v->tyre[k] = dCreateSphere(0, c->r)) == NULL)
    return TWB_ENOMEM;
  dGeomSetBody(v->tyre[k], v->leg[k]);
  dGeomSetOffsetWorldPosition(v->tyre[k], ctr[0], ctr[1], ctr[2]);
  return 0;
}

static int physics_step(twp_vehicle *v, double h);
static void apply_actuators(twp_vehicle *v, double t, double h);
static void point_O(const twp_vehicle *v, double pos[3], double vel[3]);

#define MAX_BODIES 7 /* two frames, four legs with their wheels, the payload */

static int body_list(const twp_vehicle *v, dBodyID b[MAX_BODIES])
{
  dBodyID all[MAX_BODIES] = {v->front, v->rear, v->leg[0], v->leg[1], v->leg[2], v->leg[3], v->payload};
  memcpy(b, all, sizeof all);
  return v->payload != NULL ? MAX_BODIES : MAX_BODIES - 1;
}

/* Velocity damping of every body, 1 per step (ODE's bodies take the
 * world's damping when they are created, not when the world's changes). */
static void set_damping(const twp_vehicle *v, double scale)
{
  dBodyID b[MAX_BODIES];
  int n = body_list(v, b);
  for (int i = 0; i < n; i++)
    dBodySetDamping(b[i], scale, scale);
}

/* Lets the machine come to rest (see SETTLE_TIME). Returns 0 or TWB_EODE. */
static int settle(twp_vehicle *v)
{
  double h = fmax(SETTLE_STEP, v->s->step);
  long long n = llround(SETTLE_TIME / h);
  set_damping(v, 1.0 - exp(-h / SETTLE_TAU));
  for (long long i = 0; i < n; i++) {
    int rc;
    apply_actuators(v, 0.0, h);
    if ((rc = physics_step(v, h)) != 0)
      return rc;
  }
  set_damping(v, 0.0);
  return 0;
}

/* Adds the initial forward speed to the settled machine. */
static void set_initial_motion(twp_vehicle *v, double R[3][3])
{
  double fwd[3] = {R[0][0], R[1][0], R[2][0]};
  dBodyID all[MAX_BODIES];
  int n = body_list(v, all);
  for (int i = 0; i < n; i++) {
    const dReal *u = dBodyGetLinearVel(all[i]);
    dBodySetLinearVel(all[i], u[0] + v->s->speed * fwd[0], u[1] + v->s->speed * fwd[1], u[2] + v->s->speed * fwd[2]);
  }
  for (int k = 0; k < 4; k++)
    v->spin_rate[k] = v->s->speed / v->c->r;
  point_O(v, NULL, v->vO_prev);
}

static void init_controls(twp_vehicle *v, const twm_joints *j0, double speed)
{
  for (int k = 0; k < 4; k++) {
    v->leg_ctl[k] = (joint_ctl){TWP_MODE_HOLD, j0->theta[k], INFINITY, 0.0, 0};
    v->drive[k] = (wheel_drive){TWP_MODE_SPEED, speed, INFINITY, 0};
    v->leg_factor[k] = 1.0;
    v->tyre_factor[k] = 1.0;
  }
  v->steer_ctl = (joint_ctl){TWP_MODE_HOLD, j0->gamma, INFINITY, 0.0, 0};
}

static int check_initial(const twp_vehicle *v, twm_joints *j0, char *err, size_t errlen)
{
  const twm_chassis *c = v->c;
  j0->gamma = v->s->gamma;
  for (int k = 0; k < 4; k++) {
    j0->theta[k] = isnan(v->s->theta[k]) ? c->leg_angle0 : v->s->theta[k];
    if (j0->theta[k] < c->leg_angle_min || j0->theta[k] > c->leg_angle_max) {
      snprintf(err, errlen, "%s: field 'initial.leg_deg[%d]': %.2f deg is outside the chassis's stops [%.2f, %.2f] deg",
               v->s->path, k, j0->theta[k] * 180 / M_PI, c->leg_angle_min * 180 / M_PI, c->leg_angle_max * 180 / M_PI);
      return TWB_EPHYS;
    }
  }
  if (fabs(j0->gamma) > c->artic_max) {
    snprintf(err, errlen, "%s: field 'initial.artic_deg': %.2f deg is beyond the chassis's stop %.2f deg", v->s->path,
             j0->gamma * 180 / M_PI, c->artic_max * 180 / M_PI);
    return TWB_EPHYS;
  }
  return 0;
}

int twp_vehicle_create(const twm_chassis *c, const twp_scenario *s, const twp_ground *g, uint32_t id,
                       twp_vehicle **out, char *err, size_t errlen)
{
  twp_vehicle *v = calloc(1, sizeof *v);
  twm_joints j0;
  double R[3][3], t[3], centre_O[4][3];
  int rc;
  if (v == NULL)
    return TWB_ENOMEM;
  memset(&j0, 0, sizeof j0);
  *v = (twp_vehicle){.c = c, .s = s, .g = g, .id = id, .ode_seed = (unsigned long)(s->seed ^ id)};
  v->diag.vehicle_id = id;
  if ((rc = check_initial(v, &j0, err, errlen)) != 0)
    goto fail_free;
  if ((rc = twm_kin_wheel_centres(c, &j0, centre_O)) != 0) {
    snprintf(err, errlen, "%s: initial joints rejected by the kinematics", s->path);
    goto fail_free;
  }
  rc = TWB_ENOMEM;
  if ((v->world = dWorldCreate()) == NULL)
    goto fail_free;
  if ((v->contacts = dJointGroupCreate(0)) == NULL)
    goto fail_world;
  twp_ground_gravity(c->gravity, 0.0, v->gvec);
  dWorldSetGravity(v->world, v->gvec[0], v->gvec[1], v->gvec[2]);
  if (s->quickstep)
    dWorldSetQuickStepNumIterations(v->world, s->iterations);
  initial_rotation(g, s->yaw, R);
  t[0] = s->pos[0];
  t[1] = s->pos[1];
  t[2] = initial_height(v, R, s->pos, centre_O);
  build_frames(v, &j0, R, t);
  for (int k = 0; k < 4; k++)
    if ((rc = build_leg(v, k, &j0, R, t, centre_O[k])) != 0)
      goto fail_world;
  {
    double m, com[3];
    twp_vehicle_com(v, &m, com);
    v->slip_stiffness = TYRE_SLIP_PER_LOAD * m * c->gravity / 4.0;
  }
  v->gamma0 = j0.gamma;
  memcpy(v->theta0, j0.theta, sizeof v->theta0);
  init_controls(v, &j0, 0.0);
  if ((rc = settle(v)) != 0) {
    snprintf(err, errlen, "%s: vehicle %u did not come to rest on the ground at the start", s->path, (unsigned)id);
    twp_vehicle_destroy(v);
    return TWB_EPHYS;
  }
  init_controls(v, &j0, s->speed);
  set_initial_motion(v, R);
  *out = v;
  return 0;
fail_world:
  twp_vehicle_destroy(v);
  snprintf(err, errlen, "out of memory building vehicle %u", (unsigned)id);
  return rc;
fail_free:
  free(v);
  return rc;
}

void twp_vehicle_destroy(twp_vehicle *v)
{
  if (v == NULL)
    return;
  for (int k = 0; k < 4; k++)
    if (v->tyre[k] != NULL)
      dGeomDestroy(v->tyre[k]);
  if (v->contacts != NULL)
    dJointGroupDestroy(v->contacts);
  if (v->world != NULL)
    dWorldDestroy(v->world);
  free(v);
}

/* ------------------------------------------------------------ actuators */

static double clampd(double x, double lim)
{
  return fmax(-lim, fmin(lim, x));
}

static void start_joint(joint_ctl *ctl, int mode, double value, double t_end, double q, double qd)
{
  ctl->mode = mode;
  ctl->value = mode == TWP_MODE_HOLD ? q : value;
  ctl->t_end = t_end;
  ctl->rate_cmd = qd;
}

static double leg_angle(const twp_vehicle *v, int k)
{
  return v->theta0[k] + dJointGetHingeAngle(v->leg_j[k]);
}

static double artic_angle(const twp_vehicle *v)
{
  return v->gamma0 + dJointGetHingeAngle(v->artic);
}

static void start_action(twp_vehicle *v, const twp_action *a, double t)
{
  double t_end = t + a->duration;
  if (a->target == TWP_ACT_STEER && !v->steer_ctl.commanded) {
    start_joint(&v->steer_ctl, a->mode, a->value, t_end, artic_angle(v), dJointGetHingeAngleRate(v->artic));
    return;
  }
  for (int k = 0; k < 4; k++) {
    if (!(a->mask & (1u << k)))
      continue;
    if (a->target == TWP_ACT_LEG && !v->leg_ctl[k].commanded)
      start_joint(&v->leg_ctl[k], a->mode, a->value, t_end, leg_angle(v, k), dJointGetHingeAngleRate(v->leg_j[k]));
    else if (a->target == TWP_ACT_DRIVE && !v->drive[k].commanded)
      v->drive[k] = (wheel_drive){a->mode, a->value, t_end, 0};
  }
}

static void run_schedule(twp_vehicle *v, double t)
{
  for (int i = 0; i < v->s->n_actions; i++) {
    if (v->started[i] || v->s->action[i].t > t)
      continue;
    v->started[i] = 1;
    start_action(v, &v->s->action[i], t);
  }
}

/* Motor velocity (rad/s) a joint controller asks for now. */
static double joint_velocity(joint_ctl *ctl, double q, double rate_max, double t, double h)
{
  double vel;
  if (t >= ctl->t_end)
    start_joint(ctl, TWP_MODE_HOLD, 0.0, INFINITY, q, 0.0);
  switch (ctl->mode) {
  case TWP_MODE_RATE:
    vel = ctl->value;
    break;
  case TWP_MODE_ACCEL:
    ctl->rate_cmd = clampd(ctl->rate_cmd + ctl->value * h, rate_max);
    vel = ctl->rate_cmd;
    break;
  default: /* HOLD and POSITION */
    vel = SERVO_GAIN * (ctl->value - q);
    break;
  }
  return clampd(vel, rate_max);
}

/* The drive acts through the tyre contacts (make_contacts); here only an
 * action that ended lets the wheel coast. */
static void apply_drive(twp_vehicle *v, int k, double t)
{
  wheel_drive *d = &v->drive[k];
  if (t >= d->t_end)
    *d = (wheel_drive){TWP_MODE_COAST, 0.0, INFINITY, d->commanded};
}

static void apply_actuators(twp_vehicle *v, double t, double h)
{
  const twm_chassis *c = v->c;
  double vel;
  v->motor_q[0] = dJointGetHingeAngle(v->artic);
  vel = joint_velocity(&v->steer_ctl, v->gamma0 + v->motor_q[0], c->steer_rate_max, t, h);
  dJointSetHingeParam(v->artic, dParamVel, vel);
  dJointSetHingeParam(v->artic, dParamFMax, c->steer_torque_max);
  for (int k = 0; k < 4; k++) {
    v->motor_q[k + 1] = dJointGetHingeAngle(v->leg_j[k]);
    vel = joint_velocity(&v->leg_ctl[k], v->theta0[k] + v->motor_q[k + 1], c->leg_rate_max, t, h);
    dJointSetHingeParam(v->leg_j[k], dParamVel, v->stalled[k] ? 0.0 : vel);
    dJointSetHingeParam(v->leg_j[k], dParamFMax, c->leg_cyl_fmax * c->leg_cyl_lever * v->leg_factor[k]);
    apply_drive(v, k, t);
  }
}

void twp_vehicle_command(twp_vehicle *v, const twp_command *cmd)
{
  for (int k = 0; k < 4; k++) {
    joint_ctl *lc = &v->leg_ctl[k];
    if (isfinite(cmd->leg_target[k])) {
      start_joint(lc, cmd->leg_mode[k], cmd->leg_target[k], INFINITY, leg_angle(v, k),
                  dJointGetHingeAngleRate(v->leg_j[k]));
      lc->commanded = 1;
    } else if (lc->commanded) {
      start_joint(lc, TWP_MODE_HOLD, 0.0, INFINITY, leg_angle(v, k), 0.0);
      lc->commanded = 0;
    }
    if (isfinite(cmd->drive_torque[k]))
      v->drive[k] = (wheel_drive){TWP_MODE_TORQUE, cmd->drive_torque[k], INFINITY, 1};
    else
      v->drive[k].commanded = 0;
  }
  if (isfinite(cmd->steer_target)) {
    start_joint(&v->steer_ctl, cmd->steer_mode, cmd->steer_target, INFINITY, artic_angle(v),
                dJointGetHingeAngleRate(v->artic));
    v->steer_ctl.commanded = 1;
  } else if (v->steer_ctl.commanded) {
    start_joint(&v->steer_ctl, TWP_MODE_HOLD, 0.0, INFINITY, artic_angle(v), 0.0);
    v->steer_ctl.commanded = 0;
  }
}

/* ------------------------------------------------------------ contacts and step */

/* Where each tyre touches the ground this step (contact_geom, n_contacts). */
static void find_contacts(twp_vehicle *v)
{
  for (int k = 0; k < 4; k++)
    v->n_contacts[k] = twp_ground_contacts(v->g, v->tyre[k], v->c->r, v->contact_geom[k]);
}

static double tyre_mu(const twp_vehicle *v)
{
  return v->c->tyre_mu * v->s->ground.friction;
}

/* Rolling direction, lever and lean of wheel k at contact cg. */
static void contact_kinematics(const twp_vehicle *v, int k, const dContactGeom *cg, tyre_contact *tc)
{
  const dReal *c = dGeomGetPosition(v->tyre[k]);
  dVector3 ax;
  double a[3], n[3], d[3];
  dBodyVectorToWorld(v->leg[k], v->axle_b[k][0], v->axle_b[k][1], v->axle_b[k][2], ax);
  copy3(ax, a);
  copy3(cg->normal, n);
  cross3(a, n, tc->roll);
  tc->cosine = sqrt(dot3(tc->roll, tc->roll));
  if (tc->cosine > 1e-9) {
    for (int i = 0; i < 3; i++)
      tc->roll[i] /= tc->cosine;
  } else { /* axle along the normal: the wheel lies flat, any tangent will do */
    dVector3 t1, t2;
    dPlaneSpace(cg->normal, t1, t2);
    copy3(t1, tc->roll);
  }
  for (int i = 0; i < 3; i++)
    d[i] = c[i] - cg->pos[i];
  tc->lever = sqrt(dot3(d, d));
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
 * relaxed lifts the bounds (the speculative solve, see physics_step). */
static void drive_surface(const twp_vehicle *v, int k, const double n[3], tyre_contact *tc, dSurfaceParameters *sp)
{
  int relaxed = v->tyre_relaxed[k];
  double mu = tyre_mu(v), lim = v->c->drive_torque_max / (tc->lever * v->n_contacts[k]);
  int driven = v->drive[k].mode == TWP_MODE_SPEED;
  tc->two = driven;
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
  } else {
    cross3(n, tc->roll, tc->t1);
  }
  sp->mu = relaxed ? dInfinity : tc->lim1 > 0.0 ? tc->lim1 : mu;
  sp->mu2 = !driven ? 0.0 : relaxed ? dInfinity : mu;
  if (!relaxed)
    sp->mode |= (tc->lim1 > 0.0 ? 0 : dContactApprox1_1) | (driven ? dContactApprox1_2 : 0);
}

/* A torque-driven wheel pushes at its first contact with T / lever along
 * the rolling direction, at most mu times the last step's normal force (a
 * wheel driven harder spins); its drive torque is what it transmits. */
static void drive_force(twp_vehicle *v, int k)
{
  const tyre_contact *tc = &v->tc[k][0];
  const dReal *p = v->contact_geom[k][0].pos;
  double f;
  if (v->drive[k].mode != TWP_MODE_TORQUE)
    return;
  v->drive_t[k] = 0.0;
  if (v->n_contacts[k] == 0 || !(tc->lever > 0.0))
    return;
  f = clampd(clampd(v->drive[k].value, v->c->drive_torque_max) / tc->lever, tyre_mu(v) * v->fn[k]);
  dBodyAddForceAtPos(v->leg[k], f * tc->roll[0], f * tc->roll[1], f * tc->roll[2], p[0], p[1], p[2]);
  v->drive_t[k] = f * tc->lever;
}

/* Contact i of tyre k as one ODE contact joint. Returns 0 or -1. */
static int contact_joint(twp_vehicle *v, int k, int i, const dContact *ct)
{
  dJointID j = dJointCreateContact(v->world, v->contacts, ct);
  if (j == NULL)
    return -1;
  dJointAttach(j, v->leg[k], 0);
  dJointSetFeedback(j, &v->fb_contact[k][i]);
  return 0;
}

/* One unbounded constraint row on its leg body at point p (G), through the
 * row joint j (make_rows): the velocity of p along the unit vector u equals
 * `rhs` (m/s) with constraint force mixing cfm. A double-ball joint to a
 * world point ROW_ARM behind p along u is exactly that row: its Jacobian is
 * u and (p - CoM) x u, and with ERP 1 its right-hand side is (target -
 * distance) / h, so the target is set to ROW_ARM + rhs h. */
#define ROW_ARM 1.0 /* m */
static void set_row(dJointID j, const dReal *p, const double u[3], double rhs, double cfm, double h)
{
  dJointEnable(j);
  dJointSetDBallAnchor1(j, p[0], p[1], p[2]);
  dJointSetDBallAnchor2(j, p[0] - ROW_ARM * u[0], p[1] - ROW_ARM * u[1], p[2] - ROW_ARM * u[2]);
  dJointSetDBallDistance(j, ROW_ARM + rhs * h);
  dJointSetDBallParam(j, dParamCFM, cfm);
}

/* Contact i of tyre k as the rows an ODE contact joint would make of ct
 * (ODE's contact.cpp: the normal's push-out k depth capped by the world's
 * correcting velocity, the friction directions t1 and n x t1 with their
 * surface velocity and slip), all unbounded. ODE's direct solver factors
 * unbounded rows at once but pivots each bounded one, and a contact
 * normal is always bounded (no pull), so the speculative solve states the
 * contacts this way; physics_step accepts it only if every normal force
 * came out pushing. */
static void contact_rows(twp_vehicle *v, int k, int i, const dContact *ct, double h)
{
  const dSurfaceParameters *sp = &ct->surface;
  double n[3], t1[3], t2[3], depth = ct->geom.depth - dWorldGetContactSurfaceLayer(v->world);
  double push = fmin(sp->soft_erp / h * fmax(depth, 0.0), dWorldGetContactMaxCorrectingVel(v->world));
  double cfm = dWorldGetCFM(v->world);
  dJointID *j = v->row_j[k][i];
  const dReal *p = ct->geom.pos;
  copy3(ct->geom.normal, n);
  copy3(ct->fdir1, t1);
  cross3(n, t1, t2);
  v->n_rows[k][i] = 2 + (sp->mu2 > 0.0);
  set_row(j[0], p, n, push, sp->soft_cfm, h);
  set_row(j[1], p, t1, sp->mode & dContactMotion1 ? sp->motion1 : 0.0, sp->mode & dContactSlip1 ? sp->slip1 : cfm, h);
  if (v->n_rows[k][i] == 3)
    set_row(j[2], p, t2, 0.0, cfm, h);
}

/* Empties the step's contact joints and disables the row joints. */
static void clear_contacts(twp_vehicle *v)
{
  dJointGroupEmpty(v->contacts);
  for (int k = 0; k < 4; k++)
    for (int i = 0; i < 2; i++)
      for (int r = 0; r < 3; r++)
        dJointDisable(v->row_j[k][i][r]);
}

/* After a speculative solve: each contact's force (the sum of its rows'),
 * as a contact joint's feedback would give it. */
static void gather_rows(twp_vehicle *v)
{
  for (int k = 0; k < 4; k++)
    for (int i = 0; i < (v->tyre_relaxed[k] ? v->n_contacts[k] : 0); i++) {
      dReal *f = v->fb_contact[k][i].f1;
      f[0] = f[1] = f[2] = 0.0;
      for (int r = 0; r < v->n_rows[k][i]; r++)
        for (int j = 0; j < 3; j++)
          f[j] += v->fb_row[k][i][r].f1[j];
    }
}

/* Contact joints for the contacts found: soft tyres on leg body k, the
 * friction pyramid scaled by the normal force in the wheel's rolling and
 * lateral directions, the drive (drive_surface, drive_force); a tyre in
 * tyre_relaxed is stated as unbounded rows instead (contact_rows), for the
 * speculative first solve (see physics_step). */
static int make_contacts(twp_vehicle *v, double h)
{
  const twm_chassis *c = v->c;
  for (int k = 0; k < 4; k++) {
    twp_soft soft;
    if (v->n_contacts[k] == 0)
      continue;
    if (twp_soft_from_spring(h, c->tyre_kz * v->tyre_factor[k], c->tyre_cz * v->tyre_factor[k], &soft) != 0)
      return TWB_EODE;
    for (int i = 0; i < v->n_contacts[k]; i++) {
      dContact ct;
      tyre_contact *tc = &v->tc[k][i];
      memset(&ct, 0, sizeof ct);
      ct.geom = v->contact_geom[k][i];
      contact_kinematics(v, k, &ct.geom, tc);
      drive_surface(v, k, ct.geom.normal, tc, &ct.surface);
      ct.surface.mode |= dContactSoftERP | dContactSoftCFM;
      ct.surface.soft_erp = soft.erp;
      ct.surface.soft_cfm = soft.cfm;
      for (int j = 0; j < 3; j++)
        ct.fdir1[j] = tc->t1[j];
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
  const tyre_contact *tc = &v->tc[k][0];
  const dReal *p = v->contact_geom[k][0].pos;
  double den = tc->lever * tc->cosine, u[3];
  dVector3 pv;
  dBodyGetPointVel(v->leg[k], p[0], p[1], p[2], pv);
  copy3(pv, u);
  return den > 1e-6 ? dot3(u, tc->roll) / den : v->spin_rate[k];
}

/* Wheel k's drive torque and spin after the step. SPEED holds the wheel at
 * its commanded rate unless the torque limit holds the tyre back; then, and
 * coasting or torque-driven, a wheel on the ground rolls with it and a
 * lifted one keeps its spin (no bearing friction). */
static void read_drive(twp_vehicle *v, int k)
{
  const wheel_drive *d = &v->drive[k];
  int limited = 0, speed = d->mode == TWP_MODE_SPEED;
  if (d->mode != TWP_MODE_TORQUE)
    v->drive_t[k] = 0.0;
  for (int i = 0; i < v->n_contacts[k] && speed; i++) {
    const tyre_contact *tc = &v->tc[k][i];
    double f = dot3(v->fb_contact[k][i].f1, tc->roll);
    v->drive_t[k] += f * tc->lever;
    limited |= tc->lim1 > 0.0 && fabs(f) >= tc->lim1 * (1.0 - 1e-6);
  }
  if (speed && !limited)
    v->spin_rate[k] = d->value / v->c->r;
  else if (v->n_contacts[k] > 0)
    v->spin_rate[k] = rolling_rate(v, k);
}

/* Normal forces and contact points (a tyre touching twice reports the sum
 * and the point that carries more), the drive's torque and the wheel's spin. */
static void read_contacts(twp_vehicle *v)
{
  for (int k = 0; k < 4; k++) {
    double best = -INFINITY;
    v->touching[k] = v->n_contacts[k] > 0;
    v->fn[k] = 0.0;
    for (int i = 0; i < v->n_contacts[k]; i++) {
      const dContactGeom *cg = &v->contact_geom[k][i];
      double f = dot3(v->fb_contact[k][i].f1, cg->normal);
      v->fn[k] += f;
      if (f > best) {
        best = f;
        copy3(cg->pos, v->contact_pos[k]);
      }
    }
    read_drive(v, k);
  }
  clear_contacts(v);
}

/* Position and velocity of O in G. */
static void point_O(const twp_vehicle *v, double pos[3], double vel[3])
{
  dVector3 p, u;
  dBodyGetRelPointPos(v->front, -v->com_front_O[0], -v->com_front_O[1], -v->com_front_O[2], p);
  dBodyGetRelPointVel(v->front, -v->com_front_O[0], -v->com_front_O[1], -v->com_front_O[2], u);
  if (pos != NULL)
    copy3(p, pos);
  if (vel != NULL)
    copy3(u, vel);
}

static double tilt_of(const twp_vehicle *v, double *rate);

static int ode_step(twp_vehicle *v, double h)
{
  twp_ode_diag *prev = twp_ode_bind(&v->diag);
  int ok;
  v->diag.t = twp_vehicle_time(v);
  dRandSetSeed(v->ode_seed);
  ok = v->s->quickstep ? dWorldQuickStep(v->world, h) : dWorldStep(v->world, h);
  v->ode_seed = dRandGetSeed();
  twp_ode_bind(prev);
  return ok ? 0 : TWB_EODE;
}

/* ------------------------------------------------------------ speculative solve
 *
 * In most steps no inequality of the LCP is active: every contact pushes,
 * every motor stays below its force limit and every tyre sticks. ODE's
 * direct solver factors the rows without bounds in one go but pivots each
 * bounded row in one at a time, which is most of the cost of a step
 * (profile: dLCP pivoting 60 % of the run time). So the step is first
 * solved with the motors' force limits and the tyres' friction limits
 * lifted and the contacts stated as unbounded rows (contact_rows); when
 * that solution keeps within the bounds, it satisfies every condition of
 * the bounded problem (each such row strictly inside its bounds) and is the
 * bounded problem's solution, so it is kept. Otherwise the bodies are put
 * back and the step is solved again with all bounds. A bound that was
 * active stays so for a while (a lifted wheel, a sliding tyre, a cylinder
 * at its relief pressure): that motor or tyre keeps its bounds in the next
 * SPEC_HOLD speculative solves while the others are still lifted. The
 * physics is unchanged; results agree to round-off. Motors at a stop keep
 * their limit (ODE applies a powered joint's limit force explicitly there).
 * The iterative solver (quickstep) gains nothing from it and always solves
 * with the bounds. */

#define N_MOTORS 5 /* articulation, four legs (the drive is in the contacts) */
/* A failed try costs about one step; holding the constraint that failed it
 * for SPEC_HOLD steps keeps that overhead near 1/SPEC_HOLD (1.6 %) while
 * the constraint stays active. */
#define SPEC_HOLD 64

typedef struct body_state {
  dReal pos[3], q[4], lv[3], av[3], f[3], t[3];
} body_state;

static void copy_n(const dReal *src, dReal *dst, int n)
{
  for (int i = 0; i < n; i++)
    dst[i] = src[i];
}

static void save_bodies(const twp_vehicle *v, body_state st[MAX_BODIES])
{
  dBodyID b[MAX_BODIES];
  int n = body_list(v, b);
  for (int i = 0; i < n; i++) {
    copy_n(dBodyGetPosition(b[i]), st[i].pos, 3);
    copy_n(dBodyGetQuaternion(b[i]), st[i].q, 4);
    copy_n(dBodyGetLinearVel(b[i]), st[i].lv, 3);
    copy_n(dBodyGetAngularVel(b[i]), st[i].av, 3);
    copy_n(dBodyGetForce(b[i]), st[i].f, 3);
    copy_n(dBodyGetTorque(b[i]), st[i].t, 3);
  }
}

static void restore_bodies(twp_vehicle *v, const body_state st[MAX_BODIES])
{
  dBodyID b[MAX_BODIES];
  int n = body_list(v, b);
  for (int i = 0; i < n; i++) {
    dBodySetPosition(b[i], st[i].pos[0], st[i].pos[1], st[i].pos[2]);
    dBodySetQuaternion(b[i], st[i].q);
    dBodySetLinearVel(b[i], st[i].lv[0], st[i].lv[1], st[i].lv[2]);
    dBodySetAngularVel(b[i], st[i].av[0], st[i].av[1], st[i].av[2]);
    dBodySetForce(b[i], st[i].f[0], st[i].f[1], st[i].f[2]);
    dBodySetTorque(b[i], st[i].t[0], st[i].t[1], st[i].t[2]);
  }
}

static dJointID motor_hinge(const twp_vehicle *v, int i)
{
  return i == 0 ? v->artic : v->leg_j[i - 1];
}

static const dJointFeedback *motor_feedback(const twp_vehicle *v, int i)
{
  return i == 0 ? &v->fb_artic : &v->fb_leg[i - 1];
}

/* Lifts the force limit of every powered motor that is off its stops and
 * not held, and marks the tyres not held for unbounded rows. The hinge
 * angles are this step's (apply_actuators runs before every physics_step). */
static void relax(twp_vehicle *v)
{
  for (int k = 0; k < 4; k++)
    v->tyre_relaxed[k] = v->hold[N_MOTORS + k] == 0;
  for (int i = 0; i < N_MOTORS; i++) {
    dJointID j = motor_hinge(v, i);
    double a = v->motor_q[i];
    v->motor_fmax[i] = dJointGetHingeParam(j, dParamFMax);
    v->relaxed[i] = v->hold[i] == 0 && v->motor_fmax[i] > 0.0 && a > dJointGetHingeParam(j, dParamLoStop) &&
                    a < dJointGetHingeParam(j, dParamHiStop);
    if (v->relaxed[i])
      dJointSetHingeParam(j, dParamFMax, dInfinity);
  }
}

static void restore_motors(twp_vehicle *v)
{
  memset(v->tyre_relaxed, 0, sizeof v->tyre_relaxed);
  for (int i = 0; i < N_MOTORS; i++)
    if (v->relaxed[i]) {
      dJointSetHingeParam(motor_hinge(v, i), dParamFMax, v->motor_fmax[i]);
      v->relaxed[i] = 0;
    }
}

static double hinge_torque(dJointID j, const dJointFeedback *fb);

/* Did the speculative solve keep lifted motor i within its limit? (Off
 * its stops a hinge's torque about its axis is its motor's alone.) */
static int motor_within(const twp_vehicle *v, int i)
{
  return !v->relaxed[i] || fabs(hinge_torque(motor_hinge(v, i), motor_feedback(v, i))) <= v->motor_fmax[i];
}

/* Did relaxed tyre k push and stick: each normal force at least 0 and each
 * friction row's force within the bound the bounded solve gives it
 * (drive_surface), in the directions t1 and t2 = n x t1 ODE uses? */
static int tyre_within(const twp_vehicle *v, int k)
{
  double mu = tyre_mu(v);
  if (!v->tyre_relaxed[k])
    return 1;
  for (int i = 0; i < v->n_contacts[k]; i++) {
    const tyre_contact *tc = &v->tc[k][i];
    double f[3], n[3], t2[3], fn;
    copy3(v->fb_contact[k][i].f1, f);
    copy3(v->contact_geom[k][i].normal, n);
    fn = dot3(f, n);
    cross3(n, tc->t1, t2);
    if (!(fn >= 0.0) || !(fabs(dot3(f, tc->t1)) <= (tc->lim1 > 0.0 ? tc->lim1 : mu * fn)) ||
        (tc->two && !(fabs(dot3(f, t2)) <= mu * fn)))
      return 0;
  }
  return 1;
}

/* Is the speculative solution the bounded problem's? Every motor and tyre
 * that broke a bound is held (SPEC_HOLD). */
static int speculation_holds(twp_vehicle *v)
{
  int ok = 1;
  for (int i = 0; i < N_MOTORS + 4; i++)
    if (!(i < N_MOTORS ? motor_within(v, i) : tyre_within(v, i - N_MOTORS))) {
      v->hold[i] = SPEC_HOLD;
      ok = 0;
    }
  return ok;
}

/* One step less for every held motor and tyre. */
static void count_down_holds(twp_vehicle *v)
{
  for (int i = 0; i < N_MOTORS + 4; i++)
    if (v->hold[i] > 0)
      v->hold[i]--;
}

/* After a speculative solve: keeps it if it is the bounded problem's
 * solution, else puts the bodies back (saved) and solves the step again
 * with all bounds. Returns 0 or TWB_EODE. */
static int keep_or_redo(twp_vehicle *v, double h, const body_state saved[MAX_BODIES])
{
  int rc;
  gather_rows(v);
  if (speculation_holds(v)) {
    v->solver.kept++;
    return 0;
  }
  v->solver.failed++;
  clear_contacts(v);
  restore_bodies(v, saved);
  restore_motors(v);
  if ((rc = make_contacts(v, h)) != 0)
    return rc;
  return ode_step(v, h);
}

/* Contacts and one ODE step (speculative first solve, see above). Returns 0
 * or TWB_EODE. */
static int physics_step(twp_vehicle *v, double h)
{
  body_state saved[MAX_BODIES];
  int rc, spec = !v->s->quickstep && v->s->speculative;
  count_down_holds(v);
  find_contacts(v);
  if (spec) {
    save_bodies(v, saved);
    relax(v);
  }
  if ((rc = make_contacts(v, h)) != 0 || (rc = ode_step(v, h)) != 0)
    goto fail;
  if (spec && (rc = keep_or_redo(v, h, saved)) != 0)
    goto fail;
  restore_motors(v);
  read_contacts(v);
  return 0;
fail:
  restore_motors(v);
  clear_contacts(v);
  return rc;
}

int twp_vehicle_step(twp_vehicle *v)
{
  double h = v->s->step, t = twp_vehicle_time(v), vO[3], pO[3], tilt;
  int rc;
  v->phi = twp_ground_tilt(&v->s->ground, t);
  v->phi_dot = twp_ground_tilt_rate(&v->s->ground, t);
  twp_ground_gravity(v->c->gravity, v->phi, v->gvec);
  dWorldSetGravity(v->world, v->gvec[0], v->gvec[1], v->gvec[2]);
  run_schedule(v, t);
  apply_actuators(v, t, h);
  if ((rc = physics_step(v, h)) != 0)
    return rc;
  v->n++;
  point_O(v, pO, vO);
  for (int i = 0; i < 3; i++) {
    v->aO[i] = (vO[i] - v->vO_prev[i]) / h;
    v->vO_prev[i] = vO[i];
  }
  if (!isfinite(pO[0] + pO[1] + pO[2] + v->aO[0] + v->aO[1] + v->aO[2]))
    return TWB_EODE;
  tilt = tilt_of(v, NULL);
  return fabs(tilt) > v->s->tipover_angle ? TWP_STEP_TIPPED : 0;
}

void twp_vehicle_solver_stats(const twp_vehicle *v, twp_solver_stats *out)
{
  *out = v->solver;
}

double twp_vehicle_time(const twp_vehicle *v)
{
  return (double)v->n * v->s->step;
}

double twp_vehicle_table_tilt(const twp_vehicle *v)
{
  return v->phi;
}

/* ------------------------------------------------------------ faults on the plant */

int twp_vehicle_leg_stall(twp_vehicle *v, int leg, int on)
{
  if (leg < 0 || leg > 3)
    return TWB_EINVAL;
  v->stalled[leg] = on != 0;
  return 0;
}

int twp_vehicle_leg_force(twp_vehicle *v, int leg, double factor)
{
  if (leg < 0 || leg > 3 || !(factor >= 0.0 && factor <= 1.0))
    return TWB_EINVAL;
  v->leg_factor[leg] = factor;
  return 0;
}

int twp_vehicle_tyre_factor(twp_vehicle *v, int wheel, double factor)
{
  if (wheel < 0 || wheel > 3 || !(factor > 0.0 && factor <= 1.0))
    return TWB_EINVAL;
  v->tyre_factor[wheel] = factor;
  return 0;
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
  for (int i = 0; i < 3; i++)
    rel[i] = pos[i] - v->com_front_O[i];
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

/* ------------------------------------------------------------ sensors and truth */

void twp_vehicle_com(const twp_vehicle *v, double *mass, double com[3])
{
  dBodyID all[MAX_BODIES];
  double m = 0.0, s[3] = {0, 0, 0};
  int nb = body_list(v, all);
  for (int i = 0; i < nb; i++) {
    dMass bm;
    const dReal *p;
    dBodyGetMass(all[i], &bm);
    p = dBodyGetPosition(all[i]);
    m += bm.mass;
    for (int k = 0; k < 3; k++)
      s[k] += bm.mass * p[k];
  }
  for (int k = 0; k < 3; k++)
    com[k] = s[k] / m;
  if (mass != NULL)
    *mass = m;
}

void twp_vehicle_com_O(const twp_vehicle *v, double com_O[3])
{
  double com[3], pO[3], d[3];
  dVector3 r;
  twp_vehicle_com(v, NULL, com);
  point_O(v, pO, NULL);
  for (int i = 0; i < 3; i++)
    d[i] = com[i] - pO[i];
  dBodyVectorFromWorld(v->front, d[0], d[1], d[2], r);
  copy3(r, com_O);
}

void twp_vehicle_wheel_centres_O(const twp_vehicle *v, double centre_O[4][3])
{
  double pO[3];
  point_O(v, pO, NULL);
  for (int k = 0; k < 4; k++) {
    dVector3 r;
    const dReal *p = dGeomGetPosition(v->tyre[k]); /* the axle centre */
    dBodyVectorFromWorld(v->front, p[0] - pO[0], p[1] - pO[1], p[2] - pO[2], r);
    copy3(r, centre_O[k]);
  }
}

const twm_chassis *twp_vehicle_chassis(const twp_vehicle *v)
{
  return v->c;
}

void twp_vehicle_joints(const twp_vehicle *v, twm_joints *j)
{
  memset(j, 0, sizeof *j);
  j->gamma = artic_angle(v);
  j->gamma_dot = dJointGetHingeAngleRate(v->artic);
  for (int k = 0; k < 4; k++) {
    j->theta[k] = leg_angle(v, k);
    j->theta_dot[k] = dJointGetHingeAngleRate(v->leg_j[k]);
  }
}

/* Torque (N m) that joint j's feedback puts on its body1 about the hinge axis. */
static double hinge_torque(dJointID j, const dJointFeedback *fb)
{
  dVector3 anchor, axis;
  const dReal *p = dBodyGetPosition(dJointGetBody(j, 0));
  double r[3], f[3], t[3], rxf[3], ax[3];
  dJointGetHingeAnchor(j, anchor);
  dJointGetHingeAxis(j, axis);
  for (int i = 0; i < 3; i++) {
    r[i] = p[i] - anchor[i];
    f[i] = fb->f1[i];
    t[i] = fb->t1[i];
    ax[i] = axis[i];
  }
  cross3(r, f, rxf);
  for (int i = 0; i < 3; i++)
    t[i] += rxf[i];
  return dot3(ax, t);
}

/* Roll of the front frame relative to the ground plane (rad) and its rate. */
static double tilt_of(const twp_vehicle *v, double *rate)
{
  const dReal *Rm = dBodyGetRotation(v->front), *w = dBodyGetAngularVel(v->front);
  double n[3], y[3] = {Rm[1], Rm[5], Rm[9]}, z[3] = {Rm[2], Rm[6], Rm[10]}, om[3], wy[3], wz[3];
  double a, b;
  twp_ground_plane_normal(v->g, n);
  a = dot3(y, n);
  b = dot3(z, n);
  if (rate != NULL) {
    copy3(w, om);
    cross3(om, y, wy);
    cross3(om, z, wz);
    *rate = (dot3(wy, n) * b - a * dot3(wz, n)) / (a * a + b * b);
  }
  return atan2(a, b);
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
  double vO[3], sf[3], phi_dot = v->phi_dot;
  dVector3 r;
  imu_attitude(v->phi, q, st->att_q);
  /* the gyro senses the body's rate relative to the table plus the table's own */
  dBodyVectorFromWorld(v->front, w[0] + phi_dot, w[1], w[2], r);
  copy3(r, st->gyro);
  point_O(v, NULL, vO);
  dBodyVectorFromWorld(v->front, vO[0], vO[1], vO[2], r);
  copy3(r, st->vel);
  for (int i = 0; i < 3; i++)
    sf[i] = v->aO[i] - v->gvec[i];
  dBodyVectorFromWorld(v->front, sf[0], sf[1], sf[2], r);
  copy3(r, st->accel);
  st->artic_angle = artic_angle(v);
  st->artic_rate = dJointGetHingeAngleRate(v->artic);
  st->steer_torque = hinge_torque(v->artic, &v->fb_artic);
  for (int k = 0; k < 4; k++) {
    st->leg_angle[k] = leg_angle(v, k);
    st->leg_rate[k] = dJointGetHingeAngleRate(v->leg_j[k]);
    st->leg_length[k] = v->c->L1;
    st->wheel_speed[k] = v->spin_rate[k];
    st->drive_torque[k] = v->drive_t[k];
    st->leg_cyl_force[k] = hinge_torque(v->leg_j[k], &v->fb_leg[k]) / v->c->leg_cyl_lever;
  }
  st->status = 0;
}

/* p' = R_x(phi) p: into the frame where the tilted gravity points down. */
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
  const dReal *w = dBodyGetAngularVel(v->front), *u = dBodyGetLinearVel(v->front);
  double wg[3] = {w[0], w[1], w[2]}, ug[3] = {u[0], u[1], u[2]};
  int e;
  if (twm_support_build(p, NULL, 4, cg, &foot) != 0)
    return;
  in.mass = mass;
  in.gravity = v->c->gravity;
  rot_x(v->phi, wg, in.omega); /* the front frame's motion, for the tilting energy */
  rot_x(v->phi, ug, in.vel);
  if (twm_margins_compute(&foot, &in, &mg) != 0)
    return;
  e = twm_margins_tip_axis(&foot, &mg, in_contact, NULL);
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
  tr->static_margin = NAN;
  for (int i = 0; i < 3; i++)
    tr->axis_point[i] = tr->axis_dir[i] = NAN;
  if (twm_support_build((const double(*)[3])p, in_contact, 4, cg, &sup) != 0) {
    for (int k = 0; k < 4; k++)
      if (in_contact[k])
        tr->polygon[n++] = (uint8_t)k;
    tr->polygon_n = (uint8_t)n;
    truth_axis(v, (const double(*)[3])p, in_contact, cg, mass, tr);
    return;
  }
  tr->polygon_n = (uint8_t)sup.n;
  for (int i = 0; i < sup.n; i++)
    tr->polygon[i] = (uint8_t)sup.index[i];
  in.mass = mass;
  in.gravity = v->c->gravity;
  if (twm_margins_compute(&sup, &in, &mg) == 0)
    tr->static_margin = mg.static_margin;
  truth_axis(v, (const double(*)[3])p, in_contact, cg, mass, tr);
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
    if (v->touching[k]) {
      memcpy(tr->contact[k], v->contact_pos[k], sizeof tr->contact[k]);
    } else {
      const dReal *c = dGeomGetPosition(v->tyre[k]);
      for (int i = 0; i < 3; i++)
        tr->contact[k][i] = c[i] - v->c->r * n[i];
    }
  }
  memcpy(tr->com, com, sizeof tr->com);
  tr->tilt_angle = tilt_of(v, &tr->tilt_rate);
  truth_support(v, in_contact, com, mass, tr);
  /* The contract's G has gravity along -z: on the tilt table (gravity tilted
   * by phi about x) that is the simulation's frame turned by phi. */
  for (int k = 0; k < 4; k++) {
    double w[3] = {tr->contact[k][0], tr->contact[k][1], tr->contact[k][2]};
    rot_x(v->phi, w, tr->contact[k]);
  }
  rot_x(v->phi, com, tr->com);
}

void twp_vehicle_sense(const twp_vehicle *v, tiltwin_ChassisState *st, tiltwin_PlantTruth *tr)
{
  if (st != NULL)
    sense_state(v, st);
  if (tr != NULL)
    sense_truth(v, tr);
}
