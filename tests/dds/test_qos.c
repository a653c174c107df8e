/* Unit tests of tw_qos: each topic's QoS is the one docs/topics.md promises,
 * readers and writers get identical QoS (so they always match), deadline
 * overrides follow requested >= offered, and endpoints of one topic can live
 * in one process. The in-process DDS cases run on loopback in the domain
 * given by TILTWIN_DOMAIN with a discovery tag of their own. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "tw_dds.h"
#include "tw_qos.h"

typedef struct promise {
  tw_topic_id id;
  dds_reliability_kind_t reliability;
  dds_durability_kind_t durability;
  dds_history_kind_t history;
  int32_t depth;           /* KEEP_LAST only */
  dds_duration_t deadline; /* DDS_INFINITY: none */
  int32_t late_depth;      /* transient-local only: durability service KEEP_LAST depth */
} promise;

/* docs/topics.md, "QoS, topic by topic, and why". */
static const promise promises[] = {
  {TW_TOPIC_STATE, DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, DDS_HISTORY_KEEP_LAST, 1, DDS_MSECS(100), 0},
  {TW_TOPIC_TRUTH, DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, DDS_HISTORY_KEEP_LAST, 1, DDS_MSECS(100), 0},
  {TW_TOPIC_COMMAND, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, DDS_HISTORY_KEEP_LAST, 1, DDS_INFINITY, 1},
  {TW_TOPIC_ESTIMATE, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, DDS_HISTORY_KEEP_LAST, 4, DDS_MSECS(200), 0},
  {TW_TOPIC_ALERT, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, DDS_HISTORY_KEEP_ALL, 0, DDS_INFINITY, 2},
};

static void check_promise(const promise *p, const dds_qos_t *q)
{
  dds_reliability_kind_t rel;
  dds_durability_kind_t dur;
  dds_history_kind_t hist;
  dds_liveliness_kind_t live;
  dds_duration_t blocking, deadline = DDS_INFINITY, lease;
  int32_t depth;
  assert_true(dds_qget_reliability(q, &rel, &blocking));
  assert_int_equal(rel, p->reliability);
  assert_int_equal(blocking, TW_QOS_MAX_BLOCKING_NS);
  assert_true(dds_qget_durability(q, &dur));
  assert_int_equal(dur, p->durability);
  assert_true(dds_qget_history(q, &hist, &depth));
  assert_int_equal(hist, p->history);
  if (hist == DDS_HISTORY_KEEP_LAST)
    assert_int_equal(depth, p->depth);
  (void)dds_qget_deadline(q, &deadline);
  assert_int_equal(deadline, p->deadline);
  assert_true(dds_qget_liveliness(q, &live, &lease));
  assert_int_equal(live, DDS_LIVELINESS_AUTOMATIC);
  assert_int_equal(lease, p->id == TW_TOPIC_ESTIMATE ? TW_QOS_ESTIMATE_LEASE_NS : TW_QOS_LIVELINESS_LEASE_NS);
}

/* What a late joiner gets: the durability service keeps the last late_depth
 * samples of each instance (KEEP_LAST: with KEEP_ALL Cyclone's writer would
 * never free a sample of a transient-local topic). */
static void check_durability_service(const promise *p, const dds_qos_t *q)
{
  dds_duration_t delay;
  dds_history_kind_t hist;
  int32_t depth, max_samples, max_instances, max_per_instance;
  if (p->durability != DDS_DURABILITY_TRANSIENT_LOCAL)
    return;
  assert_true(dds_qget_durability_service(q, &delay, &hist, &depth, &max_samples, &max_instances, &max_per_instance));
  assert_int_equal(hist, DDS_HISTORY_KEEP_LAST);
  assert_int_equal(depth, p->late_depth);
  assert_int_equal(max_samples, DDS_LENGTH_UNLIMITED);
  assert_int_equal(max_instances, DDS_LENGTH_UNLIMITED);
  assert_int_equal(max_per_instance, DDS_LENGTH_UNLIMITED);
}

