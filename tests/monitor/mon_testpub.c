/* mon_testpub: a synthetic plant and twin for the monitor's DDS test. Publishes
 * ChassisState and TwinEstimate at a fixed rate for vehicles 1..N through
 * tw_endpoint_create: one vehicle is predicted to tip for a while, one pauses
 * (no data at all) and sends two garbage states (NaN, time backwards). It
 * also publishes a PlantTruth off the estimate by known amounts (--validate).
 * --topics state,estimate,truth picks what this process plays (plant, twin).
 * Data times are the host's monotonic clock (data_time). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "tiltwin.h"
#include "twb_cli.h"
#include "tw_dds.h"
#include "tw_qos.h"
#include "tw_traj.h"

#define NPTS 21
#define BASE_TILT 0.02 /* rad, a calm roll toward the right edge */
#define TRUTH_YAW 0.05        /* rad, the truth's axis is turned by this about z */
#define HEADING 0.6           /* rad, every vehicle heads this way in the world frame */
#define TRUTH_MARGIN_ERR 0.04 /* m */

static volatile sig_atomic_t stop_flag;

static void on_stop(int sig)
{
  (void)sig;
  stop_flag = 1;
}

typedef struct pub_opts {
  tw_dds_opts dds;
  double duration, rate;                 /* s, Hz */
  unsigned vehicles;                     /* ids 1..vehicles */
  unsigned tip_vehicle, pause_vehicle;   /* 0: none */
  double tip_from, tip_until;            /* s, the twin predicts a tip in this window */
  double pause_from, pause_until;        /* s, the paused vehicle sends nothing here */
  double garbage_at;                     /* s, NaN state then a time-backwards one; < 0: none */
  unsigned topics;                       /* --topics: bit set of PUB_STATE, PUB_EST, PUB_TRUTH */
} pub_opts;

enum { PUB_STATE = 1, PUB_EST = 2, PUB_TRUTH = 4 };

/* "state,estimate,truth" (any subset) into a bit set; 0 on a bad name. */
static unsigned parse_topics(const char *v)
{
  char buf[64];
  unsigned bits = 0;
  snprintf(buf, sizeof buf, "%s", v);
  for (char *save = NULL, *t = strtok_r(buf, ",", &save); t != NULL; t = strtok_r(NULL, ",", &save)) {
    if (strcmp(t, "state") == 0) bits |= PUB_STATE;
    else if (strcmp(t, "estimate") == 0) bits |= PUB_EST;
    else if (strcmp(t, "truth") == 0) bits |= PUB_TRUTH;
    else return 0;
  }
  return bits;
}

#define PROG "mon_testpub"

static void usage(FILE *f)
{
  fprintf(f, "usage: mon_testpub [--duration S] [--rate HZ] [--vehicles N] [--tip-vehicle ID] [--pause-vehicle ID]\n"
             "                   [--tip-from S] [--tip-until S] [--pause-from S] [--pause-until S]\n"
             "                   [--garbage-at S] [--topics state,estimate,truth] %s\n"
             "A vehicle id 0 is none; --garbage-at below 0: no garbage.\n",
          tw_dds_usage());
}

enum { OPT_DURATION = 'd', OPT_RATE = 'r', OPT_VEHICLES = 'n', OPT_TIP_VEHICLE = 't', OPT_PAUSE_VEHICLE = 'p',
       OPT_TIP_FROM = 'a', OPT_TIP_UNTIL = 'b', OPT_PAUSE_FROM = 'c', OPT_PAUSE_UNTIL = 'e', OPT_GARBAGE_AT = 'g',
       OPT_TOPICS = 'T' };

