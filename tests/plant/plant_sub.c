/* plant_sub: a tiny subscriber for the plant's DDS smoke test. Waits for
 * ChassisState and PlantTruth of one vehicle (states must pass the contract's
 * validator, source timestamps must be the simulated time), then commands
 * leg 0 to a position and waits until the state shows it there.
 * usage: plant_sub [DDS options] VEHICLE_ID TIMEOUT_S; exit 0 on success,
 * 1 otherwise, 2 on a bad argument. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tiltwin.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"
#include "tw_validate.h"

#define LEG_STEP 0.05 /* rad, the commanded change of leg 0 */
#define LEG_TOL 0.005 /* rad */

typedef struct seen {
  int states, truths, bad;
  double leg0_first, leg0_last; /* rad */
  int64_t prev_t;
} seen;

static void take_states(dds_entity_t r, uint32_t id, seen *s)
{
  tiltwin_ChassisState st;
  void *buf[1] = {&st};
  dds_sample_info_t info;
  tw_val_limits lim = tw_val_limits_default();
  while (dds_take(r, buf, &info, 1, 1) > 0) {
    char why[160];
    if (!info.valid_data || st.vehicle_id != id)
      continue;
    if (tw_validate_state(&st, &lim, s->prev_t, why, sizeof why) != TW_VAL_OK || info.source_timestamp != st.t_ns) {
      fprintf(stderr, "plant_sub: bad state: %s (source timestamp %lld, t_ns %lld)\n", why,
              (long long)info.source_timestamp, (long long)st.t_ns);
      s->bad++;
    }
    s->prev_t = st.t_ns;
    if (s->states++ == 0)
      s->leg0_first = st.leg_angle[0];
    s->leg0_last = st.leg_angle[0];
  }
}

static void take_truths(dds_entity_t r, uint32_t id, seen *s)
{
  tiltwin_PlantTruth tr;
  void *buf[1] = {&tr};
  dds_sample_info_t info;
  while (dds_take(r, buf, &info, 1, 1) > 0)
    if (info.valid_data && tr.vehicle_id == id && tr.polygon_n >= 3)
      s->truths++;
}

static int send_command(dds_entity_t w, uint32_t id, double target)
{
  tiltwin_ActuatorCommand c;
  memset(&c, 0, sizeof c);
  c.vehicle_id = id;
  c.seq = 1;
  c.t_ns = 0; /* takes effect at once */
  for (int k = 0; k < 4; k++) {
    c.leg_mode[k] = tiltwin_ACT_POSITION;
    c.leg_target[k] = k == 0 ? target : NAN; /* NaN: leave to the scenario */
    c.drive_torque[k] = NAN;
  }
  c.steer_mode = tiltwin_ACT_HOLD;
  c.steer_target = NAN;
  return dds_write(w, &c) < 0 ? -1 : 0;
}

#define PROG "plant_sub"

static void usage(FILE *f)
{
  fprintf(f, "usage: plant_sub [DDS options] VEHICLE_ID TIMEOUT_S\nDDS options: %s\n", tw_dds_usage());
}

/* twb_cli_option_fn: the DDS options are plant_sub's only ones. */
static int apply_option(void *user, int c)
{
  return tw_dds_cli_option(PROG, user, c, optarg);
}

/* The command line into o, *id and *timeout. Returns 0 to run, 1 after
 * --help or --version, TWB_CLI_BAD on a bad argument (reported). */
static int parse_args(tw_dds_opts *o, uint32_t *id, double *timeout, int argc, char **argv)
{
  static const struct option long_options[] = {
    TWB_CLI_LONG_OPTIONS, TW_DDS_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  long long v;
  int first, rc = twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, o, &first);
  if (rc != 0)
    return rc;
  if (argc - first != 2) {
    fprintf(stderr, PROG ": needs VEHICLE_ID and TIMEOUT_S (see --help)\n");
    return TWB_CLI_BAD;
  }
  if (twb_cli_whole(PROG, "VEHICLE_ID", argv[first], 0, 4294967295LL, &v) != 0 ||
      twb_cli_number(PROG, "TIMEOUT_S", argv[first + 1], 0.0, 3600.0, timeout) != 0)
    return TWB_CLI_BAD;
  *id = (uint32_t)v;
  return 0;
}

int main(int argc, char **argv)
{
  tw_dds_opts o;
  char err[256];
  dds_entity_t p, rs, rt, wc;
  seen s = {0, 0, 0, 0.0, 0.0, INT64_MIN};
  int sent = 0, ok = 0, rc;
  uint32_t id = 0;
  double timeout = 0.0;
  tw_dds_opts_default(&o);
  if ((rc = parse_args(&o, &id, &timeout, argc, argv)) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  if ((p = tw_dds_participant_create(&o, err, sizeof err)) < 0) {
    fprintf(stderr, "plant_sub: %s\n", err);
    return 1;
  }
  rs = tw_endpoint_create(p, TW_TOPIC_STATE, TW_ROLE_READER, 0, NULL);
  rt = tw_endpoint_create(p, TW_TOPIC_TRUTH, TW_ROLE_READER, 0, NULL);
  wc = tw_endpoint_create(p, TW_TOPIC_COMMAND, TW_ROLE_WRITER, 0, NULL);
  if (rs < 0 || rt < 0 || wc < 0) {
    fprintf(stderr, "plant_sub: cannot create endpoints: %s\n", dds_strretcode(rs < 0 ? rs : rt < 0 ? rt : wc));
    tw_dds_participant_delete(p);
    return 1;
  }
  for (double t = 0.0; t < timeout && !ok; t += 0.01) {
    dds_sleepfor(DDS_MSECS(10));
    take_states(rs, id, &s);
    take_truths(rt, id, &s);
    if (!sent && s.states > 0 && s.truths > 0) {
      if (send_command(wc, id, s.leg0_first + LEG_STEP) != 0)
        break;
      sent = 1;
    }
    ok = sent && fabs(s.leg0_last - (s.leg0_first + LEG_STEP)) < LEG_TOL;
  }
  printf("plant_sub: %d states, %d truths, %d bad; leg 0 from %.4f to %.4f rad (commanded %.4f)\n", s.states, s.truths,
         s.bad, s.leg0_first, s.leg0_last, s.leg0_first + LEG_STEP);
  tw_dds_participant_delete(p);
  return ok && s.bad == 0 ? 0 : 1;
}