static void every_topic_has_its_promised_qos(void **state)
{
  (void)state;
  assert_int_equal(sizeof promises / sizeof promises[0], TW_TOPIC_COUNT);
  for (size_t i = 0; i < TW_TOPIC_COUNT; i++) {
    for (int role = TW_ROLE_READER; role <= TW_ROLE_WRITER; role++) {
      dds_qos_t *q = tw_qos_create(promises[i].id, (tw_role)role, 0);
      assert_non_null(q);
      check_promise(&promises[i], q);
      check_durability_service(&promises[i], q);
      dds_delete_qos(q);
    }
  }
}

static void readers_and_writers_get_identical_qos(void **state)
{
  (void)state;
  for (int id = 0; id < TW_TOPIC_COUNT; id++) {
    dds_qos_t *r = tw_qos_create((tw_topic_id)id, TW_ROLE_READER, 0);
    dds_qos_t *w = tw_qos_create((tw_topic_id)id, TW_ROLE_WRITER, 0);
    assert_true(dds_qos_equal(r, w));
    dds_delete_qos(r);
    dds_delete_qos(w);
  }
}

static void deadline_override_only_where_there_is_one(void **state)
{
  (void)state;
  for (size_t i = 0; i < TW_TOPIC_COUNT; i++) {
    dds_qos_t *q = tw_qos_create(promises[i].id, TW_ROLE_READER, DDS_MSECS(250));
    dds_duration_t d = DDS_INFINITY;
    (void)dds_qget_deadline(q, &d);
    assert_int_equal(d, promises[i].deadline == DDS_INFINITY ? DDS_INFINITY : DDS_MSECS(250));
    dds_delete_qos(q);
  }
}

static void names_and_bad_ids(void **state)
{
  (void)state;
  assert_string_equal(tw_topic_name(TW_TOPIC_STATE), "tiltwin/ChassisState");
  assert_string_equal(tw_topic_name(TW_TOPIC_ALERT), "tiltwin/Alert");
  assert_ptr_equal(tw_topic_descriptor(TW_TOPIC_ESTIMATE), &tiltwin_TwinEstimate_desc);
  assert_string_equal(tw_topic_name(TW_TOPIC_COUNT), "(invalid topic)");
  assert_null(tw_topic_descriptor((tw_topic_id)-1));
  assert_null(tw_qos_create(TW_TOPIC_COUNT, TW_ROLE_READER, 0));
  assert_int_equal(tw_endpoint_create(1, TW_TOPIC_COUNT, TW_ROLE_WRITER, 0, NULL), DDS_RETCODE_BAD_PARAMETER);
}

/* ------------------------------------------------ in-process DDS */

static int pp_setup(void **state)
{
  static dds_entity_t pp;
  char tag[64], err[256];
  tw_dds_opts o;
  snprintf(tag, sizeof tag, "test-qos-%ld", (long)getpid());
  unsetenv("CYCLONEDDS_URI");
  tw_dds_opts_default(&o);
  o.tag = tag;
  pp = tw_dds_participant_create(&o, err, sizeof err);
  if (pp < 0) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  *state = &pp;
  return 0;
}

static int pp_teardown(void **state)
{
  return dds_delete(*(dds_entity_t *)*state) < 0 ? -1 : 0;
}

/* Waits up to 3 s for wr to match rd; returns the current match count. */
static int32_t wait_match(dds_entity_t wr)
{
  dds_publication_matched_status_t st = {0};
  for (int i = 0; i < 300; i++) {
    assert_int_equal(dds_get_publication_matched_status(wr, &st), DDS_RETCODE_OK);
    if (st.current_count > 0)
      break;
    dds_sleepfor(DDS_MSECS(10));
  }
  return (int32_t)st.current_count;
}

