/* twtp_record: "record": every sample of the chosen topics, as its CDR
 * bytes, into a new recording, committed at least every TWTP_COMMIT_NS. */
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#include <dds/ddsi/ddsi_serdata.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twtp.h"

#define CMD TWTP_PROG " record"
#define TWTP_COMMIT_NS DDS_MSECS(200) /* the most a crash can lose: well inside the promised second */
#define TAKE_BATCH 256
/* The readers are drained this often rather than on every sample's wake-up:
 * the takes then come in batches of a few hundred (3.0 instead of 3.4 us of
 * this thread per sample at 60 000 samples/s, docs/topic.md). The KEEP_ALL
 * history holds what arrives meanwhile. */
#define DRAIN_PERIOD_NS DDS_MSECS(10)
/* Receive buffer asked of the kernel: the state topics are best effort and
 * every write is one datagram, so a sample the socket cannot queue while
 * the receive thread waits for a core is lost. Loopback charges a
 * ChassisState datagram 1280 B of buffer, and Linux grants twice what is
 * asked, so 64 MiB holds 1 s of the 1000-vehicle fleet (100 000 datagrams/s). */
#define TWTP_RCVBUF_BYTES (64u << 20)
#define RMEM_MAX "/proc/sys/net/core/rmem_max"

typedef struct rec_opts {
  tw_dds_opts dds;
  const char *out;
  double duration; /* s of wall time; 0: until signalled */
} rec_opts;

typedef struct recorder {
  twtp_bag *bag;
  dds_entity_t readers[TW_TOPIC_COUNT]; /* 0: topic not recorded */
  void *scratch[TW_TOPIC_COUNT];        /* one sample of each type, for its key and time */
  unsigned char *buf;                   /* one sample's CDR */
  size_t bufsize;
  int64_t counts[TW_TOPIC_COUNT]; /* samples */
  int64_t events;                  /* instance events (disposed, no writers) */
  int64_t lost_events;             /* of which the instance was gone before its key was read */
  int64_t last_commit_ns;
} recorder;

static int rec_option(void *user, int c)
{
  rec_opts *o = user;
  if (c == 'o') {
    o->out = optarg;
    return 0;
  }
  if (c == 'd')
    return twb_cli_number(CMD, "--duration", optarg, 0.0, 1e9, &o->duration);
  return tw_dds_cli_option(CMD, &o->dds, c, optarg);
}

/* Bytes of sd into r->buf (grown as needed); its size, or 0 when out of memory. */
static size_t serialize(recorder *r, const struct ddsi_serdata *sd)
{
  size_t n = ddsi_serdata_size(sd);
  if (n > r->bufsize) {
    unsigned char *b = realloc(r->buf, n);
    if (b == NULL)
      return 0;
    r->buf = b;
    r->bufsize = n;
  }
  ddsi_serdata_to_ser(sd, 0, n, r->buf);
  return n;
}

/* An instance's end: its key (from the instance handle: Cyclone 0.10.2's
 * ddsi_serdata_to_sample crashes on a key-only serdata), serialized, as the
 * message's data. */
static int store_event(recorder *r, tw_topic_id id, const dds_sample_info_t *si, twtp_msg *m)
{
  unsigned char *data;
  int rc;
  memset(r->scratch[id], 0, tw_topic_descriptor(id)->m_size);
  if (dds_instance_get_key(r->readers[id], si->instance_handle, r->scratch[id]) < 0) {
    r->lost_events++; /* the instance is gone already: nothing to record it by */
    return 0;
  }
  m->vehicle_id = twtp_sample_vehicle(r->scratch[id]);
  rc = twtp_cdr_encode(id, r->scratch[id], &data, &m->size);
  dds_sample_free(r->scratch[id], tw_topic_descriptor(id), DDS_FREE_CONTENTS);
  if (rc != 0)
    return rc;
  m->data = data;
  rc = twtp_bag_put(r->bag, m);
  free(data);
  return rc;
}

/* One sample into the recording. Its key and time come from Cyclone's own
 * deserialization of the serdata (which Cyclone validated on receipt), not
 * from twtp_cdr_decode: that one is hardened for files (a copy, two
 * re-encodings) and cost more than the insert at 100 000 samples/s. */
static int store_sample(recorder *r, tw_topic_id id, const struct ddsi_serdata *sd, twtp_msg *m)
{
  int rc;
  if ((m->size = serialize(r, sd)) == 0)
    return TWB_ENOMEM;
  m->data = r->buf;
  memset(r->scratch[id], 0, tw_topic_descriptor(id)->m_size);
  if (!ddsi_serdata_to_sample(sd, r->scratch[id], NULL, NULL))
    return TWB_EPARSE;
  m->vehicle_id = twtp_sample_vehicle(r->scratch[id]);
  m->t_ns = twtp_sample_time(id, r->scratch[id]);
  dds_sample_free(r->scratch[id], tw_topic_descriptor(id), DDS_FREE_CONTENTS);
  if ((rc = twtp_bag_put(r->bag, m)) == 0)
    r->counts[id]++;
  return rc;
}

