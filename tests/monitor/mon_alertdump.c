/* mon_alertdump: a late-joining Alert reader for the monitor's DDS test:
 * reads tiltwin/Alert (transient-local, keep-all) for a while and prints
 * every sample as a JSON line, the format of the alert log. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dds/dds.h>

#include "tiltwin.h"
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

int main(int argc, char **argv)
{
  tw_dds_opts o;
  char err[256];
  double duration = 2.0;
  tw_dds_opts_default(&o);
  for (int i = 1; i < argc; i++) {
    int rc = tw_dds_parse_arg(&o, argc, argv, &i, err, sizeof err);
    if (rc == 0 && strcmp(argv[i], "--duration") == 0 && i + 1 < argc)
      duration = atof(argv[++i]);
    else if (rc <= 0) {
      fprintf(stderr, "mon_alertdump: %s\n", rc < 0 ? err : "usage: mon_alertdump [--domain N] [--duration S]");
      return 2;
    }
  }
  dds_entity_t pp = tw_dds_participant_create(&o, err, sizeof err);
  if (pp < 0) {
    fprintf(stderr, "mon_alertdump: %s\n", err);
    return 1;
  }
  dds_entity_t rd = tw_endpoint_create(pp, TW_TOPIC_ALERT, TW_ROLE_READER, 0, NULL);
  if (rd < 0) {
    fprintf(stderr, "mon_alertdump: reader: %s\n", dds_strretcode(rd));
    dds_delete(pp);
    return 1;
  }
  int n = 0;
  dds_time_t end = dds_time() + (dds_duration_t)(duration * 1e9);
  while (dds_time() < end) {
    dds_sleepfor(DDS_MSECS(50));
    n += drain(rd);
  }
  fprintf(stderr, "mon_alertdump: %d alert samples\n", n);
  dds_delete(pp);
  return 0;
}
