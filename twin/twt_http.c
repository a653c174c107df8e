/* twt_http: the twin's /metrics. */
#include "twt_http.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "twb_error.h"

struct twt_http {
  twh_server *srv;
  twt_gather_fn *gather;
  void *ud;
};

static const double latency_le[] = {0.00005, 0.0001, 0.00025, 0.0005, 0.001, 0.0025,
                                    0.005,   0.01,   0.025,   0.05,   0.1,   1.0};

void twt_latency_init(twh_hist *h)
{
  (void)twh_hist_init(h, latency_le, sizeof latency_le / sizeof latency_le[0]);
}

static const double per_take_le[] = {1, 2, 4, 8, 16, 32, 64, 128, 256};

void twt_per_take_init(twh_hist *h)
{
  (void)twh_hist_init(h, per_take_le, sizeof per_take_le / sizeof per_take_le[0]);
}

/* The twin as a member of a fleet: its shard and role, its gate, and what
 * its watch sees of the other twins (docs/twin.md, "Fleets"). */
static void fleet_metrics(const twt_http_view *v, twh_buf *b)
{
  char shard[TW_SHARD_NAME_MAX];
  tw_shard_name(&v->shard, shard);
  twh_label info[2] = {{"shard", shard}, {"role", v->standby ? "standby" : "primary"}};
  twh_prom_family(b, "tiltwin_twin_info", "gauge", "The twin's shard (--shard K/N, or all) and role (--standby).");
  twh_prom_count(b, "tiltwin_twin_info", info, 2, 1);
  twh_prom_gauge(b, "tiltwin_twin_workers_warming_up",
                 "Worker threads holding their estimates back: the warm-up after the start (--warmup), or "
                 "50 ms after a stall.",
                 v->workers_warming);
  twh_prom_gauge(b, "tiltwin_twin_shard_conflicts",
                 "Other twins present that serve vehicles of this one at the same ownership strength (two "
                 "primaries or two standbys of a shard): a configuration error.",
                 v->conflicting);
  twh_prom_counter(b, "tiltwin_twin_shard_conflicts_total", "Such twins seen since the start.", v->conflicts);
  char help[160];
  snprintf(help, sizeof help,
           "Vehicle buckets (vehicle_id %% %u) no primary twin serves, as this twin sees the fleet: a shard left "
           "to its standby, or to nobody.",
           TW_SHARD_BUCKETS);
  if (v->without_primary >= 0) /* known once discovery has settled */
    twh_prom_gauge(b, "tiltwin_twin_buckets_without_primary", help, v->without_primary);
}

void twt_http_metrics(const twt_http_view *v, twh_buf *b)
{
  const twt_counters *c = &v->c;
  const char *rej = "tiltwin_twin_samples_rejected_total";
  twh_prom_counter(b, "tiltwin_twin_samples_total", "ChassisState samples offered to the engine.", c->samples);
  twh_prom_counter(b, "tiltwin_twin_estimates_total", "TwinEstimates produced.", c->estimates);
  twh_prom_family(b, rej, "counter", "Samples the twin's validator refused, by reason.");
  for (int r = 1; r < TW_VAL_COUNT; r++)
    twh_prom_count(b, rej, &(twh_label){"reason", tw_val_name((tw_val_result)r)}, 1, c->rejected_by[r]);
  twh_prom_counter(b, "tiltwin_twin_samples_skipped_total",
                   "Samples never processed (seq gaps: overwritten in the reader's cache or lost).", v->skipped);
  twh_prom_counter(b, "tiltwin_twin_model_errors_total", "Valid samples the model could not use (degenerate geometry).",
                   c->model_errors);
  twh_prom_counter(b, "tiltwin_twin_predictions_solved_total", "Tilt predictions solved (CVODE or fixed step).",
                   c->predictions);
  twh_prom_counter(b, "tiltwin_twin_predictions_rebased_total", "Estimates that re-based a still-valid prediction.",
                   c->reused);
  twh_prom_counter(b, "tiltwin_twin_rest_shortcuts_total",
                   "Estimates in stance (every wheel loaded): no prediction run.", c->rest_shortcuts);
  twh_prom_counter(b, "tiltwin_twin_estimate_write_failures_total", "TwinEstimate writes that failed.",
                   v->write_failures);
  twh_prom_counter(b, "tiltwin_twin_vehicles_evicted_total", "Vehicles forgotten after a silence.", c->evicted);
  twh_prom_gauge(b, "tiltwin_twin_vehicles", "Vehicles the twin tracks now.", (double)v->active);
  twh_prom_gauge(b, "tiltwin_twin_workers", "Worker threads (--threads).", v->workers);
  twh_prom_gauge(b, "tiltwin_twin_workers_hung",
                 "Worker threads whose loop has not come round within the estimate lease: their vehicles' "
                 "estimates come from the standby, and systemd's watchdog is not fed.",
                 v->workers_hung);
  fleet_metrics(v, b);
  twh_prom_histogram(b, "tiltwin_twin_sample_to_estimate_latency_seconds",
                     "From the take of a ChassisState from the reader to the write of its TwinEstimate.",
                     &v->latency);
  twh_prom_histogram(b, "tiltwin_twin_states_per_take",
                     "ChassisStates each take from the reader returned, up to the batch of 256: ones while the "
                     "twin keeps ahead of its fleet, full batches when it falls behind.",
                     &v->per_take);
}

/* twh_handler_fn: /metrics, and a line saying so at /. */
static void handle(void *ud, const twh_request *req, twh_response *res)
{
  twt_http *h = ud;
  if (strcmp(req->path, "/metrics") == 0) {
    twt_http_view v;
    memset(&v, 0, sizeof v);
    h->gather(h->ud, &v);
    res->content_type = TWH_PROM_CONTENT_TYPE;
    twt_http_metrics(&v, &res->body);
  } else if (strcmp(req->path, "/") == 0) {
    twh_buf_puts(&res->body, "tiltwin-twin: metrics at /metrics (docs/http.md)\n");
  } else {
    res->status = 404;
    twh_buf_puts(&res->body, "not found: the twin serves /metrics\n");
  }
}

int twt_http_start(const twh_config *srv, twt_gather_fn *gather, void *ud, twt_http **out, char *err,
                   size_t errlen)
{
  twt_http *h = calloc(1, sizeof *h);
  if (h == NULL)
    return TWB_ENOMEM;
  h->gather = gather;
  h->ud = ud;
  twh_config c = *srv;
  c.handler = handle;
  c.ud = h;
  int rc = twh_server_start(&c, &h->srv, err, errlen);
  if (rc != 0) {
    free(h);
    return rc;
  }
  *out = h;
  return 0;
}

const twh_server *twt_http_server(const twt_http *h)
{
  return h->srv;
}

void twt_http_stop(twt_http *h)
{
  if (h == NULL)
    return;
  twh_server_stop(h->srv);
  free(h);
}
