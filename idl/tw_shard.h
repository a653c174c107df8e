/* tw_shard: which twin serves which vehicle. A vehicle's ChassisState goes
 * out in the DDS partition of its bucket (vehicle_id % TW_SHARD_BUCKETS);
 * twin shard K of N subscribes to the partitions of the buckets b with
 * b % N == K. Partitions match in discovery, so a state reaches only the
 * twins of its shard (and the readers that want all: the monitor). */
#ifndef TW_SHARD_H
#define TW_SHARD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <dds/dds.h>

#include "tw_qos.h"

/* Buckets on the wire. 120 = 2^3 3 5: 1..6, 8, 10, 12, 15, 20, 24, 30, 40,
 * 60 and 120 shards get equal shares. Changing it changes the contract. */
#define TW_SHARD_BUCKETS 120u
#define TW_SHARD_PARTITION_PREFIX "tiltwin.b" /* + the bucket in decimal: "tiltwin.b17" */
#define TW_SHARD_NAME_MAX 24                  /* bytes of a partition name with its NUL */

typedef struct tw_shard {
  uint32_t index; /* K, 0..count-1 */
  uint32_t count; /* N, 1..TW_SHARD_BUCKETS; 0: no sharding (every vehicle) */
} tw_shard;

/* "K/N" (0 <= K < N <= TW_SHARD_BUCKETS) into *out. Returns 0, or
 * TWB_EINVAL with a one-line reason in err. */
int tw_shard_parse(const char *s, tw_shard *out, char *err, size_t errlen);

/* The bucket of a vehicle: vehicle_id % TW_SHARD_BUCKETS. */
uint32_t tw_shard_bucket(uint32_t vehicle_id);

/* True when shard sh serves vehicle_id (always when sh->count == 0). */
bool tw_shard_serves(const tw_shard *sh, uint32_t vehicle_id);

/* True when some vehicle is served by both a and b. */
bool tw_shard_overlap(const tw_shard *a, const tw_shard *b);

/* "K/N", or "all" without sharding, into buf (TW_SHARD_NAME_MAX bytes): the
 * shard as the processes' /metrics label it. */
void tw_shard_name(const tw_shard *sh, char buf[TW_SHARD_NAME_MAX]);

/* The partition name of bucket b into buf (TW_SHARD_NAME_MAX bytes). */
void tw_shard_partition(uint32_t bucket, char buf[TW_SHARD_NAME_MAX]);

/* An endpoint of topic id (TW_TOPIC_STATE or TW_TOPIC_ESTIMATE) in the
 * partitions of sh's buckets: a reader that sees only the vehicles of sh, a
 * writer (a twin shard's estimates) that only the readers of sh's buckets
 * and the readers of every vehicle see; with sh->count == 0 the topic's
 * default partitions (a reader of every vehicle, a writer in the default
 * partition). Otherwise as tw_endpoint_create_cfg with cfg (NULL: defaults;
 * its partitions are replaced). Returns the endpoint or a negative DDS
 * return code. */
dds_entity_t tw_shard_endpoint_create(dds_entity_t participant, tw_topic_id id, tw_role role, const tw_shard *sh,
                                      const tw_endpoint_cfg *cfg, const dds_listener_t *listener);

/* Writers of one topic, one per bucket, made when first used: a plant of one
 * vehicle has one, a gateway of a thousand has all of them. */
typedef struct tw_bucket_writers {
  dds_entity_t participant;
  tw_topic_id id;
  dds_entity_t wr[TW_SHARD_BUCKETS]; /* 0: not made yet */
} tw_bucket_writers;

/* Empty set for topic id on participant (nothing is created yet). */
void tw_bucket_writers_init(tw_bucket_writers *b, dds_entity_t participant, tw_topic_id id);

/* The writer of vehicle_id's bucket, made on first use. Returns it, or a
 * negative DDS return code (then tried again next time). The writers are
 * deleted with the participant. */
dds_entity_t tw_bucket_writer(tw_bucket_writers *b, uint32_t vehicle_id);

/* dds_write_flush on every writer made. */
void tw_bucket_writers_flush(tw_bucket_writers *b);

#endif
