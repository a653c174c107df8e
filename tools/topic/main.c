/* tiltwin-topic: see, record and replay what is on the tiltwin wire, as
 * ros2 topic and ros2 bag do (docs/topic.md): list, echo, hz, record, play,
 * info, export. This file: the sub-command table, usage, signals, clocks. */
#include <signal.h>
#include <string.h>
#include <time.h>

#include "twb_cli.h"
#include "twtp.h"

static volatile sig_atomic_t stop_flag;
static dds_entity_t stop_guard; /* the guard condition the handler triggers; 0: none */

static void on_signal(int sig)
{
  (void)sig;
  stop_flag = 1;
  if (stop_guard > 0)
    (void)dds_set_guardcondition(stop_guard, true);
}

bool twtp_stopping(void)
{
  return stop_flag != 0;
}

dds_entity_t twtp_stop_guard(dds_entity_t participant)
{
  dds_entity_t g = dds_create_guardcondition(participant);
  if (g > 0) {
    stop_guard = g;
    if (stop_flag)
      (void)dds_set_guardcondition(g, true);
  }
  return g;
}

static int64_t clock_ns(clockid_t id)
{
  struct timespec ts;
  clock_gettime(id, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

int64_t twtp_wall_ns(void)
{
  return clock_ns(CLOCK_REALTIME);
}

int64_t twtp_mono_ns(void)
{
  return clock_ns(CLOCK_MONOTONIC);
}

dds_entity_t twtp_participant(const char *cmd, const tw_dds_opts *opts)
{
  char err[512];
  dds_entity_t pp = tw_dds_participant_create(opts, err, sizeof err);
  if (pp < 0)
    fprintf(stderr, "%s: %s\n", cmd, err);
  return pp;
}

int twtp_subscribe(const char *cmd, const tw_dds_opts *opts, tw_topic_id id, dds_entity_t *pp, dds_entity_t *rd,
                   dds_entity_t *ws)
{
  dds_entity_t guard;
  if ((*pp = twtp_participant(cmd, opts)) < 0)
    return *pp == DDS_RETCODE_BAD_PARAMETER ? TWB_CLI_BAD : 1;
  if ((*rd = twtp_reader_create(*pp, id)) < 0 || dds_set_status_mask(*rd, DDS_DATA_AVAILABLE_STATUS) < 0 ||
      (*ws = dds_create_waitset(*pp)) < 0 || dds_waitset_attach(*ws, *rd, 0) < 0 ||
      (guard = twtp_stop_guard(*pp)) < 0 || dds_waitset_attach(*ws, guard, 1) < 0) {
    fprintf(stderr, "%s: cannot subscribe to %s\n", cmd, tw_topic_name(id));
    tw_dds_participant_delete(*pp);
    return 1;
  }
  return 0;
}

void twtp_usage(FILE *f)
{
  fprintf(f,
          "usage: tiltwin-topic list [--wait S] [DDS options]\n"
          "       tiltwin-topic echo TOPIC [--vehicle N] [--count N] [--json] [DDS options]\n"
          "       tiltwin-topic hz TOPIC [--vehicle N] [--window N] [--duration S] [DDS options]\n"
          "       tiltwin-topic record --out FILE [TOPIC...] [--duration S] [DDS options]\n"
          "       tiltwin-topic play FILE [--rate X] [--loop] [--topics TOPIC,...] [--readers N]\n"
          "                          [--wait-match S] [--clock arrival|data] [DDS options]\n"
          "       tiltwin-topic info FILE\n"
          "       tiltwin-topic export FILE --jsonl | --csv [--topics TOPIC,...]\n"
          "TOPIC: as on the wire (tiltwin/ChassisState) or by its type (ChassisState); the topics are\n"
          "ChassisState, PlantTruth, ActuatorCommand, TwinEstimate and Alert. A recording is an SQLite\n"
          "file (docs/topic.md). SIGINT or SIGTERM ends echo, hz, record and play cleanly.\n"
          "DDS options: %s\n"
          "Exit status: 0 done, 1 a DDS or file failure while running, 2 bad arguments or input.\n",
          tw_dds_usage());
}

int main(int argc, char **argv)
{
  static const char *const cmds[] = {"list", "echo", "hz", "record", "play", "info", "export", NULL};
  static int (*const run[])(int, char **) = {twtp_cmd_list,   twtp_cmd_echo, twtp_cmd_hz,    twtp_cmd_record,
                                             twtp_cmd_play,   twtp_cmd_info, twtp_cmd_export};
  struct sigaction sa;
  int status, cmd = twb_cli_subcommand(TWTP_PROG, argc, argv, cmds, twtp_usage, &status);
  if (cmd < 0)
    return status;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  status = run[cmd](argc - 1, argv + 1);
  stop_guard = 0;
  return status;
}
