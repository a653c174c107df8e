/* twp_dds: participant, writers and reader of the plant; Cyclone's return
 * codes become TWB_EDDS here. */
#include "twp_dds.h"

#include <stdio.h>
#include <stdlib.h>

#include "tw_qos.h"
#include "tw_shard.h"
#include "twb_error.h"

/* How long a closing plant waits before it deletes its participant, ns. Its
 * last samples are best-effort disposes (the vehicles leaving), which a
 * reader handles on its data receive thread, while the participant's removal
 * arrives through discovery on another thread: a reader that takes the
 * removal first drops the disposes of a writer it no longer knows, and the
 * vehicle never leaves its view (seen once in system_prometheus). */
#define TWP_DDS_LINGER_NS DDS_MSECS(100)

struct twp_dds {
  dds_entity_t participant;
  dds_entity_t truth_w, cmd_r;
  tw_bucket_writers state_w; /* each vehicle's states in its shard bucket's partition */
};

static int endpoint(dds_entity_t p, tw_topic_id id, tw_role role, dds_entity_t *out, char *err, size_t errlen)
{
  dds_entity_t e = tw_endpoint_create(p, id, role, 0, NULL);
  if (e < 0) {
    snprintf(err, errlen, "cannot create the %s %s: %s", tw_topic_name(id), role == TW_ROLE_WRITER ? "writer" : "reader",
             dds_strretcode(e));
    return TWB_EDDS;
  }
  *out = e;
  return 0;
}

int twp_dds_open(const tw_dds_opts *opts, twp_dds **out, char *err, size_t errlen)
{
  twp_dds *d = calloc(1, sizeof *d);
  int rc = TWB_EDDS;
  if (d == NULL) {
    snprintf(err, errlen, "out of memory opening DDS");
    return TWB_ENOMEM;
  }
  if ((d->participant = tw_dds_participant_create(opts, err, errlen)) < 0)
    goto fail_free;
  tw_bucket_writers_init(&d->state_w, d->participant, TW_TOPIC_STATE);
  if ((rc = endpoint(d->participant, TW_TOPIC_TRUTH, TW_ROLE_WRITER, &d->truth_w, err, errlen)) != 0 ||
      (rc = endpoint(d->participant, TW_TOPIC_COMMAND, TW_ROLE_READER, &d->cmd_r, err, errlen)) != 0)
    goto fail_participant;
  *out = d;
  return 0;
fail_participant:
  tw_dds_participant_delete(d->participant);
fail_free:
  free(d);
  return rc;
}

void twp_dds_close(twp_dds *d)
{
  if (d == NULL)
    return;
  dds_sleepfor(TWP_DDS_LINGER_NS);
  tw_dds_participant_delete(d->participant);
  free(d);
}

int twp_dds_write_state(twp_dds *d, const tiltwin_ChassisState *st)
{
  dds_entity_t wr = tw_bucket_writer(&d->state_w, st->vehicle_id);
  return wr < 0 || dds_write_ts(wr, st, (dds_time_t)st->t_ns) < 0 ? TWB_EDDS : 0;
}

int twp_dds_write_truth(twp_dds *d, const tiltwin_PlantTruth *tr)
{
  return dds_write_ts(d->truth_w, tr, (dds_time_t)tr->t_ns) < 0 ? TWB_EDDS : 0;
}

int twp_dds_dispose(twp_dds *d, uint32_t vehicle_id)
{
  tiltwin_ChassisState st = {.vehicle_id = vehicle_id};
  tiltwin_PlantTruth tr = {.vehicle_id = vehicle_id};
  dds_entity_t wr = tw_bucket_writer(&d->state_w, vehicle_id);
  dds_return_t rc = wr < 0 ? wr : dds_dispose(wr, &st);
  if (rc == DDS_RETCODE_OK)
    rc = dds_dispose(d->truth_w, &tr);
  tw_bucket_writers_flush(&d->state_w); /* out now, not in a batch that an exit may drop */
  dds_write_flush(d->truth_w);
  return rc < 0 ? TWB_EDDS : 0;
}

int twp_dds_take_command(twp_dds *d, tiltwin_ActuatorCommand *cmd, char *err, size_t errlen)
{
  void *samples[1] = {cmd};
  dds_sample_info_t info;
  for (;;) {
    dds_return_t n = dds_take(d->cmd_r, samples, &info, 1, 1);
    if (n < 0) {
      snprintf(err, errlen, "reading ActuatorCommand failed: %s", dds_strretcode(n));
      return TWB_EDDS;
    }
    if (n == 0)
      return 0;
    if (info.valid_data)
      return 1;
  }
}
