/* sys_v1: a TwinEstimate reader or writer of the contract as it was before
 * the trajectory moved to the traj_* sequences (tests/system/v1), for the
 * versions test: it stands for a monitor or a twin built then. It links
 * Cyclone alone (the project's wire library holds today's types under the
 * same names) and takes its QoS from the endpoint it is to meet, so it
 * differs from today's programs in the type alone.
 *
 *   sys_v1 sub COUNT [--domain D]   waits for a TwinEstimate writer (of the
 *       contract's QoS: one with a deadline, as the twin's), reads
 *       COUNT estimates with its QoS; prints "read N estimates of vehicles
 *       A..B, P with trajectory points, horizons H1..H2 s"
 *   sys_v1 pub COUNT VEHICLE [--domain D]   waits for a TwinEstimate
 *       reader of the contract's QoS (the monitor's, not a recorder's),
 *       writes COUNT estimates of VEHICLE at 100 Hz, 8 trajectory
 *       points each in the old member, every tenth with its points' times
 *       going back (a monitor reading them must refuse those); prints
 *       "wrote N estimates, M with times going back"
 *
 * The DDS configuration is CYCLONEDDS_URI's (the test gives the loopback
 * file and its discovery tag). Exit 0; 1 when DDS fails or the peer is not
 * found within 10 s; 2 for bad arguments (one line on stderr). */
#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "tiltwin_v1.h"

#define PROG "sys_v1"
#define TOPIC "tiltwin/TwinEstimate"
#define NPTS 8
#define WAIT_NS DDS_SECS(10)

typedef struct v1_opts {
  int pub;
  long count;
  uint32_t vehicle;
  dds_domainid_t domain;
} v1_opts;

static int bad(const char *what, const char *arg)
{
  fprintf(stderr, PROG ": %s '%s' (usage: sys_v1 sub COUNT | pub COUNT VEHICLE [--domain D])\n", what, arg);
  return 2;
}

/* A whole number in [lo, hi] from s. 0, or -1. */
static int number(const char *s, long lo, long hi, long *out)
{
  char *end;
  long v = strtol(s, &end, 10);
  if (end == s || *end != '\0' || v < lo || v > hi)
    return -1;
  *out = v;
  return 0;
}

static int parse(int argc, char **argv, v1_opts *o)
{
  long v;
  int k = 3;
  memset(o, 0, sizeof *o);
  if (argc < 3 || (strcmp(argv[1], "sub") != 0 && strcmp(argv[1], "pub") != 0))
    return bad("needs sub or pub, not", argc > 1 ? argv[1] : "");
  o->pub = strcmp(argv[1], "pub") == 0;
  if (number(argv[2], 1, 100000, &o->count) != 0)
    return bad("COUNT is a whole number 1..100000, not", argv[2]);
  if (o->pub) {
    if (argc < 4 || number(argv[3], 1, UINT32_MAX, &v) != 0)
      return bad("VEHICLE is a vehicle id, not", argc < 4 ? "" : argv[3]);
    o->vehicle = (uint32_t)v;
    k = 4;
  }
  for (; k < argc; k += 2) {
    if (strcmp(argv[k], "--domain") != 0 || k + 1 >= argc)
      return bad("unknown or incomplete option", argv[k]);
    if (number(argv[k + 1], 0, 230, &v) != 0)
      return bad("--domain is 0..230, not", argv[k + 1]);
    o->domain = (dds_domainid_t)v;
  }
  return 0;
}

/* Whether ep is an endpoint of the contract's QoS on TOPIC: its readers
 * and writers set a deadline (a tool's reader, tiltwin-topic record's,
 * asks none, and a writer offering none would not match the monitor). */
static bool contract_endpoint(const dds_builtintopic_endpoint_t *ep)
{
  dds_duration_t deadline;
  return strcmp(ep->topic_name, TOPIC) == 0 && dds_qget_deadline(ep->qos, &deadline) && deadline != DDS_INFINITY;
}

/* The QoS of the first contract endpoint of TOPIC that builtin reader rd
 * shows within WAIT_NS (a copy, the caller's), or NULL. */
