/* Unit tests of the shard rule (idl/tw_shard.h): "K/N" parsing, which shard
 * serves which vehicle, overlaps, partition names; and, with DDS in one
 * process, that partitions carry it: a shard's reader matches the writers of
 * its buckets only, a default ChassisState reader matches every bucket; a
 * twin shard's estimate writer only the same shard's reader and the
 * readers of every vehicle. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "twb_error.h"
#include "tw_dds.h"
#include "tw_shard.h"

static void parses_k_of_n(void **state)
{
  tw_shard sh;
  char err[160];
  (void)state;
  assert_int_equal(tw_shard_parse("1/4", &sh, err, sizeof err), 0);
  assert_int_equal(sh.index, 1);
  assert_int_equal(sh.count, 4);
  assert_int_equal(tw_shard_parse("0/1", &sh, err, sizeof err), 0);
  assert_int_equal(tw_shard_parse("119/120", &sh, err, sizeof err), 0);
}

static void refuses_bad_shards(void **state)
{
  static const char *const bad[] = {"", "1", "4/4", "0/0", "0/121", "-1/2", "1/-2", "a/2", "1/2x", "1//2", "/2"};
  tw_shard sh;
  char err[160];
  (void)state;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    err[0] = '\0';
    assert_int_equal(tw_shard_parse(bad[i], &sh, err, sizeof err), TWB_EINVAL);
    assert_non_null(strstr(err, "--shard"));
  }
}

/* Every vehicle is served by exactly one shard of N, for every N. */
static void every_vehicle_has_one_shard(void **state)
{
  (void)state;
  for (uint32_t n = 1; n <= TW_SHARD_BUCKETS; n++)
    for (uint32_t v = 0; v < 3 * TW_SHARD_BUCKETS; v += 7) {
      int serving = 0;
      for (uint32_t k = 0; k < n; k++) {
        tw_shard sh = {k, n};
        serving += tw_shard_serves(&sh, v);
      }
      assert_int_equal(serving, 1);
    }
}

/* For N dividing the bucket count the rule is plain vehicle_id % N. */
static void divisors_are_modulo(void **state)
{
  static const uint32_t ns[] = {2, 3, 4, 5, 8, 10, 12, 24, 120};
  (void)state;
  for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++)
    for (uint32_t v = 0; v < 1000; v++) {
      tw_shard sh = {v % ns[i], ns[i]};
      assert_true(tw_shard_serves(&sh, v));
    }
}

static void overlaps(void **state)
{
  tw_shard a = {0, 2}, b = {1, 2}, c = {0, 4}, d = {1, 4}, all = {0, 0};
  (void)state;
  assert_false(tw_shard_overlap(&a, &b));
  assert_true(tw_shard_overlap(&a, &c));
  assert_false(tw_shard_overlap(&a, &d));
  assert_true(tw_shard_overlap(&b, &d));
  assert_true(tw_shard_overlap(&all, &d));
  assert_true(tw_shard_serves(&all, 12345));
}

static void partition_names(void **state)
{
  char name[TW_SHARD_NAME_MAX];
  (void)state;
  tw_shard_partition(tw_shard_bucket(241), name);
  assert_string_equal(name, "tiltwin.b1");
  tw_shard_partition(119, name);
  assert_string_equal(name, "tiltwin.b119");
  tw_shard none = {0, 0}, one = {3, 40};
  tw_shard_name(&none, name);
  assert_string_equal(name, "all");
  tw_shard_name(&one, name);
  assert_string_equal(name, "3/40");
}

static int pp_setup(void **state)
{
  static dds_entity_t pp;
  char tag[64], err[256];
  tw_dds_opts o;
  snprintf(tag, sizeof tag, "test-shard-%ld", (long)getpid());
  unsetenv("CYCLONEDDS_URI");
  tw_dds_opts_default(&o);
  o.tag = tag;
  if ((pp = tw_dds_participant_create(&o, err, sizeof err)) < 0) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  *state = &pp;
  return 0;
}

static int pp_teardown(void **state)
{
  dds_delete(*(dds_entity_t *)*state);
  return 0;
}

