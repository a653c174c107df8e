/* tw_qos: topic names, descriptors and QoS of the tiltwin wire contract. */
#include "tw_qos.h"

#include <stddef.h>
#include <string.h>

typedef struct topic_info {
  const char *name;
  const dds_topic_descriptor_t *desc;
  dds_reliability_kind_t reliability;
  dds_durability_kind_t durability;
  dds_history_kind_t history;
  int32_t depth;              /* for KEEP_LAST */
  dds_duration_t deadline_ns; /* DDS_INFINITY: none */
  int32_t late_depth;         /* transient-local: samples per instance a late joiner gets */
} topic_info;

static const topic_info topics[TW_TOPIC_COUNT] = {
  [TW_TOPIC_STATE] = {"tiltwin/ChassisState", &tiltwin_ChassisState_desc, DDS_RELIABILITY_BEST_EFFORT,
                      DDS_DURABILITY_VOLATILE, DDS_HISTORY_KEEP_LAST, 1, TW_QOS_STATE_DEADLINE_NS, 0},
  [TW_TOPIC_TRUTH] = {"tiltwin/PlantTruth", &tiltwin_PlantTruth_desc, DDS_RELIABILITY_BEST_EFFORT,
                      DDS_DURABILITY_VOLATILE, DDS_HISTORY_KEEP_LAST, 1, TW_QOS_STATE_DEADLINE_NS, 0},
  [TW_TOPIC_COMMAND] = {"tiltwin/ActuatorCommand", &tiltwin_ActuatorCommand_desc, DDS_RELIABILITY_RELIABLE,
                        DDS_DURABILITY_TRANSIENT_LOCAL, DDS_HISTORY_KEEP_LAST, 1, DDS_INFINITY, 1},
  [TW_TOPIC_ESTIMATE] = {"tiltwin/TwinEstimate", &tiltwin_TwinEstimate_desc, DDS_RELIABILITY_RELIABLE,
                         DDS_DURABILITY_VOLATILE, DDS_HISTORY_KEEP_LAST, 4, TW_QOS_ESTIMATE_DEADLINE_NS, 0},
  [TW_TOPIC_ALERT] = {"tiltwin/Alert", &tiltwin_Alert_desc, DDS_RELIABILITY_RELIABLE,
                      DDS_DURABILITY_TRANSIENT_LOCAL, DDS_HISTORY_KEEP_ALL, 0, DDS_INFINITY,
                      TW_QOS_ALERT_LATE_DEPTH},
};

static const topic_info *info_of(tw_topic_id id)
{
  return (id >= 0 && id < TW_TOPIC_COUNT) ? &topics[id] : NULL;
}

/* The liveliness lease of topic id, ns. */
static dds_duration_t lease_of(tw_topic_id id)
{
  return id == TW_TOPIC_ESTIMATE ? TW_QOS_ESTIMATE_LEASE_NS : TW_QOS_LIVELINESS_LEASE_NS;
}

const char *tw_topic_name(tw_topic_id id)
{
  const topic_info *ti = info_of(id);
  return ti ? ti->name : "(invalid topic)";
}

const dds_topic_descriptor_t *tw_topic_descriptor(tw_topic_id id)
{
  const topic_info *ti = info_of(id);
  return ti ? ti->desc : NULL;
}