/* What was read, into the recording: the sample when it holds data, then
 * the instance's end when it has ended. Cyclone says an end on the
 * instance's last sample read (sample_rank 0), or, when no sample was left
 * to carry it, on a sample without data. */
static int store(recorder *r, tw_topic_id id, const struct ddsi_serdata *sd, const dds_sample_info_t *si)
{
  twtp_msg m = {.topic = id, .recv_ns = twtp_wall_ns(), .src_ns = si->source_timestamp};
  int rc;
  if (si->valid_data && (rc = store_sample(r, id, sd, &m)) != 0)
    return rc;
  if (si->instance_state == DDS_IST_ALIVE || (si->valid_data && si->sample_rank != 0))
    return 0;
  m = (twtp_msg){.topic = id, .recv_ns = m.recv_ns, .src_ns = si->source_timestamp,
                 .kind = si->instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? TWTP_DISPOSE : TWTP_UNREGISTER};
  if ((rc = store_event(r, id, si, &m)) == 0)
    r->events++;
  return rc;
}

/* Takes what the alive instances of reader id hold, TAKE_BATCH at a time,
 * into the recording: the bulk of the samples, in one pass. */
static int drain_alive(recorder *r, tw_topic_id id)
{
  struct ddsi_serdata *sd[TAKE_BATCH];
  dds_sample_info_t si[TAKE_BATCH];
  const uint32_t alive = DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE;
  int32_t n;
  int rc = 0;
  do {
    if ((n = dds_takecdr(r->readers[id], sd, TAKE_BATCH, si, alive)) < 0)
      return TWB_EDDS;
    for (int32_t i = 0; i < n; i++) {
      if (rc == 0 && si[i].valid_data)
        rc = store_sample(r, id, sd[i], &(twtp_msg){.topic = id, .recv_ns = twtp_wall_ns(),
                                                     .src_ns = si[i].source_timestamp});
      ddsi_serdata_unref(sd[i]);
    }
  } while (rc == 0 && n == TAKE_BATCH);
  return rc;
}

/* Stores everything the ended instances of reader id hold that it has not
 * read yet, then takes it out. Reading first keeps an ended instance alive
 * until its key is looked up (store_event). */
static int drain_ended(recorder *r, tw_topic_id id)
{
  struct ddsi_serdata *sd[TAKE_BATCH];
  dds_sample_info_t si[TAKE_BATCH];
  const uint32_t ended = DDS_ANY_VIEW_STATE | DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE |
                         DDS_NOT_ALIVE_NO_WRITERS_INSTANCE_STATE;
  int32_t n;
  int rc = 0;
  do {
    if ((n = dds_readcdr(r->readers[id], sd, TAKE_BATCH, si, DDS_NOT_READ_SAMPLE_STATE | ended)) < 0)
      return TWB_EDDS;
    for (int32_t i = 0; i < n; i++) {
      if (rc == 0)
        rc = store(r, id, sd[i], &si[i]);
      ddsi_serdata_unref(sd[i]);
    }
    int32_t m;
    while ((m = dds_takecdr(r->readers[id], sd, TAKE_BATCH, si, DDS_READ_SAMPLE_STATE | ended)) > 0)
      for (int32_t i = 0; i < m; i++)
        ddsi_serdata_unref(sd[i]);
    if (m < 0)
      return TWB_EDDS;
  } while (rc == 0 && n == TAKE_BATCH);
  return rc;
}

/* Everything reader id holds into the recording: the alive instances' samples,
 * then what ended instances hold (their last samples and their ends). */
static int drain(recorder *r, tw_topic_id id)
{
  int rc = drain_alive(r, id);
  return rc != 0 ? rc : drain_ended(r, id);
}

static int setup(recorder *r, dds_entity_t pp, unsigned mask)
{
  for (int i = 0; i < TW_TOPIC_COUNT; i++) {
    if (!(mask & 1u << i))
      continue;
    dds_entity_t rd = twtp_reader_create(pp, (tw_topic_id)i);
    if (rd < 0 || dds_set_status_mask(rd, 0) < 0) {
      fprintf(stderr, CMD ": cannot subscribe to %s: %s\n", tw_topic_name((tw_topic_id)i),
              dds_strretcode(rd < 0 ? rd : DDS_RETCODE_ERROR));
      return TWB_EDDS;
    }
    r->readers[i] = rd;
    if ((r->scratch[i] = calloc(1, tw_topic_descriptor((tw_topic_id)i)->m_size)) == NULL)
      return TWB_ENOMEM;
  }
  return 0;
}

/* Drains every reader every DRAIN_PERIOD_NS until signalled (ws holds the
 * stop guard) or the duration ends, committing at least every
 * TWTP_COMMIT_NS, then once more. */
