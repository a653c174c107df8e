/* lg_send: tw_loadgen's sender. Writes the recorded states at their due
 * times, vehicle after vehicle (staggered phases) or a gateway's group at
 * once and flushed together, and keeps each write's time for the latency. */
#ifndef LG_SEND_H
#define LG_SEND_H

#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>

#include "lg_record.h"
#include "tw_shard.h"

/* Write time of one state, readable from the listener thread (a seqlock:
 * seq 0 while the slot is being rewritten). */
typedef struct lg_slot {
  _Atomic uint64_t seq;
  _Atomic int64_t t; /* ns, CLOCK_MONOTONIC just before dds_write */
} lg_slot;

typedef struct lg_sender {
  tw_bucket_writers *bw; /* the vehicles' writers, by bucket */
  uint32_t gateway;      /* vehicles per batch, 0: none */
  const lg_record *rec;
  int64_t period_ns;     /* ns between two samples of one vehicle */
  int64_t t0_mono;       /* ns, CLOCK_MONOTONIC of cycle 0, vehicle 0 */
  int64_t t0_data;       /* ns, data time (t_ns) of the same instant */
  const volatile sig_atomic_t *stop; /* set by a signal: sleeps end early */
  uint64_t sent, write_errors, late;
  int64_t late_max_ns;   /* worst lateness of a write behind its due time */
} lg_sender;

/* ns, CLOCK_MONOTONIC. */
int64_t lg_mono_ns(void);

/* Sleeps until CLOCK_MONOTONIC t_ns, or until *stop is set. */
void lg_sleep_until(int64_t t_ns, const volatile sig_atomic_t *stop);

/* A sender of rec's states through bw's writers at rate_hz per vehicle,
 * gateway vehicles a batch (0: one by one), cycle 0 starting 10 ms from
 * now. Counters zeroed. */
void lg_sender_start(lg_sender *s, tw_bucket_writers *bw, uint32_t gateway, const lg_record *rec, double rate_hz,
                     const volatile sig_atomic_t *stop);

/* Writes sample k (seq k+1) of the vehicle of index v of n, id `id`, at its
 * due time, after recording the write time in *sl (fleet mode) or *wt
 * (alert mode) when not NULL; the last of a gateway's group flushes the
 * batch (its vehicles share the writer: lg_ids). Counts sent, failed and
 * late writes. */
void lg_send_one(lg_sender *s, lg_slot *sl, _Atomic int64_t *wt, uint32_t id, uint32_t v, uint32_t n, uint64_t k);

#endif
