/* mon_alertdump: a late-joining Alert reader for the monitor's DDS test:
 * reads tiltwin/Alert (transient-local, keep-all) for a while and prints
 * every sample as a JSON line, the format of the alert log. */
#include <getopt.h>
#include <stdio.h>

#include <dds/dds.h>

#include "tiltwin.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"
#include "twmon_alert.h"

static int drain(dds_entity_t rd)
{
  tiltwin_Alert a;
  void *buf[1] = {&a};
  dds_sample_info_t si;
  char line[2048];
  int n = 0;
  while (dds_take(rd, buf, &si, 1, 1) == 1) {
    if (!si.valid_data)
      continue;
    if (twmon_alert_to_json(&a, line, sizeof line) >= 0)
      printf("%s\n", line);
    n++;
  }
  return n;
}

#define PROG "mon_alertdump"

static void usage(FILE *f)
{
  fprintf(f, "usage: mon_alertdump [--duration S] %s\n"
             "Reads tiltwin/Alert for S s (default 2) and prints every sample as a JSON line.\n",
          tw_dds_usage());
}

typedef struct dump_opts {
  tw_dds_opts *dds;
  double *duration; /* s */
} dump_opts;

/* twb_cli_option_fn: --duration or a DDS option. */
static int apply_option(void *user, int c)
{
  dump_opts *o = user;
  if (c == 'd')
    return twb_cli_number(PROG, "--duration", optarg, 0.0, 3600.0, o->duration);
  return tw_dds_cli_option(PROG, o->dds, c, optarg);
}

/* The command line into o and *duration. Returns 0 to run, 1 after --help
 * or --version, TWB_CLI_BAD on a bad argument (reported). */
static int parse_args(tw_dds_opts *o, double *duration, int argc, char **argv)
{
  static const struct option long_options[] = {
    {"duration", required_argument, NULL, 'd'}, TWB_CLI_LONG_OPTIONS, TW_DDS_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  dump_opts d = {o, duration};
  return twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, &d, NULL);
}

int main(int argc, char **argv)
{
  tw_dds_opts o;
  char err[256];
  double duration = 2.0;
  int rc;
  tw_dds_opts_default(&o);
  if ((rc = parse_args(&o, &duration, argc, argv)) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  dds_entity_t pp = tw_dds_participant_create(&o, err, sizeof err);
  if (pp < 0) {
    fprintf(stderr, "mon_alertdump: %s\n", err);
    return 1;
  }
  dds_entity_t rd = tw_endpoint_create(pp, TW_TOPIC_ALERT, TW_ROLE_READER, 0, NULL);
  if (rd < 0) {
    fprintf(stderr, "mon_alertdump: reader: %s\n", dds_strretcode(rd));
    tw_dds_participant_delete(pp);
    return 1;
  }
  int n = 0;
  dds_time_t end = dds_time() + (dds_duration_t)(duration * 1e9);
  while (dds_time() < end) {
    dds_sleepfor(DDS_MSECS(50));
    n += drain(rd);
  }
  fprintf(stderr, "mon_alertdump: %d alert samples\n", n);
  tw_dds_participant_delete(pp);
  return 0;
}
