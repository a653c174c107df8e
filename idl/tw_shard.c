/* tw_shard: the shard rule (vehicle -> bucket -> shard) and the DDS
 * partitions that carry it. */
#include "tw_shard.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

#include "twb_error.h"

int tw_shard_parse(const char *s, tw_shard *out, char *err, size_t errlen)
{
  const char *tail;
  char *end;
  unsigned long k, n;
  errno = 0;
  k = strtoul(s, &end, 10);
  if (errno != 0 || end == s || *end != '/' || s[0] == '-')
    goto bad;
  tail = end + 1;
  n = strtoul(tail, &end, 10);
  if (errno != 0 || end == tail || *end != '\0' || tail[0] == '-' || n < 1 || n > TW_SHARD_BUCKETS || k >= n)
    goto bad;
  out->index = (uint32_t)k;
  out->count = (uint32_t)n;
  return 0;
bad:
  snprintf(err, errlen, "--shard: '%s' is not K/N with 0 <= K < N <= %u", s, TW_SHARD_BUCKETS);
  return TWB_EINVAL;
}

uint32_t tw_shard_bucket(uint32_t vehicle_id)
{
  return vehicle_id % TW_SHARD_BUCKETS;
}

static bool serves_bucket(const tw_shard *sh, uint32_t bucket)
{
  return sh->count == 0 || bucket % sh->count == sh->index;
}

bool tw_shard_serves(const tw_shard *sh, uint32_t vehicle_id)
{
  return serves_bucket(sh, tw_shard_bucket(vehicle_id));
}

bool tw_shard_overlap(const tw_shard *a, const tw_shard *b)
{
  for (uint32_t k = 0; k < TW_SHARD_BUCKETS; k++)
    if (serves_bucket(a, k) && serves_bucket(b, k))
      return true;
  return false;
}

void tw_shard_name(const tw_shard *sh, char buf[TW_SHARD_NAME_MAX])
{
  if (sh->count == 0)
    snprintf(buf, TW_SHARD_NAME_MAX, "all");
  else
    snprintf(buf, TW_SHARD_NAME_MAX, "%u/%u", sh->index, sh->count);
}

void tw_shard_partition(uint32_t bucket, char buf[TW_SHARD_NAME_MAX])
{
  snprintf(buf, TW_SHARD_NAME_MAX, TW_SHARD_PARTITION_PREFIX "%u", bucket);
}

dds_entity_t tw_shard_endpoint_create(dds_entity_t participant, tw_topic_id id, tw_role role, const tw_shard *sh,
                                      const tw_endpoint_cfg *cfg, const dds_listener_t *listener)
{
  char names[TW_SHARD_BUCKETS][TW_SHARD_NAME_MAX];
  const char *ptrs[TW_SHARD_BUCKETS];
  tw_endpoint_cfg c = cfg != NULL ? *cfg : tw_endpoint_default_cfg();
  uint32_t n = 0;
  if (sh->count == 0)
    return tw_endpoint_create_cfg(participant, id, role, &c, listener); /* the topic's defaults */
  for (uint32_t k = 0; k < TW_SHARD_BUCKETS; k++) {
    if (!serves_bucket(sh, k))
      continue;
    tw_shard_partition(k, names[n]);
    ptrs[n] = names[n];
    n++;
  }
  c.npartitions = n;
  c.partitions = ptrs;
  return tw_endpoint_create_cfg(participant, id, role, &c, listener);
}

void tw_bucket_writers_init(tw_bucket_writers *b, dds_entity_t participant, tw_topic_id id)
{
  b->participant = participant;
  b->id = id;
  for (uint32_t k = 0; k < TW_SHARD_BUCKETS; k++)
    b->wr[k] = 0;
}

dds_entity_t tw_bucket_writer(tw_bucket_writers *b, uint32_t vehicle_id)
{
  uint32_t k = tw_shard_bucket(vehicle_id);
  char name[TW_SHARD_NAME_MAX];
  const char *ptr = name;
  tw_endpoint_cfg c = tw_endpoint_default_cfg();
  dds_entity_t wr;
  if (b->wr[k] > 0)
    return b->wr[k];
  tw_shard_partition(k, name);
  c.npartitions = 1;
  c.partitions = &ptr;
  if ((wr = tw_endpoint_create_cfg(b->participant, b->id, TW_ROLE_WRITER, &c, NULL)) > 0)
    b->wr[k] = wr;
  return wr;
}

void tw_bucket_writers_flush(tw_bucket_writers *b)
{
  for (uint32_t k = 0; k < TW_SHARD_BUCKETS; k++)
    if (b->wr[k] > 0)
      (void)dds_write_flush(b->wr[k]);
}
