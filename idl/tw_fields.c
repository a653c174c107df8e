/* tw_fields: the member tables of the tiltwin types (see tw_fields.h). */
#include "tw_fields.h"

#include <string.h>

#define FLD(T, m, k) {#m, offsetof(T, m), sizeof(((T *)0)->m), k, 0}
#define ENM(T, m, n) {#m, offsetof(T, m), sizeof(((T *)0)->m), TW_F_ENUM, n}
#define END {NULL, 0, 0, TW_F_U8, 0}

_Static_assert(sizeof(tiltwin_ActuatorMode) == sizeof(int32_t), "enums travel as 32-bit");
_Static_assert(sizeof(tiltwin_AlertKind) == sizeof(int32_t), "enums travel as 32-bit");

#define S_ tiltwin_ChassisState
static const tw_field state_fields[] = {
  FLD(S_, vehicle_id, TW_F_KEY), FLD(S_, seq, TW_F_INDEX), FLD(S_, t_ns, TW_F_I64), FLD(S_, att_q, TW_F_F64),
  FLD(S_, gyro, TW_F_F64), FLD(S_, vel, TW_F_F64), FLD(S_, accel, TW_F_F64), FLD(S_, artic_angle, TW_F_F64),
  FLD(S_, artic_rate, TW_F_F64), FLD(S_, leg_angle, TW_F_F64), FLD(S_, leg_rate, TW_F_F64),
  FLD(S_, leg_length, TW_F_F64), FLD(S_, wheel_speed, TW_F_F64), FLD(S_, leg_cyl_force, TW_F_F64),
  FLD(S_, steer_torque, TW_F_F64), FLD(S_, status, TW_F_U32), FLD(S_, drive_torque, TW_F_F64), END};
#undef S_

#define P_ tiltwin_PlantTruth
static const tw_field truth_fields[] = {
  FLD(P_, vehicle_id, TW_F_KEY), FLD(P_, seq, TW_F_INDEX), FLD(P_, t_ns, TW_F_I64), FLD(P_, contact, TW_F_F64),
  FLD(P_, normal_force, TW_F_F64), FLD(P_, in_contact, TW_F_BOOL), FLD(P_, polygon_n, TW_F_U8),
  FLD(P_, polygon, TW_F_U8), FLD(P_, axis_point, TW_F_F64), FLD(P_, axis_dir, TW_F_F64), FLD(P_, com, TW_F_F64),
  FLD(P_, tilt_angle, TW_F_F64), FLD(P_, tilt_rate, TW_F_F64), FLD(P_, static_margin, TW_F_F64),
  FLD(P_, dyn_energy_margin, TW_F_F64),
  FLD(P_, active_faults, TW_F_U32), FLD(P_, axis_wheels, TW_F_U8), END};
#undef P_

#define C_ tiltwin_ActuatorCommand
static const tw_field command_fields[] = {
  FLD(C_, vehicle_id, TW_F_KEY), FLD(C_, seq, TW_F_INDEX), FLD(C_, t_ns, TW_F_I64), ENM(C_, leg_mode, 4),
  FLD(C_, leg_target, TW_F_F64), ENM(C_, steer_mode, 4), FLD(C_, steer_target, TW_F_F64),
  FLD(C_, drive_torque, TW_F_F64), END};
#undef C_

#define E_ tiltwin_TwinEstimate
static const tw_field estimate_fields[] = {
  FLD(E_, vehicle_id, TW_F_KEY), FLD(E_, seq, TW_F_INDEX), FLD(E_, state_seq, TW_F_U64), FLD(E_, t_ns, TW_F_I64),
  FLD(E_, contact, TW_F_F64), FLD(E_, in_contact, TW_F_BOOL), FLD(E_, polygon_n, TW_F_U8),
  FLD(E_, polygon, TW_F_U8), FLD(E_, critical_edge, TW_F_U8), FLD(E_, axis_point, TW_F_F64),
  FLD(E_, axis_dir, TW_F_F64), FLD(E_, com, TW_F_F64), FLD(E_, static_margin, TW_F_F64), FLD(E_, esm, TW_F_F64),
  FLD(E_, nesm, TW_F_F64), FLD(E_, fa_angle, TW_F_F64), FLD(E_, fa_measure, TW_F_F64),
  FLD(E_, dyn_energy_margin, TW_F_F64), FLD(E_, ssf, TW_F_F64), FLD(E_, ltr, TW_F_F64),
  FLD(E_, tilt_angle, TW_F_F64), FLD(E_, tilt_rate, TW_F_F64), FLD(E_, horizon, TW_F_F64),
  FLD(E_, peak_tilt, TW_F_F64), FLD(E_, time_to_peak, TW_F_F64), FLD(E_, tips_over, TW_F_BOOL),
  FLD(E_, time_to_tip, TW_F_F64), FLD(E_, trajectory, TW_F_TRAJ), FLD(E_, compute_ns, TW_F_I64),
  FLD(E_, axis_wheels, TW_F_U8), FLD(E_, traj_t, TW_F_SEQF32), FLD(E_, traj_angle, TW_F_SEQF32),
  FLD(E_, traj_rate, TW_F_SEQF32), END};
#undef E_

#define T_ tiltwin_TiltPoint
static const tw_field point_fields[] = {FLD(T_, t, TW_F_F32), FLD(T_, angle, TW_F_F32), FLD(T_, rate, TW_F_F32),
                                        END};
#undef T_

#define A_ tiltwin_Alert
static const tw_field alert_fields[] = {
  FLD(A_, vehicle_id, TW_F_KEY), FLD(A_, alert_id, TW_F_INDEX), FLD(A_, monitor_id, TW_F_U32),
  ENM(A_, kind, 5), ENM(A_, severity, 3), ENM(A_, state, 2), FLD(A_, raise_t_ns, TW_F_I64),
  FLD(A_, clear_t_ns, TW_F_I64), FLD(A_, value, TW_F_F64), FLD(A_, threshold, TW_F_F64),
  FLD(A_, reason, TW_F_STR), END};
#undef A_

static const tw_field *const tables[TW_TOPIC_COUNT] = {
  [TW_TOPIC_STATE] = state_fields,       [TW_TOPIC_TRUTH] = truth_fields, [TW_TOPIC_COMMAND] = command_fields,
  [TW_TOPIC_ESTIMATE] = estimate_fields, [TW_TOPIC_ALERT] = alert_fields,
};

const tw_field *tw_fields(tw_topic_id id)
{
  return (id >= 0 && id < TW_TOPIC_COUNT) ? tables[id] : NULL;
}

const tw_field *tw_point_fields(void)
{
  return point_fields;
}

size_t tw_fkind_size(tw_fkind kind)
{
  switch (kind) {
  case TW_F_U8: case TW_F_BOOL: case TW_F_STR: return 1;
  case TW_F_U32: case TW_F_KEY: case TW_F_ENUM: case TW_F_F32: return 4;
  default: return 8;
  }
}

const tw_field *tw_field_find(const tw_field *fields, const char *name)
{
  for (const tw_field *f = fields; f != NULL && f->name != NULL; f++)
    if (strcmp(f->name, name) == 0)
      return f;
  return NULL;
}
