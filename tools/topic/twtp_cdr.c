/* twtp_cdr: a recorded sample's bytes (CDR as on the wire) back into the
 * generated C type, validated first, with Cyclone's own CDR stream code.
 *
 * Cyclone 0.10.2 offers no public way to get a topic's sertype, and its
 * stream functions want one only for the marshalling ops (and, for reading,
 * the flags and the optimised-copy size, which are left 0 here: the general
 * path). So a zeroed ddsi_sertype_default carries the descriptor's ops. */
#include <stdlib.h>
#include <string.h>

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata_default.h>
#include <dds/ddsrt/endian.h>

#include "twb_error.h"
#include "twtp.h"

/* The encapsulation identifiers (RTPS 2.5 table 10.3, big-endian in the
 * first two bytes; the low bit says little-endian): CDR, PL_CDR (XCDR1);
 * CDR2, D_CDR2, PL_CDR2 (XCDR2). 0x0004 and 0x0005 are no CDR. */
#define ENC_MAX 0x000bu
#define ENC_XCDR2_MIN 0x0006u
#define ENC_HEADER 4u
/* Cyclone 0.10.2's XCDR2 normaliser checks an 8-byte value, or an array of n
 * of them, for 4 (4 n) bytes only (docs/fuzzing.md): a body whose DHEADER
 * ends inside one passes, and reading it then copies up to 4 n bytes from
 * behind the body (and a big-endian one is swapped in place there first).
 * The copy carries this much zeroed room behind the body, more than the
 * 4 n = 48 bytes of the largest array of the types (contact[4][3]); such a
 * body is then refused because it does not serialize back to its own size. */
#define SLACK 256u

static void fake_sertype(struct ddsi_sertype_default *st, const dds_topic_descriptor_t *desc)
{
  memset(st, 0, sizeof *st);
  st->type.size = desc->m_size;
  st->type.align = desc->m_align;
  st->type.flagset = desc->m_flagset;
  st->type.ops.nops = desc->m_nops;
  st->type.ops.ops = (uint32_t *)desc->m_ops; /* only read */
}

/* Bytes of sample's XCDR2 body: a valid body of an @appendable type read
 * back is exactly as long (its DHEADER covers all of its members). */
static uint32_t reencoded_size(const dds_topic_descriptor_t *desc, const void *sample)
{
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 2);
  (void)dds_stream_write(&os, sample, desc->m_ops);
  uint32_t n = os.m_index;
  dds_ostream_fini(&os);
  return n;
}

/* Bytes the XCDR2 body of topic id's type had less in its first version
 * when the members added since are empty: a recording made before holds
 * such bodies. TwinEstimate: traj_t, traj_angle and traj_rate (docs/
 * topics.md), a 4-byte length each after 2 bytes that align the first
 * behind axis_wheels (the old body's size is 2 mod 4 whatever its
 * trajectory: its points are 16 bytes each). tests/system system_versions
 * exports a recording of the first version's estimates. */
static uint32_t added_since_first(tw_topic_id id)
{
  return id == TW_TOPIC_ESTIMATE ? 2u + 3u * 4u : 0u;
}

/* Whether a normalized XCDR2 body of actual bytes holds every member of
 * the type's first version: at least as long as its smallest sample (a
 * zeroed one, empty strings and sequences). A shorter one would be a
 * version older than any, and Cyclone 0.10.2 aborts while reading one that
 * lacks an array of enums (ActuatorCommand with DHEADER 0: found by
 * tests/fuzz/fuzz_topic.c). sample is scratch (zeroed on return). */
static bool holds_every_member(tw_topic_id id, const dds_topic_descriptor_t *desc, uint32_t actual, void *sample)
{
  memset(sample, 0, desc->m_size);
  uint32_t smallest = reencoded_size(desc, sample);
  return actual + added_since_first(id) >= smallest;
}

/* Whether sample, read from a body of actual bytes, was all of it: it
 * serializes back to that size, or (a first version's body) to that and
 * the members added since. */
static bool read_whole(tw_topic_id id, const dds_topic_descriptor_t *desc, const void *sample, uint32_t actual)
{
  uint32_t n = reencoded_size(desc, sample);
  return n == actual || (added_since_first(id) > 0 && n == actual + added_since_first(id));
}

int twtp_cdr_encode(tw_topic_id id, const void *sample, unsigned char **data, size_t *size)
{
  const dds_topic_descriptor_t *desc = tw_topic_descriptor(id);
  dds_ostream_t os;
  if (desc == NULL)
    return TWB_EINVAL;
  dds_ostream_init(&os, 0, 2);
  (void)dds_stream_write(&os, sample, desc->m_ops);
  /* XCDR2 pads the body to 4 bytes and says how much in the options' low bits. */
  uint32_t pad = (4u - os.m_index % 4u) % 4u;
  size_t n = ENC_HEADER + os.m_index + pad;
  unsigned char *b = calloc(1, n);
  if (b == NULL) {
    dds_ostream_fini(&os);
    return TWB_ENOMEM;
  }
  unsigned enc = DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN ? 0x0009u : 0x0008u; /* D_CDR2: the types are @appendable */
  b[0] = (unsigned char)(enc >> 8);
  b[1] = (unsigned char)enc;
  b[3] = (unsigned char)pad;
  memcpy(b + ENC_HEADER, os.m_buffer, os.m_index);
  dds_ostream_fini(&os);
  *data = b;
  *size = n;
  return 0;
}

int twtp_cdr_decode(tw_topic_id id, const void *data, size_t size, void *sample)
{
  const dds_topic_descriptor_t *desc = tw_topic_descriptor(id);
  const unsigned char *bytes = data;
  struct ddsi_sertype_default st;
  uint32_t actual;
  unsigned enc;
  int rc = TWB_EPARSE;
  if (desc == NULL || size < ENC_HEADER || size > TWTP_MAX_DATA)
    return TWB_EPARSE;
  enc = (unsigned)bytes[0] << 8 | bytes[1];
  if (enc > ENC_MAX || enc == 0x0004u || enc == 0x0005u)
    return TWB_EPARSE;
  /* Normalising swaps in place, so a copy: the caller's bytes stay as recorded. */
  uint32_t body = (uint32_t)(size - ENC_HEADER);
  char *copy = calloc(1, (size_t)body + SLACK);
  if (copy == NULL)
    return TWB_ENOMEM;
  memcpy(copy, bytes + ENC_HEADER, body);
  uint32_t xcdr = enc >= ENC_XCDR2_MIN ? 2u : 1u;
  bool bswap = ((enc & 1u) != 0) != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN); /* byte order not the host's */
  fake_sertype(&st, desc);
  if (dds_stream_normalize(copy, body, bswap, xcdr, &st, false, &actual) &&
      (xcdr != 2 || holds_every_member(id, desc, actual, sample))) {
    dds_istream_t is;
    dds_istream_init(&is, actual, copy, xcdr);
    memset(sample, 0, desc->m_size);
    dds_stream_read_sample(&is, sample, &st);
    dds_istream_fini(&is);
    rc = xcdr == 2 && !read_whole(id, desc, sample, actual) ? TWB_EPARSE : 0;
    if (rc != 0)
      dds_sample_free(sample, desc, DDS_FREE_CONTENTS);
  }
  free(copy);
  return rc;
}
