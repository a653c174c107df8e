/* twtp: tiltwin-topic's parts (see docs/topic.md): topic names, the CDR
 * codec, sample printers, the SQLite recording ("bag") and the sub-commands.
 * Internal to the program; every function returns 0 or a TWB_* code unless
 * its comment says otherwise. */
#ifndef TWTP_H
#define TWTP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <dds/dds.h>

#include "tw_dds.h"
#include "tw_fields.h"
#include "tw_qos.h"

#define TWTP_PROG "tiltwin-topic"
#define TWTP_FORMAT_VERSION 1 /* the recording's format (PRAGMA user_version) this program writes and reads */
#define TWTP_MAX_DATA (1u << 20) /* bytes: a recorded sample larger than this is refused as corrupt */

/* ------------------------------------------------------------ topics (twtp_topic.c) */

/* The topic named as on the wire ("tiltwin/ChassisState") or by its type
 * ("ChassisState", "tiltwin::ChassisState"), into *id. TWB_EINVAL when it
 * names no tiltwin topic. */
int twtp_topic_parse(const char *name, tw_topic_id *id);

/* As twtp_topic_parse, after "tiltwin-topic: unknown topic 'X' ..." on
 * stderr when name is none. */
int twtp_topic_arg(const char *name, tw_topic_id *id);

/* The topics named by names[0..n-1] as a bit set (bit id); all topics when
 * n == 0. TWB_EINVAL after "tiltwin-topic: unknown topic 'X' ..." on stderr. */
int twtp_topic_mask(char *const names[], int n, unsigned *mask);

/* Adds the topics of a comma-separated list ("ChassisState,Alert") to
 * *mask; TWB_EINVAL after the unknown one is named on stderr. */
int twtp_topic_list(const char *list, unsigned *mask);

/* The sample's vehicle (its vehicle_id key) and own time in ns: t_ns, or
 * for an Alert its raise_t_ns (clear_t_ns once cleared). */
uint32_t twtp_sample_vehicle(const void *sample);
int64_t twtp_sample_time(tw_topic_id id, const void *sample);

/* A reader of topic id for a tool that must see every sample: the
 * contract's QoS (so it matches every writer) but KEEP_ALL history and no
 * deadline. Returns the reader or a negative DDS return code. */
dds_entity_t twtp_reader_create(dds_entity_t participant, tw_topic_id id);

/* ------------------------------------------------------------ CDR (twtp_cdr.c) */

/* Deserializes data[0..size-1] (a sample as on the wire: the 4-byte
 * encapsulation header, then XCDR1 or XCDR2 in either byte order) of topic
 * id into sample (desc->m_size bytes, owned by the caller, who frees its
 * contents with dds_sample_free(sample, desc, DDS_FREE_CONTENTS) after 0).
 * The bytes are validated first: TWB_EPARSE for a bad header or a body that
 * is not a valid sample of the type (sample untouched then). */
int twtp_cdr_decode(tw_topic_id id, const void *data, size_t size, void *sample);

/* Serializes sample (of topic id) as XCDR2 in this host's byte order with
 * its encapsulation header, as a writer would put it on the wire, into a
 * malloc'd *data of *size bytes (the caller frees it). Used for the key-only
 * records of instance events, which DDS delivers without bytes of their
 * own. TWB_ENOMEM or TWB_EINVAL on failure. */
int twtp_cdr_encode(tw_topic_id id, const void *sample, unsigned char **data, size_t *size);

/* ------------------------------------------------------------ printing (twtp_print.c) */

/* Prints every field of sample (of topic id) on f: one JSON object on one
 * line (json), else one "name: value" line per member then "---". Doubles
 * in shortest round-trip form ("%.17g"), non-finite ones as null in JSON. */
void twtp_print_sample(FILE *f, tw_topic_id id, const void *sample, bool json);

/* The members of sample as JSON object members (no braces) on f. */
void twtp_print_json_members(FILE *f, tw_topic_id id, const void *sample);

/* CSV: the header of topic id's flattened members ("att_q[0]"...; the
 * sequences as their lengths), and one row of values. Both without the
 * leading separator or newline: the caller adds its own columns first. */
void twtp_print_csv_header(FILE *f, tw_topic_id id);
void twtp_print_csv_row(FILE *f, tw_topic_id id, const void *sample);

/* ------------------------------------------------------------ recording (twtp_bag.c) */

/* What a message records: a sample, or an instance's end (the key only). */
typedef enum twtp_kind { TWTP_SAMPLE = 0, TWTP_DISPOSE = 1, TWTP_UNREGISTER = 2 } twtp_kind;

/* One recorded sample or instance event. */
typedef struct twtp_msg {
  tw_topic_id topic;
  twtp_kind kind;
  uint32_t vehicle_id;
  int64_t t_ns;    /* the sample's own time (twtp_sample_time), ns */
  int64_t recv_ns; /* wall clock when it was taken from DDS, ns since the epoch */
  int64_t src_ns;  /* its DDS source timestamp, ns */
  const void *data; /* CDR as on the wire, size bytes */
  size_t size;
  int64_t data_order_ns; /* twtp_bag_each_by_data_time only: t_ns, or for an instance's
                            end its previous sample's t_ns plus the gap they arrived with */
} twtp_msg;

