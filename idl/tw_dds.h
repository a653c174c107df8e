/* tw_dds: how every tiltwin process joins DDS. With no configuration it
 * confines Cyclone to loopback (see config/dds/loopback.xml); a file or
 * CYCLONEDDS_URI selects other interfaces and peers for multi-host runs. */
#ifndef TW_DDS_H
#define TW_DDS_H

#include <stddef.h>
#include <stdint.h>

#include <dds/dds.h>

typedef struct tw_dds_opts {
  uint32_t domain_id; /* DDS domain id, 0..230 */
  const char *config; /* Cyclone XML file path, or NULL: CYCLONEDDS_URI, else the loopback default */
  const char *tag;    /* Discovery/Tag: participants only match others with the same tag; NULL: none */
  const char *trace;  /* Cyclone trace file (categories config, info, discovery); NULL: no trace.
                       * Adds only a Tracing fragment: it never changes the network settings. */
  const char *bad_domain_env; /* TILTWIN_DOMAIN when it is no domain id (participant creation
                                 then fails saying so); NULL when fine or unset */
} tw_dds_opts;

/* Defaults: domain from TILTWIN_DOMAIN (else 0), config NULL, tag from
 * TILTWIN_DDS_TAG (else NULL), trace from TILTWIN_DDS_TRACE (else NULL). */
void tw_dds_opts_default(tw_dds_opts *opts);

/* Consumes one DDS option at argv[*i] (--domain N, --dds-config FILE,
 * --dds-tag TAG, --dds-trace FILE), advancing *i past its value. Returns 1 when consumed, 0 when
 * argv[*i] is not a DDS option, -1 on a bad value (message in err). */
int tw_dds_parse_arg(tw_dds_opts *opts, int argc, char **argv, int *i, char *err, size_t errlen);

/* One line of usage text for the options above. */
const char *tw_dds_usage(void);

/* The built-in loopback configuration (static storage). */
const char *tw_dds_default_xml(void);

/* Creates the domain with the chosen configuration and a participant in it.
 * Returns the participant, or a negative DDS return code with a one-line
 * reason in err. The caller deletes it with dds_delete(). */
dds_entity_t tw_dds_participant_create(const tw_dds_opts *opts, char *err, size_t errlen);

#endif
