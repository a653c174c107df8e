/* twtp_topic: naming the tiltwin topics on the command line, the key and
 * time of a sample, and the readers the tool subscribes with. */
#include <string.h>

#include "twb_error.h"
#include "twtp.h"

int twtp_topic_parse(const char *name, tw_topic_id *id)
{
  for (int i = 0; i < TW_TOPIC_COUNT; i++) {
    const char *wire = tw_topic_name((tw_topic_id)i);       /* "tiltwin/ChassisState" */
    const char *type = tw_topic_descriptor((tw_topic_id)i)->m_typename; /* "tiltwin::ChassisState" */
    const char *bare = strrchr(type, ':') + 1;                 /* "ChassisState" */
    if (strcmp(name, wire) == 0 || strcmp(name, type) == 0 || strcmp(name, bare) == 0) {
      *id = (tw_topic_id)i;
      return 0;
    }
  }
  return TWB_EINVAL;
}

int twtp_topic_arg(const char *name, tw_topic_id *id)
{
  if (twtp_topic_parse(name, id) == 0)
    return 0;
  fprintf(stderr, TWTP_PROG ": unknown topic '%s' (tiltwin/ChassisState, PlantTruth, ActuatorCommand, "
                  "TwinEstimate, Alert)\n", name);
  return TWB_EINVAL;
}

int twtp_topic_mask(char *const names[], int n, unsigned *mask)
{
  *mask = n == 0 ? (1u << TW_TOPIC_COUNT) - 1u : 0u;
  for (int i = 0; i < n; i++) {
    tw_topic_id id;
    if (twtp_topic_arg(names[i], &id) != 0)
      return TWB_EINVAL;
    *mask |= 1u << id;
  }
  return 0;
}

int twtp_topic_list(const char *list, unsigned *mask)
{
  char buf[512], *save = NULL;
  snprintf(buf, sizeof buf, "%s", list);
  for (char *t = strtok_r(buf, ",", &save); t != NULL; t = strtok_r(NULL, ",", &save)) {
    tw_topic_id id;
    if (twtp_topic_arg(t, &id) != 0)
      return TWB_EINVAL;
    *mask |= 1u << id;
  }
  return 0;
}

uint32_t twtp_sample_vehicle(const void *sample)
{
  uint32_t v;
  /* Every type's first member is its vehicle_id key (tw_fields: TW_F_KEY first). */
  memcpy(&v, sample, sizeof v);
  return v;
}

int64_t twtp_sample_time(tw_topic_id id, const void *sample)
{
  if (id == TW_TOPIC_ALERT) {
    const tiltwin_Alert *a = sample;
    return a->state == tiltwin_ALERT_CLEARED ? a->clear_t_ns : a->raise_t_ns;
  }
  const tw_field *f = tw_field_find(tw_fields(id), "t_ns");
  int64_t t = 0;
  if (f != NULL)
    memcpy(&t, (const char *)sample + f->offset, sizeof t);
  return t;
}

dds_entity_t twtp_reader_create(dds_entity_t participant, tw_topic_id id)
{
  dds_qos_t *topic_qos = tw_qos_create(id, TW_ROLE_READER, 0), *rd_qos = tw_qos_create(id, TW_ROLE_READER, 0);
  dds_entity_t topic, rd = DDS_RETCODE_OUT_OF_RESOURCES;
  if (topic_qos == NULL || rd_qos == NULL)
    goto free_qos;
  /* History and deadline are no request-offered policies: KEEP_ALL keeps
   * a slow take from losing a sample of the 100 Hz KEEP_LAST 1 topics, an
   * infinite deadline matches every writer's and never fires. */
  dds_qset_history(rd_qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(rd_qos, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_deadline(rd_qos, DDS_INFINITY);
  tw_qos_default_partitions(rd_qos, id, TW_ROLE_READER); /* the plant writes states in shard partitions */
  if ((topic = dds_create_topic(participant, tw_topic_descriptor(id), tw_topic_name(id), topic_qos, NULL)) < 0) {
    rd = topic;
    goto free_qos;
  }
  rd = dds_create_reader(participant, topic, rd_qos, NULL);
free_qos:
  dds_delete_qos(rd_qos);
  dds_delete_qos(topic_qos);
  return rd;
}
