/* tw_dds: how every tiltwin process joins DDS. With no configuration it
 * confines Cyclone to loopback (see config/dds/loopback.xml); a file or
 * CYCLONEDDS_URI selects other interfaces and peers for multi-host runs. */
#ifndef TW_DDS_H
#define TW_DDS_H

#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>

#include <getopt.h>

#include <dds/dds.h>

typedef struct tw_dds_opts {
  uint32_t domain_id; /* DDS domain id, 0..230 */
  const char *config; /* Cyclone XML file path, or NULL: CYCLONEDDS_URI, else the loopback default */
  const char *tag;    /* Discovery/Tag: participants only match others with the same tag; NULL: none */
  const char *trace;  /* Cyclone trace file (categories config, info, discovery); NULL: no trace.
                       * Adds only a Tracing fragment: it never changes the network settings. */
  const char *security; /* DDS Security: a folder of scripts/pki.sh (DIR/ROLE) with the identity, keys,
                        * CAs, governance and permissions of one participant; NULL: none (or what the
                        * configuration file sets up) */
  const char *bad_domain_env; /* TILTWIN_DOMAIN when it is no domain id (participant creation
                                 then fails saying so); NULL when fine or unset */
  uint32_t rcvbuf_bytes; /* bytes of UDP socket receive buffer to ask for (Internal/
                          * SocketReceiveBufferSize max; the kernel grants at most
                          * net.core.rmem_max and nothing fails when it grants less);
                          * 0: Cyclone's default (1 MiB). Set by a program, not an option. */
  bool write_batch; /* Internal/WriteBatch: a write waits in its writer's message until
                     * dds_write_flush, a liveliness assertion or a full message; for a
                     * program that flushes after every batch it takes. Set by a program. */
} tw_dds_opts;

/* Defaults: domain from TILTWIN_DOMAIN (else 0), config NULL, tag from
 * TILTWIN_DDS_TAG (else NULL), trace from TILTWIN_DDS_TRACE (else NULL),
 * rcvbuf_bytes 0, write_batch false;
 * security from TILTWIN_SECURITY (else NULL; checked when the participant is
 * created). */
void tw_dds_opts_default(tw_dds_opts *opts);

/* getopt_long codes of the DDS options, above every character code. */
enum { TW_DDS_OPT_DOMAIN = 0x100, TW_DDS_OPT_CONFIG, TW_DDS_OPT_TAG, TW_DDS_OPT_TRACE, TW_DDS_OPT_SECURITY };

/* The DDS options' getopt_long entries (--domain N, --dds-config FILE,
 * --dds-tag TAG, --dds-trace FILE, --security DIR), for a program's own table:
 *   static const struct option opts[] = {{"log", required_argument, NULL, 'l'},
 *                                        TW_DDS_LONG_OPTIONS, {NULL, 0, NULL, 0}}; */
#define TW_DDS_LONG_OPTIONS                                     \
  {"domain", required_argument, NULL, TW_DDS_OPT_DOMAIN},       \
  {"dds-config", required_argument, NULL, TW_DDS_OPT_CONFIG},   \
  {"dds-tag", required_argument, NULL, TW_DDS_OPT_TAG},         \
  {"dds-trace", required_argument, NULL, TW_DDS_OPT_TRACE},     \
  {"security", required_argument, NULL, TW_DDS_OPT_SECURITY}

/* Applies the DDS option getopt_long returned as code (a TW_DDS_OPT_*) with
 * its value arg to opts; --domain overrides TILTWIN_DOMAIN, --dds-tag,
 * --dds-trace and --security their variables. Returns 0, or TWB_EINVAL with
 * a one-line reason naming the option in err (a bad value, a --security
 * folder lacking one of its files, or a code that is no DDS option). */
int tw_dds_option(tw_dds_opts *opts, int code, const char *arg, char *err, size_t errlen);

/* As tw_dds_option, for a program's getopt_long loop: a refused value is
 * said on stderr as "prog: reason". Returns 0, or -1 (as twb_cli_number). */
int tw_dds_cli_option(const char *prog, tw_dds_opts *opts, int code, const char *arg);

/* One line of usage text for the options above. */
const char *tw_dds_usage(void);

/* Checks that dir holds every file of a DDS Security identity (TW_DDS_SECURITY_FILES)
 * readable. Returns 0, or TWB_EINVAL with "cannot read 'dir/file': reason"
 * (or why the folder's name cannot go into the configuration) in err. */
int tw_dds_security_check(const char *dir, char *err, size_t errlen);

/* The files of an identity folder, as scripts/pki.sh makes them; crl.pem is
 * optional (without it no revocation list is checked). */
#define TW_DDS_SECURITY_FILES "identity_ca.pem identity.pem identity.key permissions_ca.pem governance.p7s permissions.p7s"

/* The built-in loopback configuration (static storage). */
const char *tw_dds_default_xml(void);

/* Creates the domain with the chosen configuration and a participant in it.
 * Returns the participant, or a negative DDS return code with a one-line
 * reason in err. The caller deletes it with tw_dds_participant_delete(). */
dds_entity_t tw_dds_participant_create(const tw_dds_opts *opts, char *err, size_t errlen);

/* Deletes participant pp and, when it was the last one in its domain, the
 * domain too: a domain made by dds_create_domain outlives its participants,
 * and its threads (the security handshake's among them) still running when
 * the process exits can crash it. Returns dds_delete's code for pp. */
dds_return_t tw_dds_participant_delete(dds_entity_t pp);

#endif