static int loop(recorder *r, dds_entity_t ws, double duration)
{
  int64_t end = duration > 0 ? twtp_mono_ns() + (int64_t)(duration * 1e9) : INT64_MAX;
  int rc = 0;
  r->last_commit_ns = twtp_mono_ns();
  while (rc == 0 && !twtp_stopping() && twtp_mono_ns() < end) {
    if (dds_waitset_wait(ws, NULL, 0, DRAIN_PERIOD_NS) < 0)
      return TWB_EDDS;
    for (int i = 0; i < TW_TOPIC_COUNT && rc == 0; i++)
      if (r->readers[i] > 0)
        rc = drain(r, (tw_topic_id)i);
    if (rc == 0 && twtp_mono_ns() - r->last_commit_ns >= TWTP_COMMIT_NS) {
      rc = twtp_bag_commit(r->bag);
      r->last_commit_ns = twtp_mono_ns();
    }
  }
  /* What arrived since the last pass: a stop loses nothing the readers hold. */
  for (int i = 0; i < TW_TOPIC_COUNT && rc == 0; i++)
    if (r->readers[i] > 0)
      rc = drain(r, (tw_topic_id)i);
  return rc;
}

/* Says on stderr when the kernel caps the receive buffer below what the
 * recorder asks for (Cyclone then runs with what it got). */
static void check_rmem_max(void)
{
  FILE *f = fopen(RMEM_MAX, "r");
  unsigned long max;
  if (f == NULL)
    return; /* not Linux, or no /proc: nothing to advise */
  if (fscanf(f, "%lu", &max) == 1 && max < TWTP_RCVBUF_BYTES)
    fprintf(stderr,
            CMD ": net.core.rmem_max is %lu B, below the %u B receive buffer the recorder asks for:"
            " a burst may overflow it (sysctl -w net.core.rmem_max=%u)\n",
            max, TWTP_RCVBUF_BYTES, TWTP_RCVBUF_BYTES);
  fclose(f);
}

static void report(const recorder *r, const char *out)
{
  int64_t total = 0;
  fprintf(stderr, CMD ": %s:", out);
  for (int i = 0; i < TW_TOPIC_COUNT; i++) {
    if (r->readers[i] > 0)
      fprintf(stderr, " %s %" PRId64, tw_topic_name((tw_topic_id)i), r->counts[i]);
    total += r->counts[i];
  }
  fprintf(stderr, " (%" PRId64 " samples, %" PRId64 " instance events, %" PRId64 " events without key)\n", total,
          r->events, r->lost_events);
}

static int record(const rec_opts *o, unsigned mask)
{
  recorder r = {0};
  char err[512];
  dds_entity_t pp, ws, guard;
  int rc;
  if ((rc = twtp_bag_create(o->out, mask, &r.bag, err, sizeof err)) != 0) {
    fprintf(stderr, CMD ": %s\n", err);
    return rc == TWB_EINVAL ? TWB_CLI_BAD : 1;
  }
  check_rmem_max();
  if ((pp = twtp_participant(CMD, &o->dds)) < 0) {
    rc = pp == DDS_RETCODE_BAD_PARAMETER ? TWB_CLI_BAD : 1;
    goto close_bag;
  }
  rc = 1;
  if ((ws = dds_create_waitset(pp)) < 0 || (guard = twtp_stop_guard(pp)) < 0 || dds_waitset_attach(ws, guard, -1) < 0) {
    fprintf(stderr, CMD ": cannot create the waitset\n");
    goto delete_pp;
  }
  if (setup(&r, pp, mask) != 0)
    goto delete_pp;
  fprintf(stderr, CMD ": recording to %s\n", o->out);
  if ((rc = loop(&r, ws, o->duration)) != 0)
    fprintf(stderr, CMD ": %s while recording\n", twb_strerror(rc));
  rc = rc != 0;
delete_pp:
  tw_dds_participant_delete(pp);
close_bag:
  for (int i = 0; i < TW_TOPIC_COUNT; i++)
    free(r.scratch[i]);
  free(r.buf);
  if (twtp_bag_close(r.bag) != 0) {
    fprintf(stderr, CMD ": %s: cannot finish the file\n", o->out);
    rc = 1;
  }
  if (rc == 0)
    report(&r, o->out);
  return rc;
}

int twtp_cmd_record(int argc, char **argv)
{
  static const struct option opts[] = {{"out", required_argument, NULL, 'o'},
                                       {"duration", required_argument, NULL, 'd'},
                                       TW_DDS_LONG_OPTIONS, TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  rec_opts o = {0};
  unsigned mask;
  int first, rc;
  tw_dds_opts_default(&o.dds);
  o.dds.rcvbuf_bytes = TWTP_RCVBUF_BYTES;
  if ((rc = twb_cli_parse(CMD, argc, argv, opts, twtp_usage, rec_option, &o, &first)) != 0)
    return rc == 1 ? 0 : rc;
  if (o.out == NULL) {
    fprintf(stderr, CMD ": --out FILE is required\n");
    return TWB_CLI_BAD;
  }
  if (twtp_topic_mask(argv + first, argc - first, &mask) != 0)
    return TWB_CLI_BAD;
  return record(&o, mask);
}