/* A process may hold a reader and a writer of the same topic (the topic is created twice). */
static void reader_and_writer_in_one_process_match(void **state)
{
  dds_entity_t pp = *(dds_entity_t *)*state;
  for (int id = 0; id < TW_TOPIC_COUNT; id++) {
    dds_entity_t wr = tw_endpoint_create(pp, (tw_topic_id)id, TW_ROLE_WRITER, 0, NULL);
    dds_entity_t rd = tw_endpoint_create(pp, (tw_topic_id)id, TW_ROLE_READER, 0, NULL);
    assert_true(wr > 0);
    assert_true(rd > 0);
    assert_int_equal(wait_match(wr), 1);
    assert_int_equal(dds_delete(rd), DDS_RETCODE_OK);
    assert_int_equal(dds_delete(wr), DDS_RETCODE_OK);
  }
}

/* Deadline overrides: a reader may request a longer deadline than the
 * contract offers (it matches), not a shorter one (requested < offered does
 * not match and raises requested_incompatible_qos). */
static void deadline_override_rule(void **state)
{
  dds_entity_t pp = *(dds_entity_t *)*state;
  dds_entity_t wr = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_WRITER, 0, NULL);
  dds_entity_t longer = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_READER, 2 * TW_QOS_STATE_DEADLINE_NS, NULL);
  dds_entity_t shorter, rd_none;
  dds_requested_incompatible_qos_status_t inc = {0};
  if (wr < 0 || longer < 0)
    fprintf(stderr, "wr %s, longer %s\n", dds_strretcode(wr), dds_strretcode(longer));
  assert_true(wr > 0 && longer > 0);
  assert_int_equal(wait_match(wr), 1);
  shorter = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_READER, TW_QOS_STATE_DEADLINE_NS / 2, NULL);
  assert_true(shorter > 0);
  for (int i = 0; i < 300 && inc.total_count == 0; i++) {
    assert_int_equal(dds_get_requested_incompatible_qos_status(shorter, &inc), DDS_RETCODE_OK);
    dds_sleepfor(DDS_MSECS(10));
  }
  assert_int_equal(inc.total_count, 1);
  assert_int_equal(inc.last_policy_id, DDS_DEADLINE_QOS_POLICY_ID);
  rd_none = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_READER, 0, NULL);
  assert_true(rd_none > 0);
  for (int i = 0; i < 300 && wait_match(wr) < 2; i++)
    dds_sleepfor(DDS_MSECS(10));
  assert_int_equal(wait_match(wr), 2); /* the longer and the default reader, not the shorter */
  dds_delete(rd_none);
  dds_delete(shorter);
  dds_delete(longer);
  dds_delete(wr);
}

/* TwinEstimate is EXCLUSIVE for both roles; a writer carries the strength and
 * the user data it was given, and does not dispose on unregister. */
static void estimate_ownership(void **state)
{
  dds_entity_t pp = *(dds_entity_t *)*state;
  tw_endpoint_cfg c = tw_endpoint_default_cfg();
  dds_qos_t *q = dds_create_qos();
  dds_ownership_kind_t kind;
  int32_t strength;
  bool autodispose;
  void *ud = NULL;
  size_t sz = 0;
  c.strength = TW_QOS_STRENGTH_STANDBY;
  c.user_data = "who";
  dds_entity_t wr = tw_endpoint_create_cfg(pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, &c, NULL);
  dds_entity_t rd = tw_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_READER, 0, NULL);
  assert_true(wr > 0 && rd > 0);
  assert_int_equal(dds_get_qos(wr, q), 0);
  assert_true(dds_qget_ownership(q, &kind) && kind == DDS_OWNERSHIP_EXCLUSIVE);
  assert_true(dds_qget_ownership_strength(q, &strength) && strength == TW_QOS_STRENGTH_STANDBY);
  assert_true(dds_qget_writer_data_lifecycle(q, &autodispose) && !autodispose);
  assert_true(dds_qget_userdata(q, &ud, &sz) && sz == 3 && memcmp(ud, "who", 3) == 0);
  dds_free(ud);
  assert_int_equal(dds_get_qos(rd, q), 0);
  assert_true(dds_qget_ownership(q, &kind) && kind == DDS_OWNERSHIP_EXCLUSIVE);
  assert_true(TW_QOS_STRENGTH_PRIMARY > TW_QOS_STRENGTH_STANDBY);
  dds_delete_qos(q);
  dds_delete(rd);
  dds_delete(wr);
}

