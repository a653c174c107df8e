/* tw_fields: every member of every tiltwin type as a table (name, offset,
 * size, kind), in the IDL's order, so generic code (the wire tests' probe,
 * tiltwin-topic's printers) walks a sample without naming its fields.
 * tests/dds/fields_idl.sh checks the tables against idl/tiltwin.idl. */
#ifndef TW_FIELDS_H
#define TW_FIELDS_H

#include <stddef.h>
#include <stdint.h>

#include "tw_qos.h"

typedef enum tw_fkind {
  TW_F_KEY,   /* the vehicle_id key, uint32 */
  TW_F_INDEX, /* the sample's counter (seq, or an alert's alert_id), uint64 */
  TW_F_U8,    /* octet (array) */
  TW_F_BOOL,  /* boolean (array) */
  TW_F_U32,   /* unsigned long */
  TW_F_U64,   /* unsigned long long */
  TW_F_I64,   /* long long */
  TW_F_F32,   /* float */
  TW_F_F64,   /* double (array, of any rank: elements in memory order) */
  TW_F_ENUM,  /* enum (array), 32 bits each; mod enumerators */
  TW_F_STR,   /* bounded string held inline (char[size]) */
  TW_F_TRAJ,  /* sequence<TiltPoint>: elements described by tw_point_fields */
  TW_F_SEQF32 /* sequence<float> (dds_sequence_float) */
} tw_fkind;

typedef struct tw_field {
  const char *name; /* member name as in the IDL */
  size_t offset;    /* byte offset in the generated C struct */
  size_t size;      /* bytes of the whole member (all of an array) */
  tw_fkind kind;
  uint32_t mod;     /* TW_F_ENUM: number of enumerators; else 0 */
} tw_field;

/* The members of topic id's type, ending with an entry whose name is NULL;
 * NULL for an invalid id. Static storage. */
const tw_field *tw_fields(tw_topic_id id);

/* The members of one TiltPoint (the elements of a TW_F_TRAJ member). */
const tw_field *tw_point_fields(void);

/* Bytes of one element of a member of this kind (a character for TW_F_STR;
 * meaningless for the sequences TW_F_TRAJ and TW_F_SEQF32, whose size is
 * the sequence header's). */
size_t tw_fkind_size(tw_fkind kind);

/* The member called name in fields (a tw_fields table), or NULL. */
const tw_field *tw_field_find(const tw_field *fields, const char *name);

#endif