static dds_qos_t *peer_qos(dds_entity_t pp, dds_entity_t rd)
{
  dds_entity_t ws = dds_create_waitset(pp), cond = dds_create_readcondition(rd, DDS_ANY_STATE);
  dds_qos_t *qos = NULL;
  dds_time_t end = dds_time() + WAIT_NS;
  if (ws < 0 || cond < 0 || dds_waitset_attach(ws, cond, 0) < 0)
    return NULL;
  while (qos == NULL && dds_time() < end) {
    void *buf[1] = {NULL};
    dds_sample_info_t si;
    (void)dds_waitset_wait_until(ws, NULL, 0, end);
    while (qos == NULL && dds_take(rd, buf, &si, 1, 1) > 0) {
      const dds_builtintopic_endpoint_t *ep = buf[0];
      if (si.valid_data && contract_endpoint(ep) && (qos = dds_create_qos()) != NULL)
        (void)dds_copy_qos(qos, ep->qos);
      (void)dds_return_loan(rd, buf, 1);
    }
  }
  (void)dds_delete(ws);
  return qos;
}

/* The policies that decide matching, from the peer's QoS: the same
 * reliability, durability, history, deadline, liveliness and ownership (a
 * reader asking exactly what a writer offers, and the reverse, match). */
static dds_qos_t *own_qos(const dds_qos_t *peer, int writer)
{
  dds_qos_t *q = dds_create_qos();
  dds_reliability_kind_t rk;
  dds_durability_kind_t dk;
  dds_history_kind_t hk;
  dds_liveliness_kind_t lk;
  dds_ownership_kind_t ok;
  dds_duration_t blocking, deadline, lease;
  int32_t depth;
  if (q == NULL)
    return NULL;
  if (dds_qget_reliability(peer, &rk, &blocking))
    dds_qset_reliability(q, rk, blocking);
  if (dds_qget_durability(peer, &dk))
    dds_qset_durability(q, dk);
  if (dds_qget_history(peer, &hk, &depth))
    dds_qset_history(q, hk, depth);
  if (dds_qget_deadline(peer, &deadline))
    dds_qset_deadline(q, deadline);
  if (dds_qget_liveliness(peer, &lk, &lease))
    dds_qset_liveliness(q, writer ? lk : DDS_LIVELINESS_AUTOMATIC, lease);
  if (dds_qget_ownership(peer, &ok))
    dds_qset_ownership(q, ok);
  if (writer) {
    dds_qset_ownership_strength(q, 1);
    dds_qset_writer_data_lifecycle(q, false);
  }
  return q;
}

static int64_t mono_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* Estimate k of the vehicle, calm, about the right edge (the monitor tests'
 * and bench's calm estimate, in the type of then: no code of theirs links
 * here), its data time now on the host's monotonic clock (as a twin stamps
 * its state's). */
static void make_estimate(tiltwin_TwinEstimate *e, tiltwin_TiltPoint *pts, uint32_t vehicle, long k, int back)
{
  memset(e, 0, sizeof *e);
  e->vehicle_id = vehicle;
  e->seq = e->state_seq = (uint64_t)k + 1;
  e->t_ns = mono_ns();
  e->axis_dir[0] = 1.0;
  e->axis_point[1] = -1.1;
  e->com[2] = 1.38;
  e->static_margin = 1.1;
  e->dyn_energy_margin = 1.2e5;
  e->fa_measure = 2.0e5;
  e->horizon = 2.0;
  e->time_to_tip = -1.0;
  for (int i = 0; i < NPTS; i++)
    pts[i] = (tiltwin_TiltPoint){(float)(2.0 * i / (NPTS - 1)), 0.0f, 0.0f};
  if (back)
    pts[NPTS - 1].t = 0.0f;
  e->trajectory._buffer = pts;
  e->trajectory._length = e->trajectory._maximum = NPTS;
  e->trajectory._release = false;
}

/* A writer (or reader) of topic tp with the QoS of the first contract
 * reader (writer) found; < 0 after a line on stderr. */
static dds_entity_t endpoint_like_peer(dds_entity_t pp, dds_entity_t tp, int writer)
{
  dds_entity_t builtin = writer ? DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION : DDS_BUILTIN_TOPIC_DCPSPUBLICATION;
  dds_entity_t seen = dds_create_reader(pp, builtin, NULL, NULL), ep;
  dds_qos_t *peer = seen < 0 ? NULL : peer_qos(pp, seen), *q = peer == NULL ? NULL : own_qos(peer, writer);
  dds_delete_qos(peer);
  if (q == NULL) {
    fprintf(stderr, PROG ": no %s of " TOPIC " found within 10 s\n", writer ? "reader" : "writer");
    return DDS_RETCODE_TIMEOUT;
  }
  ep = writer ? dds_create_writer(pp, tp, q, NULL) : dds_create_reader(pp, tp, q, NULL);
  dds_delete_qos(q);
  if (ep < 0)
    fprintf(stderr, PROG ": cannot create the %s: %s\n", writer ? "writer" : "reader", dds_strretcode(ep));
  return ep;
}