/* The reader's liveliness_changed counts of rd, waited for up to 2 s until
 * alive_count is `alive`; returns the monotonic time it got there, ns. */
static int64_t wait_alive_count(dds_entity_t rd, uint32_t alive)
{
  dds_liveliness_changed_status_t lv = {0};
  for (int i = 0; i < 400; i++) {
    assert_int_equal(dds_get_liveliness_changed_status(rd, &lv), DDS_RETCODE_OK);
    if (lv.alive_count == alive)
      break;
    dds_sleepfor(DDS_MSECS(5));
  }
  assert_int_equal(lv.alive_count, alive);
  return dds_time();
}

/* An estimate writer with manual liveliness (the twin's workers') is
 * MANUAL_BY_TOPIC with the estimate lease and matches the contract's reader
 * (which requests AUTOMATIC: requested kind <= offered). Asserted every
 * quarter lease (an idle worker) it stays alive for three leases; left alone
 * it is not alive one lease later; its next write makes it alive again
 * (Cyclone 0.10.2 revives a lapsed writer with data, not with an assertion). */
static void manual_estimate_writer(void **state)
{
  dds_entity_t pp = *(dds_entity_t *)*state;
  tw_endpoint_cfg c = tw_endpoint_default_cfg();
  tiltwin_TwinEstimate e = {.vehicle_id = 3, .seq = 1, .t_ns = 1};
  dds_liveliness_changed_status_t lv;
  dds_qos_t *q = dds_create_qos();
  dds_liveliness_kind_t kind;
  dds_duration_t lease;
  c.strength = TW_QOS_STRENGTH_PRIMARY;
  c.manual_liveliness = true;
  dds_entity_t wr = tw_endpoint_create_cfg(pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, &c, NULL);
  dds_entity_t rd = tw_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_READER, 0, NULL);
  assert_true(wr > 0 && rd > 0);
  assert_int_equal(dds_get_qos(wr, q), 0);
  assert_true(dds_qget_liveliness(q, &kind, &lease));
  assert_int_equal(kind, DDS_LIVELINESS_MANUAL_BY_TOPIC);
  assert_int_equal(lease, TW_QOS_ESTIMATE_LEASE_NS);
  assert_int_equal(dds_get_qos(rd, q), 0);
  assert_true(dds_qget_liveliness(q, &kind, &lease) && kind == DDS_LIVELINESS_AUTOMATIC);
  dds_delete_qos(q);
  assert_int_equal(wait_match(wr), 1);
  assert_int_equal(dds_write(wr, &e), DDS_RETCODE_OK);
  (void)wait_alive_count(rd, 1);
  for (int i = 0; i < 12; i++) {
    dds_sleepfor(TW_QOS_ESTIMATE_LEASE_NS / 4);
    assert_int_equal(dds_assert_liveliness(wr), DDS_RETCODE_OK);
  }
  assert_int_equal(dds_get_liveliness_changed_status(rd, &lv), DDS_RETCODE_OK);
  assert_int_equal(lv.alive_count, 1);
  assert_int_equal(lv.not_alive_count, 0);
  int64_t asserted = dds_time();
  double lapsed = (double)(wait_alive_count(rd, 0) - asserted) * 1e-9;
  printf("manual liveliness: not alive %.3f s after the last assertion (lease %.3f s)\n", lapsed,
         (double)TW_QOS_ESTIMATE_LEASE_NS * 1e-9);
  assert_true(lapsed >= 0.8 * (double)TW_QOS_ESTIMATE_LEASE_NS * 1e-9);
  assert_true(lapsed <= 2.5 * (double)TW_QOS_ESTIMATE_LEASE_NS * 1e-9);
  e.seq = 2;
  assert_int_equal(dds_write(wr, &e), DDS_RETCODE_OK);
  (void)wait_alive_count(rd, 1);
  dds_delete(rd);
  dds_delete(wr);
}

