/* tw_qos: the QoS of every tiltwin topic, in one place, so no two processes
 * can ever disagree on it. Every reader and writer in the project is made here. */
#ifndef TW_QOS_H
#define TW_QOS_H

#include <stdbool.h>

#include <dds/dds.h>

#include "tiltwin.h"

typedef enum tw_topic_id {
  TW_TOPIC_STATE,    /* tiltwin_ChassisState: sensor state, latest value, deadline */
  TW_TOPIC_TRUTH,    /* tiltwin_PlantTruth: simulator truth, latest value, deadline */
  TW_TOPIC_COMMAND,  /* tiltwin_ActuatorCommand: reliable, latest command kept for late joiners */
  TW_TOPIC_ESTIMATE, /* tiltwin_TwinEstimate: reliable, latest value, deadline, exclusive ownership */
  TW_TOPIC_ALERT,    /* tiltwin_Alert: reliable, keep-all; transient-local: raise and clear of each kept alert */
  TW_TOPIC_COUNT
} tw_topic_id;

typedef enum tw_role { TW_ROLE_READER, TW_ROLE_WRITER } tw_role;

/* Periods of the contract, in nanoseconds. Changing one changes it for all. */
#define TW_QOS_STATE_DEADLINE_NS    DDS_MSECS(100) /* 10 periods at the 100 Hz default */
#define TW_QOS_ESTIMATE_DEADLINE_NS DDS_MSECS(200) /* estimates may lag the state by a period */
#define TW_QOS_LIVELINESS_LEASE_NS  DDS_MSECS(1000) /* a dead process is noticed within 1 s */
/* TwinEstimate's lease is its deadline: Cyclone 0.10.2 hands an instance of
 * an EXCLUSIVE topic to the next writer when its owner loses liveliness (not
 * when it misses a deadline), so this is how soon a standby takes over. */
#define TW_QOS_ESTIMATE_LEASE_NS    TW_QOS_ESTIMATE_DEADLINE_NS
#define TW_QOS_MAX_BLOCKING_NS      DDS_MSECS(500) /* reliable writers block at most this long */

/* Ownership strengths of TwinEstimate writers (EXCLUSIVE: per vehicle,
 * readers take the estimates of the strongest writer alive and within its
 * deadline). A twin shard's primary and its hot standby. */
#define TW_QOS_STRENGTH_PRIMARY 20
#define TW_QOS_STRENGTH_STANDBY 10

/* ChassisState and TwinEstimate readers by default: the default partition
 * and every shard bucket's (tw_shard.h), so an unsharded reader sees every
 * vehicle, whoever wrote it. */
#define TW_QOS_ALL_PARTITIONS "", "tiltwin.b*"

/* Samples per Alert instance a late joiner gets (durability service KEEP_LAST):
 * its raise and its clear. The monitor unregisters the alerts it no longer
 * keeps, which frees them in its writer. */
#define TW_QOS_ALERT_LATE_DEPTH 2

/* Topic name on the wire ("tiltwin/ChassisState", ...); never NULL for a valid id. */
const char *tw_topic_name(tw_topic_id id);

/* The generated type descriptor of the topic. */
const dds_topic_descriptor_t *tw_topic_descriptor(tw_topic_id id);

/* A new QoS for topic `id` in role `role`; the caller owns it (dds_delete_qos).
 * The deadline is `deadline_ns` when > 0 and the topic has one, else the
 * contract's default. NULL when out of memory. */
dds_qos_t *tw_qos_create(tw_topic_id id, tw_role role, dds_duration_t deadline_ns);

/* Creates the topic `id` on `participant` (with the contract's QoS; again
 * for every endpoint, which is fine) and a reader or writer on it with the
 * contract's QoS (deadline override as for tw_qos_create) and `listener`
 * (may be NULL). Returns the reader/writer, or a negative DDS return code.
 * Deadline overrides must keep requested >= offered: a reader may ask for a
 * longer deadline than the contract, a writer may offer a shorter one; the
 * other way round they do not match (requested_incompatible_qos). */
dds_entity_t tw_endpoint_create(dds_entity_t participant, tw_topic_id id, tw_role role,
                                dds_duration_t deadline_ns, const dds_listener_t *listener);

/* What one endpoint adds to the contract's QoS (tw_endpoint_create_cfg). */
typedef struct tw_endpoint_cfg {
  dds_duration_t deadline_ns;    /* ns; > 0: override as for tw_qos_create, 0: the contract's */
  int32_t strength;              /* ownership strength of a TwinEstimate writer (0 by default) */
  uint32_t npartitions;          /* 0: the topic's default (ChassisState readers: every
                                    partition of the contract, others: the default one) */
  const char *const *partitions; /* npartitions names, wildcards allowed on one side */
  const char *user_data;         /* NUL-terminated USER_DATA of the endpoint; NULL: none */
  bool manual_liveliness;        /* writers: liveliness MANUAL_BY_TOPIC (same lease), asserted
                                    by the writing thread: every write, and dds_assert_liveliness
                                    at least every lease / 4 when idle; readers: ignored */
} tw_endpoint_cfg;

/* Sets on qos (an endpoint's) the contract's partitions of topic id for
 * role: a ChassisState or TwinEstimate reader sees every partition a plant
 * or a sharded twin writes in (TW_QOS_ALL_PARTITIONS), every other endpoint
 * the default one (no partition set). For readers made from tw_qos_create
 * by hand. */
void tw_qos_default_partitions(dds_qos_t *qos, tw_topic_id id, tw_role role);

/* Defaults: everything as tw_endpoint_create(..., 0, ...). */
tw_endpoint_cfg tw_endpoint_default_cfg(void);

/* As tw_endpoint_create, with cfg's additions (NULL: defaults). */
dds_entity_t tw_endpoint_create_cfg(dds_entity_t participant, tw_topic_id id, tw_role role,
                                    const tw_endpoint_cfg *cfg, const dds_listener_t *listener);

#endif
