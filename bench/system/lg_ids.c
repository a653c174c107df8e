/* lg_ids: vehicle ids of tw_loadgen's fleet, a gateway's vehicles in one
 * shard bucket. With gateways, vehicle v is member j = v % G of gateway
 * g = v / G; gateway g sits in bucket column c = g % B of row r = g / B
 * (B = TW_SHARD_BUCKETS, rows R = ceil(gateways / B)), and its members are
 * B apart: id = base + c + B (r + R j). */
#include "lg_ids.h"

#include "tw_shard.h"

lg_ids lg_ids_make(uint32_t base, uint32_t n, uint32_t gateway)
{
  lg_ids l = {.base = base, .n = n, .gateway = gateway, .rows = 0};
  if (gateway > 0) {
    uint32_t gateways = (n + gateway - 1) / gateway;
    l.rows = (gateways + TW_SHARD_BUCKETS - 1) / TW_SHARD_BUCKETS;
  }
  return l;
}

static uint64_t offset_of(const lg_ids *l, uint32_t v)
{
  if (l->gateway == 0)
    return v;
  uint64_t g = v / l->gateway, j = v % l->gateway;
  return g % TW_SHARD_BUCKETS + (uint64_t)TW_SHARD_BUCKETS * (g / TW_SHARD_BUCKETS + (uint64_t)l->rows * j);
}

uint64_t lg_ids_max(const lg_ids *l)
{
  uint64_t m = 0;
  if (l->n == 0)
    return l->base;
  if (l->gateway == 0)
    return (uint64_t)l->base + l->n - 1;
  /* the largest offset is a last member (j = G - 1, or the last vehicle's) */
  for (uint32_t g = 0; g * (uint64_t)l->gateway < l->n; g++) {
    uint64_t last = (uint64_t)g * l->gateway + l->gateway - 1;
    uint64_t o = offset_of(l, (uint32_t)(last < l->n ? last : l->n - 1));
    m = o > m ? o : m;
  }
  return (uint64_t)l->base + m;
}

uint32_t lg_ids_id(const lg_ids *l, uint32_t v)
{
  return (uint32_t)(l->base + offset_of(l, v));
}

bool lg_ids_index(const lg_ids *l, uint32_t id, uint32_t *v)
{
  uint64_t off, r, g, j, idx;
  if (id < l->base || l->n == 0) /* an empty fleet has no rows to divide by */
    return false;
  off = id - l->base;
  if (l->gateway == 0) {
    idx = off;
  } else {
    r = off / TW_SHARD_BUCKETS;
    g = off % TW_SHARD_BUCKETS + (uint64_t)TW_SHARD_BUCKETS * (r % l->rows);
    j = r / l->rows;
    if (j >= l->gateway)
      return false;
    idx = g * l->gateway + j;
  }
  if (idx >= l->n)
    return false;
  *v = (uint32_t)idx;
  return true;
}