static int publish(dds_entity_t pp, dds_entity_t tp, const v1_opts *o)
{
  dds_entity_t wr = endpoint_like_peer(pp, tp, 1);
  tiltwin_TiltPoint pts[NPTS];
  long back = 0;
  if (wr < 0)
    return 1;
  dds_sleepfor(DDS_MSECS(500)); /* the reader matches the new writer */
  for (long k = 0; k < o->count; k++) {
    tiltwin_TwinEstimate e;
    int b = k % 10 == 9;
    make_estimate(&e, pts, o->vehicle, k, b);
    dds_return_t rc = dds_write(wr, &e);
    if (rc != DDS_RETCODE_OK) {
      fprintf(stderr, PROG ": write %ld: %s\n", k, dds_strretcode(rc));
      return 1;
    }
    back += b;
    dds_sleepfor(DDS_MSECS(10));
  }
  dds_sleepfor(DDS_MSECS(500)); /* reliable: the last ones acknowledged */
  printf("wrote %ld estimates, %ld with times going back\n", o->count, back);
  return 0;
}

typedef struct v1_seen {
  long n, with_points;
  uint32_t vmin, vmax;
  double hmin, hmax;
} v1_seen;

static void note(v1_seen *s, const tiltwin_TwinEstimate *e)
{
  if (s->n == 0 || e->vehicle_id < s->vmin)
    s->vmin = e->vehicle_id;
  if (s->n == 0 || e->vehicle_id > s->vmax)
    s->vmax = e->vehicle_id;
  s->hmin = s->n == 0 ? e->horizon : fmin(s->hmin, e->horizon);
  s->hmax = s->n == 0 ? e->horizon : fmax(s->hmax, e->horizon);
  s->with_points += e->trajectory._length > 0;
  s->n++;
}

static int subscribe(dds_entity_t pp, dds_entity_t tp, const v1_opts *o)
{
  dds_entity_t rd = endpoint_like_peer(pp, tp, 0), ws, cond;
  v1_seen seen = {0};
  dds_time_t end = dds_time() + WAIT_NS;
  if (rd < 0)
    return 1;
  ws = dds_create_waitset(pp);
  cond = dds_create_readcondition(rd, DDS_ANY_STATE);
  if (ws < 0 || cond < 0 || dds_waitset_attach(ws, cond, 0) < 0) {
    fprintf(stderr, PROG ": cannot wait on the reader: %s\n", dds_strretcode(ws < 0 ? ws : cond));
    return 1;
  }
  while (seen.n < o->count && dds_time() < end) {
    void *buf[16] = {NULL};
    dds_sample_info_t si[16];
    dds_return_t n;
    (void)dds_waitset_wait_until(ws, NULL, 0, end);
    while ((n = dds_take(rd, buf, si, 16, 16)) > 0) {
      for (int i = 0; i < n; i++)
        if (si[i].valid_data && seen.n < o->count)
          note(&seen, buf[i]);
      (void)dds_return_loan(rd, buf, n);
    }
  }
  printf("read %ld estimates of vehicles %" PRIu32 "..%" PRIu32 ", %ld with trajectory points, horizons %g..%g s\n",
         seen.n, seen.vmin, seen.vmax, seen.with_points, seen.hmin, seen.hmax);
  return seen.n == o->count ? 0 : 1;
}

int main(int argc, char **argv)
{
  v1_opts o;
  int rc = parse(argc, argv, &o);
  if (rc != 0)
    return rc;
  dds_entity_t pp = dds_create_participant(o.domain, NULL, NULL);
  dds_entity_t tp = pp < 0 ? pp : dds_create_topic(pp, &tiltwin_TwinEstimate_desc, TOPIC, NULL, NULL);
  if (pp < 0 || tp < 0) {
    fprintf(stderr, PROG ": cannot create the participant or topic: %s\n", dds_strretcode(pp < 0 ? pp : tp));
    return 1;
  }
  rc = o.pub ? publish(pp, tp, &o) : subscribe(pp, tp, &o);
  (void)dds_delete(pp);
  return rc;
}
