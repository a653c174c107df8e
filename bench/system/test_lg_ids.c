/* lg_ids: every vehicle of a fleet gets its own id and back; one datagram
 * per state, ids are consecutive; with gateways, a gateway's vehicles share
 * one shard bucket and every bucket holds as few gateways as it can. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "lg_ids.h"
#include "tw_shard.h"

/* Every index maps to a distinct id within [base, max], and back. */
static void check_round_trip(const lg_ids *l)
{
  uint64_t span = lg_ids_max(l) - l->base + 1;
  unsigned char *seen = calloc(span, 1);
  assert_non_null(seen);
  for (uint32_t v = 0; v < l->n; v++) {
    uint32_t id = lg_ids_id(l, v), back = UINT32_MAX;
    assert_true(id >= l->base && id <= lg_ids_max(l));
    assert_int_equal(seen[id - l->base], 0);
    seen[id - l->base] = 1;
    assert_true(lg_ids_index(l, id, &back));
    assert_int_equal(back, v);
  }
  for (uint64_t off = 0; off < span; off++) { /* the ids between are nobody's */
    uint32_t back;
    assert_int_equal(lg_ids_index(l, (uint32_t)(l->base + off), &back), seen[off] != 0);
  }
  free(seen);
}

static void test_consecutive_without_gateways(void **state)
{
  (void)state;
  lg_ids l = lg_ids_make(1000, 250, 0);
  uint32_t v;
  for (uint32_t i = 0; i < 250; i++)
    assert_int_equal(lg_ids_id(&l, i), 1000 + i);
  assert_int_equal(lg_ids_max(&l), 1249);
  assert_false(lg_ids_index(&l, 999, &v));
  assert_false(lg_ids_index(&l, 1250, &v));
  check_round_trip(&l);
}

/* A gateway's vehicles in one bucket; gateways beyond TW_SHARD_BUCKETS
 * wrap round the buckets (a second row), each still in one. */
static void check_gateways(uint32_t base, uint32_t n, uint32_t g)
{
  lg_ids l = lg_ids_make(base, n, g);
  uint32_t gateways = (n + g - 1) / g, per_bucket[TW_SHARD_BUCKETS] = {0};
  for (uint32_t k = 0; k < gateways; k++) {
    uint32_t b = tw_shard_bucket(lg_ids_id(&l, k * g));
    for (uint32_t v = k * g; v < n && v < (k + 1) * g; v++)
      assert_int_equal(tw_shard_bucket(lg_ids_id(&l, v)), b);
    per_bucket[b]++;
  }
  for (uint32_t b = 0; b < TW_SHARD_BUCKETS; b++)
    assert_true(per_bucket[b] <= (gateways + TW_SHARD_BUCKETS - 1) / TW_SHARD_BUCKETS);
  check_round_trip(&l);
}

static void test_gateways_share_a_bucket(void **state)
{
  (void)state;
  check_gateways(1000, 1000, 100); /* the bench's: 10 gateways */
  check_gateways(1, 2000, 100);
  check_gateways(7, 250, 3);       /* 84 gateways, the last of one vehicle */
  check_gateways(0, 5000, 10);     /* 500 gateways: five rows */
  check_gateways(5, 20000, 1);     /* a gateway per vehicle: consecutive again, in rows */
}

/* No vehicles: no id is one of them, with gateways or without (no
 * division by the gateways' zero rows). */
static void test_empty_fleet(void **state)
{
  (void)state;
  uint32_t v = 7;
  lg_ids a = lg_ids_make(1000, 0, 0), b = lg_ids_make(1000, 0, 100);
  assert_false(lg_ids_index(&a, 1000, &v));
  assert_false(lg_ids_index(&b, 1000, &v));
  assert_int_equal(lg_ids_max(&b), 1000);
  assert_int_equal(v, 7);
}

static void test_gateway_ids_as_documented(void **state)
{
  (void)state;
  lg_ids l = lg_ids_make(1000, 1000, 100);
  assert_int_equal(lg_ids_id(&l, 0), 1000);
  assert_int_equal(lg_ids_id(&l, 1), 1000 + TW_SHARD_BUCKETS);      /* next member, same bucket */
  assert_int_equal(lg_ids_id(&l, 100), 1001);                       /* the next gateway */
  assert_int_equal(lg_ids_max(&l), 1000 + 9 + 99 * TW_SHARD_BUCKETS); /* gateway 9's last */
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_consecutive_without_gateways),
    cmocka_unit_test(test_gateways_share_a_bucket),
    cmocka_unit_test(test_gateway_ids_as_documented),
    cmocka_unit_test(test_empty_fleet),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
