/* twtp_echo: "echo": prints the samples of one topic as they arrive,
 * every field, readable or one JSON object per line. */
#include <inttypes.h>
#include <stdlib.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twtp.h"

#define CMD TWTP_PROG " echo"
#define TAKE_BATCH 64

typedef struct echo_opts {
  tw_dds_opts dds;
  long long vehicle; /* -1: every vehicle */
  long long count;   /* samples to print, 0: until signalled */
  bool json;
} echo_opts;

static int echo_option(void *user, int c)
{
  echo_opts *o = user;
  switch (c) {
  case 'v': return twb_cli_whole(CMD, "--vehicle", optarg, 0, UINT32_MAX, &o->vehicle);
  case 'n': return twb_cli_whole(CMD, "--count", optarg, 1, INT64_MAX, &o->count);
  case 'j': o->json = true; return 0;
  default: return tw_dds_cli_option(CMD, &o->dds, c, optarg);
  }
}

/* Prints what rd holds (of the chosen vehicle); the number printed, or a
 * negative DDS code. Stops after left samples (left <= 0: no limit). */
static long long print_taken(dds_entity_t rd, tw_topic_id id, const echo_opts *o, long long left)
{
  void *samples[TAKE_BATCH] = {NULL};
  dds_sample_info_t si[TAKE_BATCH];
  long long printed = 0;
  int32_t n = dds_take(rd, samples, si, TAKE_BATCH, TAKE_BATCH);
  if (n < 0)
    return n;
  for (int32_t i = 0; i < n; i++) {
    if (!si[i].valid_data || (o->vehicle >= 0 && twtp_sample_vehicle(samples[i]) != (uint32_t)o->vehicle))
      continue;
    if (left > 0 && printed >= left)
      break;
    twtp_print_sample(stdout, id, samples[i], o->json);
    printed++;
  }
  fflush(stdout);
  (void)dds_return_loan(rd, samples, n);
  return printed;
}

static int echo(const echo_opts *o, tw_topic_id id)
{
  dds_entity_t pp, rd, ws;
  long long printed = 0;
  int rc;
  if ((rc = twtp_subscribe(CMD, &o->dds, id, &pp, &rd, &ws)) != 0)
    return rc;
  rc = 1;
  while (!twtp_stopping() && (o->count == 0 || printed < o->count)) {
    long long n;
    if (dds_waitset_wait(ws, NULL, 0, DDS_MSECS(100)) < 0 ||
        (n = print_taken(rd, id, o, o->count > 0 ? o->count - printed : 0)) < 0) {
      fprintf(stderr, CMD ": reading %s failed\n", tw_topic_name(id));
      goto delete_pp;
    }
    printed += n;
  }
  rc = 0;
delete_pp:
  tw_dds_participant_delete(pp);
  return rc;
}

int twtp_cmd_echo(int argc, char **argv)
{
  static const struct option opts[] = {{"vehicle", required_argument, NULL, 'v'},
                                       {"count", required_argument, NULL, 'n'},
                                       {"json", no_argument, NULL, 'j'},
                                       TW_DDS_LONG_OPTIONS, TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  echo_opts o = {.vehicle = -1};
  tw_topic_id id;
  int first, rc;
  tw_dds_opts_default(&o.dds);
  if ((rc = twb_cli_parse(CMD, argc, argv, opts, twtp_usage, echo_option, &o, &first)) != 0)
    return rc == 1 ? 0 : rc;
  if (argc - first != 1) {
    fprintf(stderr, CMD ": needs exactly one TOPIC (see --help)\n");
    return TWB_CLI_BAD;
  }
  return twtp_topic_arg(argv[first], &id) == 0 ? echo(&o, id) : TWB_CLI_BAD;
}
