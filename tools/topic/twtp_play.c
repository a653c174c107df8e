/* twtp_play: "play": republishes a recording with its original timing
 * (the gaps between arrivals, or with --clock data between the samples' own
 * times, divided by --rate) and each sample's source timestamp, through writers with the contract's QoS, so live processes
 * take it as they took the plant. The whole file is checked before the
 * first sample is written: a bad file writes nothing to the domain. */
#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twtp.h"

#define CMD TWTP_PROG " play"
#define STOP 1 /* a callback's "stop here": the run was signalled */
#define SLEEP_MIN_NS 200000

typedef struct play_opts {
  tw_dds_opts dds;
  double rate;       /* playback speed, x real time */
  double wait_match; /* s to wait for the readers on every writer before starting */
  long long readers; /* readers each writer waits for */
  bool loop;
  bool data_time;    /* pace by the samples' own t_ns instead of their arrival */
  unsigned mask;     /* topics to play */
} play_opts;

typedef struct player {
  const play_opts *o;
  dds_entity_t writers[TW_TOPIC_COUNT];
  void *scratch[TW_TOPIC_COUNT];
  int64_t counts[TW_TOPIC_COUNT];
  int64_t t0_ns;     /* first message's arrival (or data time), of this pass */
  int64_t start_ns;  /* monotonic start of this pass */
  int64_t played;    /* messages checked, then written */
  unsigned present;  /* topics with at least one message */
} player;

static int play_option(void *user, int c)
{
  play_opts *o = user;
  switch (c) {
  case 'r': return twb_cli_number(CMD, "--rate", optarg, 1e-3, 1e6, &o->rate);
  case 'w': return twb_cli_number(CMD, "--wait-match", optarg, 0.0, 3600.0, &o->wait_match);
  case 'n': return twb_cli_whole(CMD, "--readers", optarg, 1, 1000, &o->readers);
  case 'l': o->loop = true; return 0;
  case 'c':
    if (strcmp(optarg, "data") != 0 && strcmp(optarg, "arrival") != 0) {
      fprintf(stderr, CMD ": --clock: '%s' is neither 'arrival' nor 'data'\n", optarg);
      return -1;
    }
    o->data_time = strcmp(optarg, "data") == 0;
    return 0;
  case 't': return twtp_topic_list(optarg, &o->mask) == 0 ? 0 : -1;
  default: return tw_dds_cli_option(CMD, &o->dds, c, optarg);
  }
}

/* twtp_bag_each callback of the check: every message decodes. */
static int check_msg(void *user, const twtp_msg *m)
{
  player *p = user;
  if (twtp_cdr_decode(m->topic, m->data, m->size, p->scratch[m->topic]) != 0)
    return TWB_EPARSE;
  dds_sample_free(p->scratch[m->topic], tw_topic_descriptor(m->topic), DDS_FREE_CONTENTS);
  p->present |= 1u << m->topic;
  p->played++;
  return 0;
}

/* Sleeps until the monotonic time t_ns; STOP when signalled meanwhile. A
 * time less than SLEEP_MIN_NS ahead is taken as reached: a sleep costs the
 * kernel's timer slack (50 us), which at 100 000 samples/s is the budget
 * of several samples. */
static int sleep_until(int64_t t_ns)
{
  if (t_ns - twtp_mono_ns() < SLEEP_MIN_NS)
    return twtp_stopping() ? STOP : 0;
  while (!twtp_stopping()) {
    struct timespec ts = {(time_t)(t_ns / 1000000000), (long)(t_ns % 1000000000)};
    int r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
    if (r == 0)
      return 0;
    if (r != EINTR)
      return TWB_EINVAL;
  }
  return STOP;
}

/* twtp_bag_each callback of a pass: waits for the message's time, writes it. */
static int play_msg(void *user, const twtp_msg *m)
{
  player *p = user;
  void *s = p->scratch[m->topic];
  int rc;
  int64_t t = p->o->data_time ? m->data_order_ns : m->recv_ns;
  if (p->t0_ns == INT64_MIN) {
    p->t0_ns = t;
    p->start_ns = twtp_mono_ns();
  }
  int64_t delay = t > p->t0_ns ? (int64_t)((double)(t - p->t0_ns) / p->o->rate) : 0;
  if ((rc = sleep_until(p->start_ns + delay)) != 0)
    return rc;
  if (twtp_cdr_decode(m->topic, m->data, m->size, s) != 0)
    return TWB_EPARSE; /* checked before: the file changed under us */
  dds_entity_t w = p->writers[m->topic];
  dds_time_t ts = m->src_ns >= 0 ? m->src_ns : dds_time();
  dds_return_t r = m->kind == TWTP_DISPOSE      ? dds_dispose_ts(w, s, ts)
                   : m->kind == TWTP_UNREGISTER ? dds_unregister_instance_ts(w, s, ts)
                                                : dds_write_ts(w, s, ts);
  dds_sample_free(s, tw_topic_descriptor(m->topic), DDS_FREE_CONTENTS);
  if (r < 0) {
    fprintf(stderr, CMD ": writing %s: %s\n", tw_topic_name(m->topic), dds_strretcode(r));
    return TWB_EDDS;
  }
  p->counts[m->topic]++;
  return 0;
}

/* Waits up to o->wait_match s until every writer has o->readers readers:
 * the state topics are best effort, so a reader matched late misses the
 * first samples. */
