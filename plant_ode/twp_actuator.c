/* twp_actuator: the vehicle's actuator control: the scenario's schedule and
 * outside commands driving the hydraulic servos of the articulation and the
 * legs (hinge motors), the wheel drive modes, and the cylinder faults. */
#include "twp_vehicle_internal.h"

/* Position loop gain of the hydraulic servos (leg cylinders, steering) in
 * HOLD and POSITION modes, 1/s: a 0.1 s time constant, typical of a
 * proportional-valve cylinder servo, well below the tyre-mass bounce
 * frequency (about 20 rad/s) so holding does not excite it. */
#define SERVO_GAIN 10.0

double twp__leg_angle(const twp_vehicle *v, int k)
{
  return v->theta0[k] + dJointGetHingeAngle(v->leg_j[k]);
}

double twp__artic_angle(const twp_vehicle *v)
{
  return v->gamma0 + dJointGetHingeAngle(v->artic);
}

void twp__init_controls(twp_vehicle *v, const twm_joints *j0, double speed)
{
  for (int k = 0; k < 4; k++) {
    v->leg_ctl[k] = (twp__joint_ctl){TWP_MODE_HOLD, j0->theta[k], INFINITY, 0.0, 0};
    v->drive[k] = (twp__wheel_drive){TWP_MODE_SPEED, speed, INFINITY, 0};
    v->leg_factor[k] = 1.0;
    v->tyre_factor[k] = 1.0;
  }
  v->steer_ctl = (twp__joint_ctl){TWP_MODE_HOLD, j0->gamma, INFINITY, 0.0, 0};
}

/* Joint action mode with value until t_end (s) from angle q (rad) and rate
 * qd (rad/s); HOLD holds q. */
static void start_joint(twp__joint_ctl *ctl, int mode, double value, double t_end, double q, double qd)
{
  ctl->mode = mode;
  ctl->value = mode == TWP_MODE_HOLD ? q : value;
  ctl->t_end = t_end;
  ctl->rate_cmd = qd;
}

static void start_action(twp_vehicle *v, const twp_action *a, double t)
{
  double t_end = t + a->duration;
  if (a->target == TWP_ACT_STEER && !v->steer_ctl.commanded) {
    start_joint(&v->steer_ctl, a->mode, a->value, t_end, twp__artic_angle(v), dJointGetHingeAngleRate(v->artic));
    return;
  }
  for (int k = 0; k < 4; k++) {
    if (!(a->mask & (1u << k)))
      continue;
    if (a->target == TWP_ACT_LEG && !v->leg_ctl[k].commanded)
      start_joint(&v->leg_ctl[k], a->mode, a->value, t_end, twp__leg_angle(v, k),
                  dJointGetHingeAngleRate(v->leg_j[k]));
    else if (a->target == TWP_ACT_DRIVE && !v->drive[k].commanded)
      v->drive[k] = (twp__wheel_drive){a->mode, a->value, t_end, 0};
  }
}

void twp__run_schedule(twp_vehicle *v, double t)
{
  for (int i = 0; i < v->s->n_actions; i++) {
    if (v->started[i] || v->s->action[i].t > t)
      continue;
    v->started[i] = 1;
    start_action(v, &v->s->action[i], t);
  }
}

/* Motor velocity (rad/s) a joint controller asks for now. */
static double joint_velocity(twp__joint_ctl *ctl, double q, double rate_max, double t, double h)
{
  double vel;
  if (t >= ctl->t_end)
    start_joint(ctl, TWP_MODE_HOLD, 0.0, INFINITY, q, 0.0);
  switch (ctl->mode) {
  case TWP_MODE_RATE:
    vel = ctl->value;
    break;
  case TWP_MODE_ACCEL:
    ctl->rate_cmd = twp__clamp(ctl->rate_cmd + ctl->value * h, rate_max);
    vel = ctl->rate_cmd;
    break;
  default: /* HOLD and POSITION */
    vel = SERVO_GAIN * (ctl->value - q);
    break;
  }
  return twp__clamp(vel, rate_max);
}

/* The drive acts through the tyre contacts (twp_contact.c); here only an
 * action that ended lets the wheel coast. */
static void apply_drive(twp_vehicle *v, int k, double t)
{
  twp__wheel_drive *d = &v->drive[k];
  if (t >= d->t_end)
    *d = (twp__wheel_drive){TWP_MODE_COAST, 0.0, INFINITY, d->commanded};
}

void twp__apply_actuators(twp_vehicle *v, double t, double h)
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

/* An outside command takes joint ctl (at angle q, rad, and rate qd, rad/s)
 * over with a finite target, or, without one, hands a joint it held back to
 * the schedule, holding where it is. */
static void command_joint(twp__joint_ctl *ctl, int mode, double target, double q, double qd)
{
  if (isfinite(target)) {
    start_joint(ctl, mode, target, INFINITY, q, qd);
    ctl->commanded = 1;
  } else if (ctl->commanded) {
    start_joint(ctl, TWP_MODE_HOLD, 0.0, INFINITY, q, 0.0);
    ctl->commanded = 0;
  }
}

void twp_vehicle_command(twp_vehicle *v, const twp_command *cmd)
{
  for (int k = 0; k < 4; k++) {
    command_joint(&v->leg_ctl[k], cmd->leg_mode[k], cmd->leg_target[k], twp__leg_angle(v, k),
                  dJointGetHingeAngleRate(v->leg_j[k]));
    if (isfinite(cmd->drive_torque[k]))
      v->drive[k] = (twp__wheel_drive){TWP_MODE_TORQUE, cmd->drive_torque[k], INFINITY, 1};
    else
      v->drive[k].commanded = 0;
  }
  command_joint(&v->steer_ctl, cmd->steer_mode, cmd->steer_target, twp__artic_angle(v),
                dJointGetHingeAngleRate(v->artic));
}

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