dds_qos_t *tw_qos_create(tw_topic_id id, tw_role role, dds_duration_t deadline_ns)
{
  const topic_info *ti = info_of(id);
  dds_qos_t *qos;
  if (ti == NULL || (qos = dds_create_qos()) == NULL)
    return NULL;
  dds_qset_reliability(qos, ti->reliability, TW_QOS_MAX_BLOCKING_NS);
  dds_qset_durability(qos, ti->durability);
  dds_qset_history(qos, ti->history, ti->depth);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, lease_of(id));
  if (ti->deadline_ns != DDS_INFINITY)
    dds_qset_deadline(qos, deadline_ns > 0 ? deadline_ns : ti->deadline_ns);
  if (ti->durability == DDS_DURABILITY_TRANSIENT_LOCAL) {
    /* What a late joiner gets is bounded by the durability service history,
     * not by the history QoS. It is KEEP_LAST per instance: with KEEP_ALL
     * there, Cyclone's writer never frees a sample, not even of an
     * unregistered instance; with KEEP_LAST it frees an unregistered
     * instance's samples once they are acknowledged. */
    dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, ti->late_depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  if (id == TW_TOPIC_ESTIMATE)
    dds_qset_ownership(qos, DDS_OWNERSHIP_EXCLUSIVE); /* a shard's standby takes over per vehicle */
  if (ti->history == DDS_HISTORY_KEEP_ALL)
    dds_qset_resource_limits(qos, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  /* Destination order stays BY_RECEPTION: the plant stamps samples with
   * simulated time, which restarts at 0 when a plant restarts. */
  (void)role;
  return qos;
}

tw_endpoint_cfg tw_endpoint_default_cfg(void)
{
  tw_endpoint_cfg c = {0, 0, 0, NULL, NULL, false};
  return c;
}

void tw_qos_default_partitions(dds_qos_t *qos, tw_topic_id id, tw_role role)
{
  static const char *const all[] = {TW_QOS_ALL_PARTITIONS};
  if ((id == TW_TOPIC_STATE || id == TW_TOPIC_ESTIMATE) && role == TW_ROLE_READER)
    dds_qset_partition(qos, sizeof all / sizeof all[0], (const char **)all);
}

/* The endpoint's own QoS: the contract's plus cfg's additions. */
static dds_qos_t *endpoint_qos(tw_topic_id id, tw_role role, const tw_endpoint_cfg *cfg)
{
  dds_qos_t *qos = tw_qos_create(id, role, cfg->deadline_ns);
  if (qos == NULL)
    return NULL;
  if (cfg->npartitions > 0)
    dds_qset_partition(qos, cfg->npartitions, (const char **)cfg->partitions);
  else
    tw_qos_default_partitions(qos, id, role);
  if (id == TW_TOPIC_ESTIMATE && role == TW_ROLE_WRITER)
    dds_qset_ownership_strength(qos, cfg->strength);
  if (role == TW_ROLE_WRITER && (id == TW_TOPIC_STATE || id == TW_TOPIC_TRUTH || id == TW_TOPIC_ESTIMATE)) {
    /* Disposed means the vehicle left: the plant disposes a vehicle whose run
     * ended, the twin follows it. A writer that stops, stalls or is cut off
     * (a twin handing over to its standby, a plant or a reader stopped for
     * longer than the liveliness lease, a partition) has not seen its
     * vehicles leave, but a reader that loses a writer unregisters its
     * instances with that writer's autodispose: with it set, the monitor
     * took a stalled plant's or twin's vehicles for gone and cleared their
     * alerts (the campaign's SIGSTOP runs). */
    dds_qset_writer_data_lifecycle(qos, false);
  }
  if (role == TW_ROLE_WRITER && cfg->manual_liveliness) {
    /* Alive while the thread that writes asserts it (every write does), not
     * while Cyclone's own threads run: a process whose writing thread hangs
     * loses this writer after the same lease. The contract's readers request
     * AUTOMATIC, which matches (requested kind <= offered: AUTOMATIC <
     * MANUAL_BY_PARTICIPANT < MANUAL_BY_TOPIC; tests/dds/test_qos.c). */
    dds_qset_liveliness(qos, DDS_LIVELINESS_MANUAL_BY_TOPIC, lease_of(id));
  }
  if (cfg->user_data != NULL)
    dds_qset_userdata(qos, cfg->user_data, strlen(cfg->user_data));
  return qos;
}

dds_entity_t tw_endpoint_create(dds_entity_t participant, tw_topic_id id, tw_role role,
                                dds_duration_t deadline_ns, const dds_listener_t *listener)
{
  tw_endpoint_cfg c = tw_endpoint_default_cfg();
  c.deadline_ns = deadline_ns;
  return tw_endpoint_create_cfg(participant, id, role, &c, listener);
}

dds_entity_t tw_endpoint_create_cfg(dds_entity_t participant, tw_topic_id id, tw_role role,
                                    const tw_endpoint_cfg *cfg, const dds_listener_t *listener)
{
  const topic_info *ti = info_of(id);
  tw_endpoint_cfg defaults = tw_endpoint_default_cfg();
  dds_qos_t *topic_qos, *ep_qos;
  dds_entity_t topic, ep;
  if (ti == NULL)
    return DDS_RETCODE_BAD_PARAMETER;
  /* The topic always gets the contract's own QoS: a topic is created again
   * for every endpoint, and Cyclone refuses a second creation of the same
   * topic with a different QoS (INCONSISTENT_POLICY). Only the endpoint
   * carries a deadline override, partitions, strength and user data. */
  if ((topic_qos = tw_qos_create(id, role, 0)) == NULL)
    return DDS_RETCODE_OUT_OF_RESOURCES;
  if ((ep_qos = endpoint_qos(id, role, cfg != NULL ? cfg : &defaults)) == NULL) {
    ep = DDS_RETCODE_OUT_OF_RESOURCES;
    goto free_topic_qos;
  }
  topic = dds_create_topic(participant, ti->desc, ti->name, topic_qos, NULL);
  if (topic < 0) {
    ep = topic;
    goto free_ep_qos;
  }
  if (role == TW_ROLE_WRITER)
    ep = dds_create_writer(participant, topic, ep_qos, listener);
  else
    ep = dds_create_reader(participant, topic, ep_qos, listener);
free_ep_qos:
  dds_delete_qos(ep_qos);
free_topic_qos:
  dds_delete_qos(topic_qos);
  return ep;
}
