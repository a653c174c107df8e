/* lg_send: the recorded states written at their due times (lg_send.h). */
#include "lg_send.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#define SLEEP_MIN_NS 20000 /* closer than this to a due time: write now */

int64_t lg_mono_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

void lg_sleep_until(int64_t t_ns, const volatile sig_atomic_t *stop)
{
  struct timespec ts = {(time_t)(t_ns / 1000000000LL), (long)(t_ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !*stop)
    ;
}

/* The phase of vehicle v of n within a period: staggered one by one, or
 * with gateways by groups of s->gateway, a group's vehicles all at once. */
static int64_t phase_ns(const lg_sender *s, uint32_t v, uint32_t n)
{
  if (s->gateway == 0)
    return (int64_t)v * s->period_ns / n;
  uint32_t groups = (n + s->gateway - 1) / s->gateway;
  return (int64_t)(v / s->gateway) * s->period_ns / groups;
}

void lg_send_one(lg_sender *s, lg_slot *sl, _Atomic int64_t *wt, uint32_t id, uint32_t v, uint32_t n, uint64_t k)
{
  tiltwin_ChassisState st = s->rec->state[((size_t)v * s->rec->n / n + k) % s->rec->n];
  int64_t offset = (int64_t)k * s->period_ns + phase_ns(s, v, n), due = s->t0_mono + offset, now;
  dds_entity_t wr = tw_bucket_writer(s->bw, id);
  if (due - lg_mono_ns() > SLEEP_MIN_NS)
    lg_sleep_until(due, s->stop);
  st.vehicle_id = id;
  st.seq = k + 1;
  st.t_ns = s->t0_data + offset;
  if (sl != NULL)
    atomic_store(&sl->seq, 0);
  now = lg_mono_ns();
  if (sl != NULL) {
    atomic_store(&sl->t, now);
    atomic_store(&sl->seq, st.seq);
  }
  if (wt != NULL)
    atomic_store(wt, now);
  if (wr < 0 || dds_write(wr, &st) != DDS_RETCODE_OK)
    s->write_errors++;
  else
    s->sent++;
  if (s->gateway > 0 && ((v + 1) % s->gateway == 0 || v + 1 == n) && wr >= 0)
    dds_write_flush(wr);
  if (now - due > s->late_max_ns)
    s->late_max_ns = now - due;
  s->late += now - due > s->period_ns;
}

void lg_sender_start(lg_sender *s, tw_bucket_writers *bw, uint32_t gateway, const lg_record *rec, double rate_hz,
                     const volatile sig_atomic_t *stop)
{
  memset(s, 0, sizeof *s);
  s->bw = bw;
  s->gateway = gateway;
  s->rec = rec;
  s->stop = stop;
  s->period_ns = (int64_t)llround(1e9 / rate_hz);
  s->t0_mono = lg_mono_ns() + DDS_MSECS(10);
  s->t0_data = dds_time() + DDS_MSECS(10);
}