static const struct option long_options[] = {
  {"duration", required_argument, NULL, OPT_DURATION},       {"rate", required_argument, NULL, OPT_RATE},
  {"vehicles", required_argument, NULL, OPT_VEHICLES},       {"tip-vehicle", required_argument, NULL, OPT_TIP_VEHICLE},
  {"pause-vehicle", required_argument, NULL, OPT_PAUSE_VEHICLE},
  {"tip-from", required_argument, NULL, OPT_TIP_FROM},       {"tip-until", required_argument, NULL, OPT_TIP_UNTIL},
  {"pause-from", required_argument, NULL, OPT_PAUSE_FROM},   {"pause-until", required_argument, NULL, OPT_PAUSE_UNTIL},
  {"garbage-at", required_argument, NULL, OPT_GARBAGE_AT},   {"topics", required_argument, NULL, OPT_TOPICS},
  TWB_CLI_LONG_OPTIONS,                                      TW_DDS_LONG_OPTIONS,
  {NULL, 0, NULL, 0}};

/* Times of the script (s): any finite value up to a year either way. */
static int script_time(const char *opt, double *out)
{
  return twb_cli_number(PROG, opt, optarg, -3.2e7, 3.2e7, out);
}

/* A vehicle count or id (0: none) into *out; 0, or -1 (reported). */
static int vehicle(const char *opt, long long lo, unsigned *out)
{
  long long v;
  if (twb_cli_whole(PROG, opt, optarg, lo, 1000000, &v) != 0)
    return -1;
  *out = (unsigned)v;
  return 0;
}

/* Applies the option getopt_long returned as c; 0, or -1 (reported). */
static int apply_option(void *user, int c)
{
  pub_opts *o = user;
  switch (c) {
  case OPT_DURATION: return twb_cli_number(PROG, "--duration", optarg, 0.0, 3.2e7, &o->duration);
  case OPT_RATE: return twb_cli_number(PROG, "--rate", optarg, 1e-3, 1e4, &o->rate);
  case OPT_VEHICLES: return vehicle("--vehicles", 1, &o->vehicles);
  case OPT_TIP_VEHICLE: return vehicle("--tip-vehicle", 0, &o->tip_vehicle);
  case OPT_PAUSE_VEHICLE: return vehicle("--pause-vehicle", 0, &o->pause_vehicle);
  case OPT_TIP_FROM: return script_time("--tip-from", &o->tip_from);
  case OPT_TIP_UNTIL: return script_time("--tip-until", &o->tip_until);
  case OPT_PAUSE_FROM: return script_time("--pause-from", &o->pause_from);
  case OPT_PAUSE_UNTIL: return script_time("--pause-until", &o->pause_until);
  case OPT_GARBAGE_AT: return script_time("--garbage-at", &o->garbage_at);
  case OPT_TOPICS:
    if ((o->topics = parse_topics(optarg)) != 0)
      return 0;
    fprintf(stderr, PROG ": --topics: '%s' is not a list of state, estimate, truth\n", optarg);
    return -1;
  default: return tw_dds_cli_option(PROG, &o->dds, c, optarg);
  }
}

/* Defaults, then argv. Returns 0 to run, 1 after --help or --version,
 * TWB_CLI_BAD on a bad argument (reported). */
static int parse(pub_opts *o, int argc, char **argv)
{
  int rc;
  *o = (pub_opts){.duration = 10, .rate = 100, .vehicles = 2, .tip_vehicle = 1, .pause_vehicle = 2,
                  .tip_from = 1.0, .tip_until = 6.0, .pause_from = 2.0, .pause_until = 3.5, .garbage_at = 0.5,
                  .topics = PUB_STATE | PUB_EST | PUB_TRUTH};
  tw_dds_opts_default(&o->dds);
  if ((rc = twb_cli_parse(PROG, argc, argv, long_options, usage, apply_option, o, NULL)) != 0)
    return rc;
  return 0;
}

