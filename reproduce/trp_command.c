/* trp_command: the scenario's prescribed accelerations at one vehicle time,
 * as the command the twin engine receives and as the side model's inputs. */
#include <string.h>

#include "trp_internal.h"

void trp__command_at(const twp_scenario *sc, double t, uint32_t id, tiltwin_ActuatorCommand *cmd,
                     trp_model_result *m)
{
  memset(cmd, 0, sizeof *cmd);
  cmd->vehicle_id = id;
  for (int k = 0; k < 4; k++)
    cmd->leg_mode[k] = tiltwin_ACT_HOLD;
  cmd->steer_mode = tiltwin_ACT_HOLD;
  for (int i = 0; i < sc->n_actions; i++) {
    const twp_action *a = &sc->action[i];
    if (a->mode != TWP_MODE_ACCEL || t < a->t || t >= a->t + a->duration)
      continue;
    if (a->target == TWP_ACT_STEER) {
      cmd->steer_mode = tiltwin_ACT_ACCEL;
      cmd->steer_target = a->value;
    }
    for (int k = 0; k < 4 && a->target == TWP_ACT_LEG; k++)
      if (a->mask & (1u << k)) {
        cmd->leg_mode[k] = tiltwin_ACT_ACCEL;
        cmd->leg_target[k] = a->value;
      }
  }
  for (int k = 0; k < 4; k++)
    m->leg_acc[k] = cmd->leg_mode[k] == tiltwin_ACT_ACCEL ? cmd->leg_target[k] : 0.0;
  m->steer_acc = cmd->steer_mode == tiltwin_ACT_ACCEL ? cmd->steer_target : 0.0;
}
