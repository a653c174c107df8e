/* fuzz_wire: libFuzzer target for samples off the wire: the input is one
 * serialized sample (CDR encapsulation header and body, as in an RTPS DATA
 * submessage) that Cyclone DDS's own deserialiser turns into a ChassisState
 * (or, built with FUZZ_WIRE_ESTIMATE, a TwinEstimate) through the topic's
 * sertype, as on receipt, then tw_validate_state / _estimate judges it. No
 * input may crash, leak or trip a sanitizer.
 *
 * The sertype comes from a topic in a private domain (its id from
 * TILTWIN_DOMAIN, a discovery tag unique to the process, loopback, no
 * multicast, no peers), deaf and mute from before its participant exists: it
 * sends nothing (docs/fuzzing.md). With FUZZ_WIRE_SEEDS=DIR set, writes
 * Cyclone's serialization of a few good samples into DIR (the seed corpus)
 * and exits. */
#include "fuzz.h"

#include <time.h>
#include <unistd.h>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>

#include "tw_traj.h"
#include "tw_validate.h"

#ifdef FUZZ_WIRE_ESTIMATE
typedef tiltwin_TwinEstimate wire_sample;
#define WIRE_DESC tiltwin_TwinEstimate_desc
#define WIRE_NAME "estimate"
#else
typedef tiltwin_ChassisState wire_sample;
#define WIRE_DESC tiltwin_ChassisState_desc
#define WIRE_NAME "state"
#endif

/* Cyclone 0.10.2's XCDR2 normalizer checks an 8-byte value for 4 bytes and
 * an array of n of them for 4 n bytes (fixed upstream after 0.10, in its PR
 * 1559): a DHEADER that ends inside one makes the reader read (and, byte
 * swapping, write) up to 4 n bytes past the sample (docs/fuzzing.md). Room
 * behind the copy keeps that known bug from stopping every run;
 * FUZZ_WIRE_EXACT=1 leaves it out, to reproduce it. */
#define KNOWN_BUG_ROOM 256

static struct ddsi_sertype *g_type; /* the reader's sertype, for the process's life */
static size_t g_room;               /* KNOWN_BUG_ROOM, or 0 with FUZZ_WIRE_EXACT=1 */

/* What the twin and the monitor do with a received sample: the first of its
 * vehicle, arriving 1 s into the receiver's clock. */
static tw_val_result judge(const wire_sample *s)
{
  tw_val_limits lim = tw_val_limits_default();
  tw_val_clock clock;
  char detail[256];
  tw_val_clock_init(&clock);
#ifdef FUZZ_WIRE_ESTIMATE
  return tw_validate_estimate_at(s, &lim, &clock, 1000000000, detail, sizeof detail);
#else
  return tw_validate_state_at(s, &lim, &clock, 1000000000, detail, sizeof detail);
#endif
}

/* Good samples for the seed corpus: a machine standing, and moving. */
static int good_samples(wire_sample out[2])
{
  memset(out, 0, 2 * sizeof *out);
  for (int i = 0; i < 2; i++) {
    wire_sample *s = &out[i];
    s->vehicle_id = 1 + (uint32_t)i;
    s->seq = 10 + (uint64_t)i;
    s->t_ns = 100000000LL * (i + 1);
#ifdef FUZZ_WIRE_ESTIMATE
    /* the first as today's twins send it, the second as older ones (tw_traj.h) */
    static tiltwin_TiltPoint old_traj[4];
    static tw_traj_store traj;
    s->polygon_n = 4;
    if (i == 0)
      tw_traj_attach(s, &traj);
    for (int k = 0; k < 4; k++) {
      s->in_contact[k] = 1;
      s->polygon[k] = (uint8_t)k;
      if (i == 0)
        tw_traj_set(s, (uint32_t)k, 0.1f * (float)k, 0.01f * (float)k, 0.0f);
      else
        old_traj[k] = (tiltwin_TiltPoint){0.1f * (float)k, 0.01f * (float)k, 0.0f};
    }
    if (i == 0)
      tw_traj_set_length(s, 4);
    else {
      s->trajectory._buffer = old_traj;
      s->trajectory._length = s->trajectory._maximum = 4;
    }
    s->axis_dir[0] = 1.0;
    s->static_margin = 0.8;
    s->horizon = 3.0;
    s->time_to_tip = -1.0;
    s->axis_wheels[1] = 2;
#else
    s->att_q[0] = 1.0;
    s->accel[2] = 9.81;
    s->vel[0] = 2.0 * i;
    for (int k = 0; k < 4; k++) {
      s->leg_length[k] = 1.6;
      s->leg_cyl_force[k] = 4.0e4;
      s->wheel_speed[k] = 3.0 * i;
    }
#endif
  }
  return 2;
}