/* The instance state a reader is left with when the writer of a sample goes
 * away without disposing it. */
static dds_instance_state_t state_after_writer_lost(dds_entity_t pp, tw_topic_id id, const void *sample)
{
  dds_entity_t wr = tw_endpoint_create(pp, id, TW_ROLE_WRITER, 0, NULL);
  dds_entity_t rd = tw_endpoint_create(pp, id, TW_ROLE_READER, 0, NULL);
  assert_true(wr > 0 && rd > 0);
  assert_int_equal(wait_match(wr), 1);
  assert_int_equal(dds_write(wr, sample), DDS_RETCODE_OK);
  assert_int_equal(dds_delete(wr), DDS_RETCODE_OK);
  union {
    tiltwin_ChassisState s;
    tiltwin_PlantTruth t;
    tiltwin_TwinEstimate e;
  } buf;
  void *ptr = &buf;
  dds_sample_info_t si;
  dds_instance_state_t st = DDS_IST_ALIVE;
  for (int i = 0; i < 300 && st == DDS_IST_ALIVE; i++) {
    memset(&buf, 0, sizeof buf);
    if (dds_read(rd, &ptr, &si, 1, 1) == 1)
      st = si.instance_state;
    if (st == DDS_IST_ALIVE)
      usleep(10000);
  }
  dds_delete(rd);
  return st;
}

/* A plant's, a truth's or a twin's writer that goes away (stops, stalls
 * past its lease, is cut off) leaves its vehicles without writers, not
 * disposed: only the plant's own dispose says a vehicle left (the monitor
 * clears a vehicle's alerts on it). */
static void lost_writers_do_not_dispose(void **state)
{
  dds_entity_t pp = *(dds_entity_t *)*state;
  tiltwin_ChassisState s = {.vehicle_id = 7, .seq = 1, .t_ns = 1, .att_q = {1, 0, 0, 0}};
  tiltwin_PlantTruth t = {.vehicle_id = 7, .seq = 1, .t_ns = 1};
  tiltwin_TwinEstimate e = {.vehicle_id = 7, .seq = 1, .t_ns = 1};
  assert_int_equal(state_after_writer_lost(pp, TW_TOPIC_STATE, &s), DDS_IST_NOT_ALIVE_NO_WRITERS);
  assert_int_equal(state_after_writer_lost(pp, TW_TOPIC_TRUTH, &t), DDS_IST_NOT_ALIVE_NO_WRITERS);
  assert_int_equal(state_after_writer_lost(pp, TW_TOPIC_ESTIMATE, &e), DDS_IST_NOT_ALIVE_NO_WRITERS);
}

int main(void)
{
  const struct CMUnitTest pure[] = {
    cmocka_unit_test(every_topic_has_its_promised_qos),
    cmocka_unit_test(readers_and_writers_get_identical_qos),
    cmocka_unit_test(deadline_override_only_where_there_is_one),
    cmocka_unit_test(names_and_bad_ids),
  };
  const struct CMUnitTest dds[] = {
    cmocka_unit_test(reader_and_writer_in_one_process_match),
    cmocka_unit_test(deadline_override_rule),
    cmocka_unit_test(estimate_ownership),
    cmocka_unit_test(manual_estimate_writer),
    cmocka_unit_test(lost_writers_do_not_dispose),
  };
  int failed = cmocka_run_group_tests_name("tw_qos", pure, NULL, NULL);
  return failed + cmocka_run_group_tests_name("tw_qos_dds", dds, pp_setup, pp_teardown);
}
