/* twtp_hz: "hz": the arrival rate of one topic per vehicle, with its
 * extremes, jitter and gaps over the last --window intervals, printed every
 * second, as ros2 topic hz does. */
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "twb_cli.h"
#include "twb_error.h"
#include "twtp.h"

#define CMD TWTP_PROG " hz"
#define TAKE_BATCH 256
#define GAP_FACTOR 2.0 /* an interval longer than this many mean intervals is a gap */

typedef struct hz_opts {
  tw_dds_opts dds;
  long long vehicle; /* -1: every vehicle */
  long long window;  /* intervals kept per vehicle */
  double duration;   /* s; 0: until signalled */
} hz_opts;

typedef struct vstat {
  uint32_t vehicle_id;
  int64_t last_ns;   /* arrival of its latest sample, monotonic; 0: none yet */
  double *iv;        /* ring of the last intervals, s */
  long long n, head; /* intervals held, next slot */
} vstat;

typedef struct hz_state {
  const hz_opts *o;
  vstat *v; /* sorted by vehicle_id */
  size_t nv, cap;
} hz_state;

static int hz_option(void *user, int c)
{
  hz_opts *o = user;
  switch (c) {
  case 'v': return twb_cli_whole(CMD, "--vehicle", optarg, 0, UINT32_MAX, &o->vehicle);
  case 'w': return twb_cli_whole(CMD, "--window", optarg, 2, 1000000, &o->window);
  case 'd': return twb_cli_number(CMD, "--duration", optarg, 0.0, 1e9, &o->duration);
  default: return tw_dds_cli_option(CMD, &o->dds, c, optarg);
  }
}

/* The vehicle's statistics, inserted in order when new; NULL when out of memory. */
static vstat *vehicle(hz_state *h, uint32_t id)
{
  size_t lo = 0, hi = h->nv;
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (h->v[mid].vehicle_id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo < h->nv && h->v[lo].vehicle_id == id)
    return &h->v[lo];
  if (h->nv == h->cap) {
    size_t cap = h->cap ? 2 * h->cap : 16;
    vstat *nvs = realloc(h->v, cap * sizeof *nvs);
    if (nvs == NULL)
      return NULL;
    h->v = nvs;
    h->cap = cap;
  }
  double *iv = malloc((size_t)h->o->window * sizeof *iv);
  if (iv == NULL)
    return NULL;
  memmove(&h->v[lo + 1], &h->v[lo], (h->nv - lo) * sizeof *h->v);
  h->v[lo] = (vstat){.vehicle_id = id, .iv = iv};
  h->nv++;
  return &h->v[lo];
}

static int arrived(hz_state *h, uint32_t id, int64_t now)
{
  vstat *v = vehicle(h, id);
  if (v == NULL)
    return TWB_ENOMEM;
  if (v->last_ns != 0) {
    v->iv[v->head] = (double)(now - v->last_ns) * 1e-9;
    v->head = (v->head + 1) % h->o->window;
    if (v->n < h->o->window)
      v->n++;
  }
  v->last_ns = now;
  return 0;
}

static void print_vehicle(const vstat *v)
{
  double sum = 0, sq = 0, lo = INFINITY, hi = 0;
  long long gaps = 0;
  if (v->n == 0) {
    printf("vehicle %" PRIu32 ": no interval yet\n", v->vehicle_id);
    return;
  }
  for (long long i = 0; i < v->n; i++) {
    sum += v->iv[i];
    lo = fmin(lo, v->iv[i]);
    hi = fmax(hi, v->iv[i]);
  }
  double mean = sum / (double)v->n;
  for (long long i = 0; i < v->n; i++) {
    sq += (v->iv[i] - mean) * (v->iv[i] - mean);
    gaps += v->iv[i] > GAP_FACTOR * mean;
  }
  printf("vehicle %" PRIu32 ": rate %.3f Hz  min %.6f s  max %.6f s  std dev %.6f s  gaps %lld  window %lld\n",
         v->vehicle_id, mean > 0 ? 1.0 / mean : 0.0, lo, hi, sqrt(sq / (double)v->n), gaps, v->n);
}

static void report(const hz_state *h)
{
  for (size_t i = 0; i < h->nv; i++)
    print_vehicle(&h->v[i]);
  if (h->nv == 0)
    printf("no samples yet\n");
  fflush(stdout);
}

static int take_all(hz_state *h, dds_entity_t rd)
{
  void *samples[TAKE_BATCH] = {NULL};
  dds_sample_info_t si[TAKE_BATCH];
  int32_t n;
  int rc = 0;
  do {
    if ((n = dds_take(rd, samples, si, TAKE_BATCH, TAKE_BATCH)) < 0)
      return TWB_EDDS;
    int64_t now = twtp_mono_ns();
    for (int32_t i = 0; i < n && rc == 0; i++) {
      uint32_t id = twtp_sample_vehicle(samples[i]);
      if (si[i].valid_data && (h->o->vehicle < 0 || id == (uint32_t)h->o->vehicle))
        rc = arrived(h, id, now);
    }
    (void)dds_return_loan(rd, samples, n);
  } while (rc == 0 && n == TAKE_BATCH);
  return rc;
}

static int hz_loop(hz_state *h, dds_entity_t rd, dds_entity_t ws)
{
  int64_t t0 = twtp_mono_ns(), next = t0 + DDS_SECS(1);
  int64_t end = h->o->duration > 0 ? t0 + (int64_t)(h->o->duration * 1e9) : INT64_MAX;
  while (!twtp_stopping() && twtp_mono_ns() < end) {
    if (dds_waitset_wait(ws, NULL, 0, DDS_MSECS(50)) < 0 || take_all(h, rd) != 0)
      return TWB_EDDS;
    if (twtp_mono_ns() >= next) {
      report(h);
      next += DDS_SECS(1);
    }
  }
  printf("final:\n");
  report(h);
  return 0;
}

static int hz(const hz_opts *o, tw_topic_id id)
{
  hz_state h = {.o = o};
  dds_entity_t pp, rd, ws;
  int rc = twtp_subscribe(CMD, &o->dds, id, &pp, &rd, &ws);
  if (rc != 0)
    return rc;
  if ((rc = hz_loop(&h, rd, ws)) != 0) {
    fprintf(stderr, CMD ": reading %s failed\n", tw_topic_name(id));
    rc = 1;
  }
  tw_dds_participant_delete(pp);
  for (size_t i = 0; i < h.nv; i++)
    free(h.v[i].iv);
  free(h.v);
  return rc;
}

int twtp_cmd_hz(int argc, char **argv)
{
  static const struct option opts[] = {{"vehicle", required_argument, NULL, 'v'},
                                       {"window", required_argument, NULL, 'w'},
                                       {"duration", required_argument, NULL, 'd'},
                                       TW_DDS_LONG_OPTIONS, TWB_CLI_LONG_OPTIONS, {NULL, 0, NULL, 0}};
  hz_opts o = {.vehicle = -1, .window = 1000};
  tw_topic_id id;
  int first, rc;
  tw_dds_opts_default(&o.dds);
  if ((rc = twb_cli_parse(CMD, argc, argv, opts, twtp_usage, hz_option, &o, &first)) != 0)
    return rc == 1 ? 0 : rc;
  if (argc - first != 1) {
    fprintf(stderr, CMD ": needs exactly one TOPIC (see --help)\n");
    return TWB_CLI_BAD;
  }
  return twtp_topic_arg(argv[first], &id) == 0 ? hz(&o, id) : TWB_CLI_BAD;
}