static void wait_readers(const player *p)
{
  int64_t end = twtp_mono_ns() + (int64_t)(p->o->wait_match * 1e9);
  for (int i = 0; i < TW_TOPIC_COUNT && !twtp_stopping(); i++) {
    dds_publication_matched_status_t st = {0};
    while (p->writers[i] > 0 && dds_get_publication_matched_status(p->writers[i], &st) == 0 &&
           st.current_count < p->o->readers && twtp_mono_ns() < end && !twtp_stopping())
      dds_sleepfor(DDS_MSECS(10));
    if (p->writers[i] > 0 && st.current_count < p->o->readers)
      fprintf(stderr, CMD ": note: %d of %lld readers of %s, playing anyway\n", (int)st.current_count,
              p->o->readers, tw_topic_name((tw_topic_id)i));
  }
}

static int make_writers(player *p, dds_entity_t pp)
{
  for (int i = 0; i < TW_TOPIC_COUNT; i++) {
    if (!(p->present & 1u << i))
      continue;
    if ((p->writers[i] = tw_endpoint_create(pp, (tw_topic_id)i, TW_ROLE_WRITER, 0, NULL)) < 0) {
      fprintf(stderr, CMD ": cannot write %s: %s\n", tw_topic_name((tw_topic_id)i), dds_strretcode(p->writers[i]));
      return TWB_EDDS;
    }
  }
  return 0;
}

/* Passes over the recording (one, or until signalled with --loop). */
static int play_passes(player *p, twtp_bag *bag)
{
  char err[256];
  int rc;
  do {
    p->t0_ns = INT64_MIN;
    rc = p->o->data_time ? twtp_bag_each_by_data_time(bag, p->o->mask, play_msg, p, err, sizeof err)
                         : twtp_bag_each(bag, p->o->mask, play_msg, p, err, sizeof err);
  } while (rc == 0 && p->o->loop && !twtp_stopping());
  if (rc != 0 && rc != STOP)
    fprintf(stderr, CMD ": %s\n", rc == TWB_EDDS ? "stopped: DDS write failed" : twb_strerror(rc));
  return rc == STOP ? 0 : rc;
}

static int play(const play_opts *o, const char *path)
{
  player p = {.o = o};
  twtp_bag *bag;
  char err[512];
  dds_entity_t pp = 0;
  int rc = TWB_CLI_BAD;
  if (twtp_bag_open(path, &bag, err, sizeof err) != 0) {
    fprintf(stderr, CMD ": %s\n", err);
    return TWB_CLI_BAD;
  }
  for (int i = 0; i < TW_TOPIC_COUNT; i++)
    if ((p.scratch[i] = calloc(1, tw_topic_descriptor((tw_topic_id)i)->m_size)) == NULL)
      goto done;
  err[0] = '\0';
  if ((rc = twtp_bag_each(bag, o->mask, check_msg, &p, err, sizeof err)) != 0) {
    if (err[0] == '\0')
      snprintf(err, sizeof err, "message %" PRId64 " is no valid sample of its topic", p.played + 1);
    fprintf(stderr, CMD ": %s: %s\n", path, err);
    rc = TWB_CLI_BAD;
    goto done;
  }
  int64_t total = p.played;
  if ((pp = twtp_participant(CMD, &o->dds)) < 0) {
    rc = pp == DDS_RETCODE_BAD_PARAMETER ? TWB_CLI_BAD : 1;
    goto done;
  }
  rc = 1;
  if (make_writers(&p, pp) != 0)
    goto done;
  wait_readers(&p);
  fprintf(stderr, CMD ": playing %" PRId64 " samples of %s at %gx\n", total, path, o->rate);
  rc = play_passes(&p, bag) == 0 ? 0 : 1;
  int64_t n = 0;
  for (int i = 0; i < TW_TOPIC_COUNT; i++)
    n += p.counts[i];
  fprintf(stderr, CMD ": played %" PRId64 " samples\n", n);
done:
  if (pp > 0)
    tw_dds_participant_delete(pp);
  for (int i = 0; i < TW_TOPIC_COUNT; i++)
    free(p.scratch[i]);
  twtp_bag_close(bag);
  return rc;
}

int twtp_cmd_play(int argc, char **argv)
{
  static const struct option opts[] = {{"rate", required_argument, NULL, 'r'},
                                       {"loop", no_argument, NULL, 'l'},
                                       {"topics", required_argument, NULL, 't'},
                                       {"wait-match", required_argument, NULL, 'w'},
                                       {"readers", required_argument, NULL, 'n'},
                                       {"clock", required_argument, NULL, 'c'},
                                       TW_DDS_LONG_OPTIONS, TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  play_opts o = {.rate = 1.0, .wait_match = 2.0, .readers = 1};
  int first, rc;
  tw_dds_opts_default(&o.dds);
  if ((rc = twb_cli_parse(CMD, argc, argv, opts, twtp_usage, play_option, &o, &first)) != 0)
    return rc == 1 ? 0 : rc;
  if (argc - first != 1) {
    fprintf(stderr, CMD ": needs exactly one FILE (see --help)\n");
    return TWB_CLI_BAD;
  }
  if (o.mask == 0)
    o.mask = (1u << TW_TOPIC_COUNT) - 1u;
  return play(&o, argv[first]);
}