/* Matched publications of rd after up to 3 s of discovery, once it holds want. */
static int32_t matched(dds_entity_t rd, int32_t want)
{
  dds_subscription_matched_status_t st = {0};
  for (int i = 0; i < 300; i++) {
    assert_int_equal(dds_get_subscription_matched_status(rd, &st), 0);
    if ((int32_t)st.current_count >= want)
      break;
    dds_sleepfor(DDS_MSECS(10));
  }
  dds_sleepfor(DDS_MSECS(100)); /* and no more come */
  assert_int_equal(dds_get_subscription_matched_status(rd, &st), 0);
  return (int32_t)st.current_count;
}

static void partitions_carry_the_rule(void **state)
{
  dds_entity_t pp = *(dds_entity_t *)*state;
  tw_bucket_writers bw;
  tw_shard s0 = {0, 2}, s1 = {1, 2};
  tw_bucket_writers_init(&bw, pp, TW_TOPIC_STATE);
  for (uint32_t v = 1; v <= 4; v++) /* buckets 1..4: two in each shard */
    assert_true(tw_bucket_writer(&bw, v) > 0);
  assert_int_equal(tw_bucket_writer(&bw, 1), tw_bucket_writer(&bw, 1 + TW_SHARD_BUCKETS)); /* one per bucket */
  dds_entity_t r0 = tw_shard_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_READER, &s0, NULL, NULL);
  dds_entity_t r1 = tw_shard_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_READER, &s1, NULL, NULL);
  dds_entity_t all = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_READER, 0, NULL);
  dds_entity_t plain = tw_endpoint_create(pp, TW_TOPIC_STATE, TW_ROLE_WRITER, 0, NULL); /* default partition */
  assert_true(r0 > 0 && r1 > 0 && all > 0 && plain > 0);
  assert_int_equal(matched(all, 5), 5); /* four buckets and the default partition */
  assert_int_equal(matched(r0, 2), 2);
  assert_int_equal(matched(r1, 2), 2);
}

/* A twin shard's estimate writer lives in its buckets' partitions: the
 * reader of the same shard matches it alone, a reader of every vehicle
 * matches it and an unsharded twin's (default partition) both. */
static void estimates_by_shard(void **state)
{
  dds_entity_t pp = *(dds_entity_t *)*state;
  tw_shard s0 = {0, 2}, s1 = {1, 2}, none = {0, 0};
  tw_endpoint_cfg c = tw_endpoint_default_cfg();
  c.strength = TW_QOS_STRENGTH_PRIMARY;
  dds_entity_t w0 = tw_shard_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, &s0, &c, NULL);
  dds_entity_t w1 = tw_shard_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, &s1, &c, NULL);
  dds_entity_t wall = tw_shard_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_WRITER, &none, &c, NULL);
  dds_entity_t r0 = tw_shard_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_READER, &s0, NULL, NULL);
  dds_entity_t all = tw_endpoint_create(pp, TW_TOPIC_ESTIMATE, TW_ROLE_READER, 0, NULL);
  assert_true(w0 > 0 && w1 > 0 && wall > 0 && r0 > 0 && all > 0);
  assert_int_equal(matched(all, 3), 3);
  assert_int_equal(matched(r0, 1), 1);
  dds_instance_handle_t h;
  assert_int_equal(dds_get_matched_publications(r0, &h, 1), 1);
  dds_builtintopic_endpoint_t *ep = dds_get_matched_publication_data(r0, h);
  assert_non_null(ep);
  dds_guid_t g0;
  assert_int_equal(dds_get_guid(w0, &g0), DDS_RETCODE_OK);
  assert_memory_equal(&ep->key, &g0, sizeof g0); /* shard 0's writer, not 1's or the unsharded one */
  dds_builtintopic_free_endpoint(ep);
}

int main(void)
{
  const struct CMUnitTest pure[] = {
    cmocka_unit_test(parses_k_of_n),       cmocka_unit_test(refuses_bad_shards),
    cmocka_unit_test(every_vehicle_has_one_shard), cmocka_unit_test(divisors_are_modulo),
    cmocka_unit_test(overlaps),            cmocka_unit_test(partition_names),
  };
  const struct CMUnitTest dds[] = {
    cmocka_unit_test(partitions_carry_the_rule),
    cmocka_unit_test(estimates_by_shard),
  };
  int failed = cmocka_run_group_tests_name("tw_shard", pure, NULL, NULL);
  return failed + cmocka_run_group_tests_name("tw_shard_dds", dds, pp_setup, pp_teardown);
}