static tiltwin_ChassisState make_state(uint32_t vid, uint64_t seq, int64_t t_ns)
{
  tiltwin_ChassisState s;
  memset(&s, 0, sizeof s);
  s.vehicle_id = vid;
  s.seq = seq;
  s.t_ns = t_ns;
  /* roll about body +x (toward the right edge, tip axis +x), then heading about G z */
  s.att_q[0] = cos(HEADING / 2) * cos(BASE_TILT / 2);
  s.att_q[1] = cos(HEADING / 2) * sin(BASE_TILT / 2);
  s.att_q[2] = sin(HEADING / 2) * sin(BASE_TILT / 2);
  s.att_q[3] = sin(HEADING / 2) * cos(BASE_TILT / 2);
  s.accel[2] = 9.81;
  for (int k = 0; k < 4; k++) {
    s.leg_length[k] = 0.9;
    s.leg_cyl_force[k] = 4.0e4;
  }
  return s;
}

/* The right edge (tip axis +x in the twin's heading-free frame); calm margins unless tipping. */
static void make_estimate(tiltwin_TwinEstimate *e, tw_traj_store *pts, uint32_t vid, uint64_t seq, int64_t t_ns,
                          int tipping)
{
  memset(e, 0, sizeof *e);
  tw_traj_attach(e, pts);
  e->vehicle_id = vid;
  e->seq = seq;
  e->state_seq = seq;
  e->t_ns = t_ns;
  e->axis_dir[0] = 1.0;
  e->axis_point[1] = -1.1;
  e->com[2] = 1.38;
  e->static_margin = 1.1;
  e->dyn_energy_margin = tipping ? -5.0e3 : 1.2e5;
  e->fa_measure = tipping ? 1.0e4 : 2.0e5;
  e->tilt_angle = BASE_TILT;
  e->horizon = 2.0;
  e->tips_over = tipping != 0;
  e->time_to_tip = tipping ? 0.8 : -1.0;
  e->peak_tilt = tipping ? 0.7 : BASE_TILT;
  for (uint32_t k = 0; k < NPTS; k++)
    tw_traj_set(e, k, (float)(2.0 * k / (NPTS - 1)), (float)BASE_TILT, 0.0f);
  tw_traj_set_length(e, NPTS);
}

/* The truth (world frame: the machine at (25, 5), heading HEADING) differs
 * from the twin by known amounts: axis turned TRUTH_YAW about z, static margin
 * TRUTH_MARGIN_ERR smaller; the monitor's --validate must report them. */
static tiltwin_PlantTruth make_truth(uint32_t vid, uint64_t seq, int64_t t_ns)
{
  tiltwin_PlantTruth t;
  const double ch = cos(HEADING), sh = sin(HEADING);
  const double dl[3] = {cos(TRUTH_YAW), sin(TRUTH_YAW), 0.0}, rel[3] = {0.0, -1.1, -1.38};
  memset(&t, 0, sizeof t);
  t.vehicle_id = vid;
  t.seq = seq;
  t.t_ns = t_ns;
  t.axis_dir[0] = ch * dl[0] - sh * dl[1];
  t.axis_dir[1] = sh * dl[0] + ch * dl[1];
  t.com[0] = 25.0;
  t.com[1] = 5.0;
  t.com[2] = 1.38;
  t.axis_point[0] = t.com[0] + ch * rel[0] - sh * rel[1];
  t.axis_point[1] = t.com[1] + sh * rel[0] + ch * rel[1];
  t.axis_point[2] = t.com[2] + rel[2];
  t.static_margin = 1.1 - TRUTH_MARGIN_ERR;
  t.tilt_angle = BASE_TILT;
  return t;
}

typedef struct pub {
  pub_opts o;
  dds_entity_t pp, wr_state, wr_est, wr_truth;
  unsigned long long states, estimates, truths, garbage, failures;
} pub;

static void write_one(pub *p, dds_entity_t wr, const void *sample, unsigned long long *ok)
{
  dds_return_t rc = dds_write(wr, sample);
  if (rc == DDS_RETCODE_OK)
    (*ok)++;
  else
    p->failures++;
}

/* One tick for vehicle vid at time t (s) since this process started (its
 * windows) and data time t_ns (ns). */
