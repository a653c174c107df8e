/* tp_xtypes: a generic DDS reader that knows no tiltwin type: it finds a
 * topic's writer in the built-in DCPSPublication topic, resolves the type
 * from the writer's XTypes type information (dds_create_topic_descriptor,
 * dds_get_typeobj), prints the members of the complete type object and
 * reads samples with the resolved descriptor. It includes no generated
 * header: what it reads, any XTypes-aware DDS tool can read.
 *
 *   tp_xtypes TOPIC COUNT [DDS options]
 *
 * Prints "type NAME", "members NAME NAME ..." (the type object's member
 * names in order) and "sample vehicle_id=V" per sample read (the first
 * member, which the type object says is the uint32 key). Exit status 0
 * after COUNT samples, 1 on a timeout or a DDS failure, 2 bad arguments. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_xt_typeinfo.h>

#include "twb_cli.h"
#include "tw_dds.h"

#define PROG "tp_xtypes"
#define TIMEOUT DDS_SECS(10)

/* Cyclone 0.10.2 wraps the XTypes structs (dds_typeobj_t is struct
 * ddsi_typeobj { DDS_XTypes_TypeObject x; }, likewise the type information,
 * in ddsi_xt_impl.h, which does not compile outside Cyclone): the wrapper's
 * first and only member is the public XTypes struct. */
#define TYPEOBJ(p) ((const DDS_XTypes_TypeObject *)(const void *)(p))
#define TYPEINFO(p) ((const DDS_XTypes_TypeInformation *)(const void *)(p))

static void usage(FILE *f)
{
  fprintf(f, "usage: " PROG " TOPIC COUNT [DDS options]\n");
}

static int dds_opt(void *user, int c)
{
  return tw_dds_cli_option(PROG, user, c, optarg);
}

/* Prints the member names of the complete struct type object of tid. */
static int print_members(dds_entity_t pp, const dds_typeid_t *tid)
{
  dds_typeobj_t *tobj = NULL;
  if (dds_get_typeobj(pp, tid, TIMEOUT, &tobj) != DDS_RETCODE_OK || tobj == NULL)
    return -1;
  const DDS_XTypes_TypeObject *to = TYPEOBJ(tobj);
  int rc = -1;
  if (to->_d == DDS_XTypes_EK_COMPLETE && to->_u.complete._d == DDS_XTypes_TK_STRUCTURE) {
    const DDS_XTypes_CompleteStructMemberSeq *m = &to->_u.complete._u.struct_type.member_seq;
    printf("members");
    for (uint32_t i = 0; i < m->_length; i++)
      printf(" %s", m->_buffer[i].detail.name);
    printf("\n");
    rc = 0;
  }
  dds_free_typeobj(tobj);
  return rc;
}

/* Waits for a writer of topic and resolves its type into *desc. */
static int resolve(dds_entity_t pp, const char *topic, dds_topic_descriptor_t **desc)
{
  dds_entity_t rd = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL);
  int rc = -1;
  for (dds_time_t end = dds_time() + TIMEOUT; rd > 0 && rc != 0 && dds_time() < end;) {
    void *s[64] = {NULL};
    dds_sample_info_t si[64];
    int32_t n = dds_read(rd, s, si, 64, 64);
    for (int32_t i = 0; i < n && rc != 0; i++) {
      dds_builtintopic_endpoint_t *ep = s[i];
      const dds_typeinfo_t *ti = NULL;
      if (!si[i].valid_data || strcmp(ep->topic_name, topic) != 0 ||
          dds_builtintopic_get_endpoint_type_info(ep, &ti) != DDS_RETCODE_OK || ti == NULL)
        continue;
      printf("type %s\n", ep->type_name);
      if (print_members(pp, (const dds_typeid_t *)(const void *)&TYPEINFO(ti)->complete.typeid_with_size.type_id) == 0 &&
          dds_create_topic_descriptor(DDS_FIND_SCOPE_GLOBAL, pp, ti, TIMEOUT, desc) == DDS_RETCODE_OK)
        rc = 0;
    }
    if (n > 0)
      (void)dds_return_loan(rd, s, n);
    if (rc != 0)
      dds_sleepfor(DDS_MSECS(20));
  }
  if (rd > 0)
    dds_delete(rd);
  return rc;
}

/* Reads count samples of topic with desc, printing each one's key. */
static int read_samples(dds_entity_t pp, const char *topic, dds_topic_descriptor_t *desc, long long count)
{
  /* A generic reader must name the partitions: plants write ChassisState in
   * one per shard bucket (docs/topics.md), the rest is in the default one. */
  static const char *const parts[] = {"", "tiltwin.b*"};
  dds_qos_t *q = dds_create_qos();
  dds_qset_partition(q, 2, (const char **)parts);
  dds_entity_t tp = dds_create_topic(pp, desc, topic, NULL, NULL);
  dds_entity_t rd = tp < 0 ? tp : dds_create_reader(pp, tp, q, NULL);
  dds_delete_qos(q);
  long long got = 0;
  if (rd < 0) {
    fprintf(stderr, PROG ": cannot read %s with the resolved type: %s\n", topic, dds_strretcode(rd));
    return -1;
  }
  for (dds_time_t end = dds_time() + TIMEOUT; got < count && dds_time() < end;) {
    void *s[16] = {NULL};
    dds_sample_info_t si[16];
    int32_t n = dds_take(rd, s, si, 16, 16);
    for (int32_t i = 0; i < n && got < count; i++) {
      uint32_t v;
      if (!si[i].valid_data)
        continue;
      memcpy(&v, s[i], sizeof v);
      printf("sample vehicle_id=%u\n", (unsigned)v);
      got++;
    }
    if (n > 0)
      (void)dds_return_loan(rd, s, n);
    else
      dds_sleepfor(DDS_MSECS(10));
  }
  return got == count ? 0 : -1;
}

int main(int argc, char **argv)
{
  static const struct option opts[] = {TW_DDS_LONG_OPTIONS, TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  tw_dds_opts dds;
  dds_topic_descriptor_t *desc = NULL;
  long long count;
  char err[256];
  int first, rc;
  tw_dds_opts_default(&dds);
  if ((rc = twb_cli_parse(PROG, argc, argv, opts, usage, dds_opt, &dds, &first)) != 0)
    return rc == 1 ? 0 : rc;
  if (argc - first != 2 || twb_cli_whole(PROG, "COUNT", argv[first + 1], 1, 100000, &count) != 0) {
    usage(stderr);
    return TWB_CLI_BAD;
  }
  dds_entity_t pp = tw_dds_participant_create(&dds, err, sizeof err);
  if (pp < 0) {
    fprintf(stderr, PROG ": %s\n", err);
    return 1;
  }
  rc = 1;
  if (resolve(pp, argv[first], &desc) != 0)
    fprintf(stderr, PROG ": no writer of %s with type information resolved\n", argv[first]);
  else if (read_samples(pp, argv[first], desc, count) != 0)
    fprintf(stderr, PROG ": fewer than %lld samples of %s\n", count, argv[first]);
  else
    rc = 0;
  dds_delete(pp);
  if (desc != NULL)
    dds_delete_topic_descriptor(desc);
  return rc;
}