/* Writes Cyclone's serialization of each good sample as DIR/NAME-K.cdr. */
static void write_seeds(const char *dir)
{
  wire_sample s[2];
  int n = good_samples(s);
  for (int i = 0; i < n; i++) {
    struct ddsi_serdata *sd = ddsi_serdata_from_sample(g_type, SDK_DATA, &s[i]);
    FUZZ_CHECK(sd != NULL, "cannot serialize seed %d", i);
    uint32_t size = ddsi_serdata_size(sd);
    char *buf = malloc(size), path[512];
    FUZZ_CHECK(buf != NULL, "out of memory");
    ddsi_serdata_to_ser(sd, 0, size, buf);
    snprintf(path, sizeof path, "%s/%s-%d.cdr", dir, WIRE_NAME, i);
    FILE *f = fopen(path, "wb");
    FUZZ_CHECK(f != NULL && fwrite(buf, 1, size, f) == size && fclose(f) == 0, "cannot write %s", path);
    free(buf);
    ddsi_serdata_unref(sd);
  }
}

/* The reader's sertype: one sample written and taken back in a private
 * domain hands it over (the public API has no other way to it). */
static struct ddsi_sertype *reader_type(void)
{
  const char *dom = getenv("TILTWIN_DOMAIN");
  dds_domainid_t id = dom != NULL ? (dds_domainid_t)atoi(dom) : 0;
  char xml[1024];
  snprintf(xml, sizeof xml,
           "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>none</ParticipantIndex>"
           "<Tag>tiltwin-fuzz-%ld-%ld</Tag></Discovery></Domain></CycloneDDS>",
           (long)getpid(), (long)time(NULL));
  dds_entity_t domain = dds_create_domain(id, xml);
  /* deaf and mute before the participant exists: its discovery never leaves */
  dds_return_t rc = domain > 0 ? dds_domain_set_deafmute(domain, true, true, DDS_INFINITY) : domain;
  FUZZ_CHECK(rc == 0, "DDS domain: %s", dds_strretcode(rc));
  dds_entity_t pp = dds_create_participant(id, NULL, NULL);
  dds_entity_t tp = pp > 0 ? dds_create_topic(pp, &WIRE_DESC, "tiltwin_fuzz_" WIRE_NAME, NULL, NULL) : pp;
  dds_entity_t wr = tp > 0 ? dds_create_writer(pp, tp, NULL, NULL) : tp;
  dds_entity_t rd = wr > 0 ? dds_create_reader(pp, tp, NULL, NULL) : wr;
  FUZZ_CHECK(rd > 0, "DDS: %s", dds_strretcode(rd));
  wire_sample s[2];
  good_samples(s);
  rc = dds_write(wr, &s[0]);
  struct ddsi_serdata *sd = NULL;
  dds_sample_info_t info;
  FUZZ_CHECK(rc == 0 && dds_takecdr(rd, &sd, 1, &info, 0) == 1, "DDS: no sample back");
  struct ddsi_sertype *type = ddsi_sertype_ref(sd->type);
  ddsi_serdata_unref(sd);
  return type; /* the domain stays up: the sertype's sample pool is the domain's */
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc;
  (void)argv;
  const char *seeds = getenv("FUZZ_WIRE_SEEDS"), *exact = getenv("FUZZ_WIRE_EXACT");
  g_room = exact != NULL && strcmp(exact, "1") == 0 ? 0 : KNOWN_BUG_ROOM;
  g_type = reader_type();
  if (seeds != NULL) {
    write_seeds(seeds);
    exit(0);
  }
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  ddsrt_iovec_t iov = {.iov_base = (void *)(uintptr_t)data, .iov_len = size};
  /* size only sizes the copy's buffer; the sample is the iov */
  struct ddsi_serdata *sd = ddsi_serdata_from_ser_iov(g_type, SDK_DATA, 1, &iov, size + g_room);
  if (sd == NULL)
    return 0; /* refused by the deserialiser, as a reader drops it */
  wire_sample s;
  memset(&s, 0, sizeof s);
  FUZZ_CHECK(ddsi_serdata_to_sample(sd, &s, NULL, NULL), "accepted bytes that do not make a sample");
  tw_val_result r = judge(&s);
  FUZZ_CHECK(r >= TW_VAL_OK && r < TW_VAL_COUNT, "result %d", (int)r);
  ddsi_sertype_free_sample(g_type, &s, DDS_FREE_CONTENTS);
  ddsi_serdata_unref(sd);
  return 0;
}