static void tick(pub *p, uint32_t vid, uint64_t seq, double t, int64_t t_ns, double period)
{
  const pub_opts *o = &p->o;
  if (vid == o->pause_vehicle && t >= o->pause_from && t < o->pause_until)
    return;
  tiltwin_ChassisState s = make_state(vid, seq, t_ns);
  bool garbage = (o->topics & PUB_STATE) && vid == o->pause_vehicle && o->garbage_at >= 0;
  if (garbage && fabs(t - o->garbage_at) < period / 2) {
    s.gyro[1] = NAN;
    write_one(p, p->wr_state, &s, &p->garbage);
    return;
  }
  if (garbage && fabs(t - o->garbage_at - 2 * period) < period / 2) {
    s.t_ns -= (int64_t)llround(5 * period * 1e9); /* before the previous sample */
    write_one(p, p->wr_state, &s, &p->garbage);
    return;
  }
  if (o->topics & PUB_STATE)
    write_one(p, p->wr_state, &s, &p->states);
  tiltwin_TwinEstimate e;
  tw_traj_store pts;
  make_estimate(&e, &pts, vid, seq, t_ns, vid == o->tip_vehicle && t >= o->tip_from && t < o->tip_until);
  if (o->topics & PUB_EST)
    write_one(p, p->wr_est, &e, &p->estimates);
  tiltwin_PlantTruth tr = make_truth(vid, seq, t_ns);
  if (o->topics & PUB_TRUTH)
    write_one(p, p->wr_truth, &tr, &p->truths);
}

/* The data time of the tick due at `due` (CLOCK_MONOTONIC): that clock on
 * the grid of the period, so that a plant and a twin played by separate
 * processes, or a twin restarted, stamp the same times, as a real twin
 * stamps an estimate with the time of its state. */
static int64_t data_time(const struct timespec *due, double period)
{
  int64_t ns = (int64_t)due->tv_sec * 1000000000LL + due->tv_nsec, per = (int64_t)llround(period * 1e9);
  return ns / per * per;
}

static void sleep_until(struct timespec *next, long period_ns)
{
  next->tv_nsec += period_ns;
  while (next->tv_nsec >= 1000000000L) {
    next->tv_nsec -= 1000000000L;
    next->tv_sec++;
  }
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, next, NULL) == EINTR && !stop_flag)
    ;
}

int main(int argc, char **argv)
{
  pub p;
  char err[256];
  int rc;
  memset(&p, 0, sizeof p);
  if ((rc = parse(&p.o, argc, argv)) != 0)
    return rc == 1 ? 0 : TWB_CLI_BAD;
  signal(SIGINT, on_stop);
  signal(SIGTERM, on_stop);
  if ((p.pp = tw_dds_participant_create(&p.o.dds, err, sizeof err)) < 0) {
    fprintf(stderr, "mon_testpub: %s\n", err);
    return 1;
  }
  p.wr_state = tw_endpoint_create(p.pp, TW_TOPIC_STATE, TW_ROLE_WRITER, 0, NULL);
  p.wr_est = tw_endpoint_create(p.pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, 0, NULL);
  p.wr_truth = tw_endpoint_create(p.pp, TW_TOPIC_TRUTH, TW_ROLE_WRITER, 0, NULL);
  if (p.wr_state < 0 || p.wr_est < 0 || p.wr_truth < 0) {
    fprintf(stderr, "mon_testpub: writers: %s\n", dds_strretcode(p.wr_state < 0 ? p.wr_state : p.wr_est));
    tw_dds_participant_delete(p.pp);
    return 1;
  }
  double period = 1.0 / p.o.rate;
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (uint64_t seq = 1; !stop_flag && (double)seq * period <= p.o.duration; seq++) {
    for (uint32_t vid = 1; vid <= p.o.vehicles; vid++)
      tick(&p, vid, seq, (double)seq * period, data_time(&next, period), period);
    sleep_until(&next, (long)llround(period * 1e9));
  }
  printf("mon_testpub: states %llu estimates %llu truths %llu garbage %llu failed writes %llu\n", p.states, p.estimates, p.truths,
         p.garbage, p.failures);
  tw_dds_participant_delete(p.pp);
  return 0;
}