typedef struct twtp_bag twtp_bag;

/* Creates a new recording at path (refused, TWB_EINVAL, when the file
 * exists) in WAL mode, with the schema and the topics of mask. The caller
 * owns *bag (twtp_bag_close). TWB_EIO with a reason in err otherwise. */
int twtp_bag_create(const char *path, unsigned mask, twtp_bag **bag, char *err, size_t errlen);

/* Adds m to the open transaction (begun when none is). TWB_EIO on failure. */
int twtp_bag_put(twtp_bag *bag, const twtp_msg *m);

/* Commits the open transaction (none: nothing to do). TWB_EIO on failure. */
int twtp_bag_commit(twtp_bag *bag);

/* Opens an existing recording for reading and checks it: an SQLite file
 * (quick_check passes), a tiltwin-topic recording (application id and
 * tables), of a format version this program reads. TWB_EPARSE (or TWB_EIO
 * when it cannot be read at all) with a one-line reason in err. */
int twtp_bag_open(const char *path, twtp_bag **bag, char *err, size_t errlen);

/* Calls fn for every message of the topics in mask in recording order;
 * stops at fn's first nonzero return and returns it. TWB_EPARSE with a
 * reason in err when a row is malformed (unknown topic, oversized data). */
typedef int twtp_msg_fn(void *user, const twtp_msg *m);
int twtp_bag_each(twtp_bag *bag, unsigned mask, twtp_msg_fn *fn, void *user, char *err, size_t errlen);

/* As twtp_bag_each, in the order of data time (data_order_ns; ties in
 * recording order): samples taken in one batch may have arrived out of
 * their data-time order. Sorts the whole file first. */
int twtp_bag_each_by_data_time(twtp_bag *bag, unsigned mask, twtp_msg_fn *fn, void *user, char *err,
                               size_t errlen);

/* One row of twtp_bag_summary: count and data times of one (topic,
 * vehicle), samples only (instance events are not counted). */
typedef struct twtp_bag_row {
  tw_topic_id topic;
  uint32_t vehicle_id;
  int64_t count;
  int64_t t_first_ns, t_last_ns;     /* data time */
  int64_t recv_first_ns, recv_last_ns; /* wall clock */
} twtp_bag_row;
typedef void twtp_row_fn(void *user, const twtp_bag_row *r);
int twtp_bag_summary(twtp_bag *bag, twtp_row_fn *fn, void *user, char *err, size_t errlen);

/* The topics the recording lists (bit set of tw_topic_id). */
unsigned twtp_bag_topics(const twtp_bag *bag);

/* Commits, returns the file to one self-contained file (journal DELETE)
 * when it was written, closes it and frees bag (NULL: nothing). */
int twtp_bag_close(twtp_bag *bag);

/* ------------------------------------------------------------ stopping (main.c) */

/* True once SIGINT or SIGTERM arrived. */
bool twtp_stopping(void);

/* A guard condition on participant that the signal handler triggers, for a
 * waitset; a negative DDS return code when it cannot be made. */
dds_entity_t twtp_stop_guard(dds_entity_t participant);

/* Wall clock and monotonic clock, ns. */
int64_t twtp_wall_ns(void);
int64_t twtp_mono_ns(void);

/* ------------------------------------------------------------ sub-commands */

/* Each takes the sub-command's argv (argv[0] is its name; the DDS options
 * are among its options, as every tiltwin program takes them); returns the
 * exit status: 0, 1 (a DDS or I/O failure during the run) or TWB_CLI_BAD
 * (bad arguments or input, one line said on stderr). */
int twtp_cmd_list(int argc, char **argv);
int twtp_cmd_echo(int argc, char **argv);
int twtp_cmd_hz(int argc, char **argv);
int twtp_cmd_record(int argc, char **argv);
int twtp_cmd_play(int argc, char **argv);
int twtp_cmd_info(int argc, char **argv);
int twtp_cmd_export(int argc, char **argv);

/* Usage of every sub-command (main.c), for their --help. */
void twtp_usage(FILE *f);

/* A participant with opts, or a negative code after one line on stderr
 * ("tiltwin-topic CMD: reason"). */
dds_entity_t twtp_participant(const char *cmd, const tw_dds_opts *opts);

/* A participant with opts, a reader of topic id (twtp_reader_create) and a
 * waitset that wakes on its data (attached with argument 0) and on a stop
 * (twtp_stop_guard, argument 1), for the commands that watch one topic.
 * Returns 0 (the caller deletes *pp with tw_dds_participant_delete),
 * TWB_CLI_BAD (bad DDS options) or 1, each failure after one line on
 * stderr and with nothing left to delete. */
int twtp_subscribe(const char *cmd, const tw_dds_opts *opts, tw_topic_id id, dds_entity_t *pp, dds_entity_t *rd,
                   dds_entity_t *ws);

#endif
