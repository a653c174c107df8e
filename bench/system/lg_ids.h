/* lg_ids: the vehicle ids of tw_loadgen's fleet. One datagram per state,
 * vehicle v is id base + v. As site gateways, the G vehicles of a gateway
 * share a shard bucket (ids congruent modulo TW_SHARD_BUCKETS): the states
 * go out through one writer per bucket (idl/tw_shard.h), Cyclone batches
 * per writer, so a gateway's batch leaves in a few messages only when its
 * vehicles share one; consecutive ids would put each in its own. */
#ifndef LG_IDS_H
#define LG_IDS_H

#include <stdbool.h>
#include <stdint.h>

typedef struct lg_ids {
  uint32_t base;    /* the first id */
  uint32_t n;       /* vehicles */
  uint32_t gateway; /* vehicles per gateway (0: none, consecutive ids) */
  uint32_t rows;    /* gateways per bucket, rounded up (gateways only) */
} lg_ids;

/* The layout of n vehicles from id base with gateways of `gateway` (0: none). */
lg_ids lg_ids_make(uint32_t base, uint32_t n, uint32_t gateway);

/* The largest id of the layout, as a 64-bit number (to check against 2^32-1). */
uint64_t lg_ids_max(const lg_ids *l);

/* The id of vehicle index v (0 <= v < n). */
uint32_t lg_ids_id(const lg_ids *l, uint32_t v);

/* The index of id into *v; false when id is not one of the layout's. */
bool lg_ids_index(const lg_ids *l, uint32_t id, uint32_t *v);

#endif
