/* twmon_metrics: tiltwin-monitor's /metrics, the Prometheus text exposition
 * of one snapshot (names and units: docs/http.md). A vehicle the core has
 * forgotten is in no snapshot, so it leaves the metrics with it. */
#include <stdio.h>

#include "twmon_http_internal.h"
#include "tw_validate.h"

/* What each per-vehicle gauge shows of a row. */
typedef struct gauge {
  const char *name;
  const char *help;
  size_t offset; /* of the double in twmon_row */
} gauge;

#define ROW_FIELD(f) offsetof(twmon_row, f)

static const gauge vehicle_gauges[] = {
  {"tiltwin_vehicle_tilt_radians", "Measured tilt about the twin's critical tip axis (0 level).", ROW_FIELD(tilt)},
  {"tiltwin_vehicle_tilt_rate_radians_per_second", "Measured tilt rate about that axis.", ROW_FIELD(tilt_rate)},
  {"tiltwin_vehicle_static_margin_meters", "Static stability margin of the twin's last estimate.",
   ROW_FIELD(static_margin)},
  {"tiltwin_vehicle_dynamic_energy_margin_joules", "Dynamic energy stability margin of the last estimate.",
   ROW_FIELD(dem)},
  {"tiltwin_vehicle_force_angle_newton_meters", "Force-angle stability measure of the last estimate.",
   ROW_FIELD(fa)},
  {"tiltwin_vehicle_time_to_tip_seconds",
   "Time until the predicted tip-over, from the last estimate's data time; NaN when none is predicted.",
   ROW_FIELD(time_to_tip)},
  {"tiltwin_vehicle_twin_lag_seconds",
   "Data time of the last accepted state less that of the last accepted estimate: how far the twin is behind "
   "the vehicle (STALE_TWIN beyond the monitor's stale_twin); NaN before both.",
   ROW_FIELD(twin_lag)},
};

static double field(const twmon_row *r, size_t offset)
{
  return *(const double *)((const char *)r + offset);
}

static void per_vehicle(const twmon_snapshot *s, twh_buf *b)
{
  char id[16];
  for (size_t g = 0; g < sizeof vehicle_gauges / sizeof vehicle_gauges[0]; g++) {
    twh_prom_family(b, vehicle_gauges[g].name, "gauge", vehicle_gauges[g].help);
    for (size_t i = 0; i < s->n; i++) {
      snprintf(id, sizeof id, "%u", s->rows[i].id);
      twh_prom_sample(b, vehicle_gauges[g].name, &(twh_label){"vehicle", id}, 1,
                      field(&s->rows[i], vehicle_gauges[g].offset));
    }
  }
  twh_prom_family(b, "tiltwin_vehicle_data_age_seconds", "gauge",
                  "Time since the monitor last accepted a sample of the vehicle from the source "
                  "(plant: ChassisState, twin: TwinEstimate); NaN before the first.");
  for (size_t i = 0; i < s->n; i++) {
    snprintf(id, sizeof id, "%u", s->rows[i].id);
    twh_label l[2] = {{"vehicle", id}, {"source", "plant"}};
    twh_prom_sample(b, "tiltwin_vehicle_data_age_seconds", l, 2, s->rows[i].state_age);
    l[1].value = "twin";
    twh_prom_sample(b, "tiltwin_vehicle_data_age_seconds", l, 2, s->rows[i].est_age);
  }
  twh_prom_family(b, "tiltwin_alert_active", "gauge", "1 while the vehicle's alert of that kind is active, else 0.");
  for (size_t i = 0; i < s->n; i++) {
    snprintf(id, sizeof id, "%u", s->rows[i].id);
    for (int k = 0; k < TWMON_NKINDS; k++) {
      twh_label l[2] = {{"vehicle", id}, {"kind", twmon_kind_name(k)}};
      twh_prom_count(b, "tiltwin_alert_active", l, 2, s->rows[i].active[k]);
    }
  }
}

/* One family with one sample per alert kind. */
static void by_kind(twh_buf *b, const char *name, const char *type, const char *help, const uint64_t *v)
{
  twh_prom_family(b, name, type, help);
  for (int k = 0; k < TWMON_NKINDS; k++)
    twh_prom_count(b, name, &(twh_label){"kind", twmon_kind_name(k)}, 1, v[k]);
}

static void rejected(twh_buf *b, const twmon_stats *st)
{
  const char *name = "tiltwin_monitor_samples_rejected_total";
  twh_prom_family(b, name, "counter", "Samples the monitor's validator refused, by topic and reason.");
  for (int r = 1; r < TW_VAL_COUNT; r++) {
    twh_label l[2] = {{"topic", "ChassisState"}, {"reason", tw_val_name((tw_val_result)r)}};
    twh_prom_count(b, name, l, 2, st->states_rejected[r]);
    l[0].value = "TwinEstimate";
    twh_prom_count(b, name, l, 2, st->estimates_rejected[r]);
  }
}

static void totals(const twmon_web_snap *w, twh_buf *b)
{
  const twmon_stats *st = &w->s.st;
  uint64_t active[TWMON_NKINDS];
  char mid[16];
  snprintf(mid, sizeof mid, "%u", w->s.monitor_id);
  char shard[TW_SHARD_NAME_MAX];
  tw_shard_name(&w->s.shard, shard);
  twh_label info[2] = {{"monitor_id", mid}, {"shard", shard}};
  twh_prom_family(b, "tiltwin_monitor_info", "gauge",
                  "The monitor's id (--monitor-id) and the vehicles it monitors (--shard K/N, or all).");
  twh_prom_count(b, "tiltwin_monitor_info", info, 2, 1);
  twh_prom_gauge(b, "tiltwin_monitor_vehicles", "Vehicles the monitor knows now.", (double)w->s.n);
  for (int k = 0; k < TWMON_NKINDS; k++)
    active[k] = w->s.active[k];
  by_kind(b, "tiltwin_alerts_active", "gauge", "Active alerts, by kind, over all vehicles.", active);
  by_kind(b, "tiltwin_alerts_raised_total", "counter", "Alerts raised, by kind.", st->raised);
  by_kind(b, "tiltwin_alerts_cleared_total", "counter", "Alerts cleared, by kind.", st->cleared);
  twh_prom_family(b, "tiltwin_monitor_samples_total", "counter", "Samples the monitor accepted, by topic.");
  twh_prom_count(b, "tiltwin_monitor_samples_total", &(twh_label){"topic", "ChassisState"}, 1, st->states);
  twh_prom_count(b, "tiltwin_monitor_samples_total", &(twh_label){"topic", "TwinEstimate"}, 1, st->estimates);
  rejected(b, st);
  twh_prom_counter(b, "tiltwin_monitor_estimates_after_leave_total", "Estimates of vehicles that had left: ignored.",
                   st->estimates_after_leave);
  twh_prom_counter(b, "tiltwin_monitor_samples_outside_shard_total",
                   "Samples of vehicles outside the monitored shard (--shard): ignored.", st->outside_shard);
  twh_prom_counter(b, "tiltwin_monitor_plant_restarts_total", "Plant restarts seen (seq back to 1, time going back).",
                   st->plant_restarts);
  twh_prom_counter(b, "tiltwin_monitor_twin_handovers_total",
                   "Vehicles whose estimates came from another twin writer than before (standby or primary "
                   "taking over).",
                   st->twin_handovers);
  twh_prom_counter(b, "tiltwin_monitor_handover_repeats_total",
                   "Estimates of the state a vehicle's last estimate answered, from the other twin of its shard "
                   "at a handover: ignored.",
                   st->handover_repeats);
  twh_prom_counter(b, "tiltwin_monitor_vehicles_evicted_total", "Vehicles forgotten after a silence.", st->evicted);
  twh_prom_counter(b, "tiltwin_monitor_ground_impacts_total", "Ground impacts seen: the tilt residual restarted.",
                   st->impacts);
  twh_prom_counter(b, "tiltwin_monitor_alert_record_failures_total", "Alert events the log refused (retried).",
                   st->emit_failures);
  twh_prom_gauge(b, "tiltwin_alert_log_records", "Records in the alert log file.", (double)w->rec.log_records);
  twh_prom_gauge(b, "tiltwin_alert_log_bytes", "Size of the alert log file.", (double)w->rec.log_bytes);
  twh_prom_counter(b, "tiltwin_alert_log_compactions_total", "Compactions of the alert log since start.",
                   w->rec.compactions);
}

void twmon__metrics(const twmon_web_snap *w, twh_buf *b)
{
  per_vehicle(&w->s, b);
  totals(w, b);
  twh_prom_histogram(b, "tiltwin_alert_log_fsync_seconds",
                     "Time of the alert log's fsync per group commit (events of one processing pass).", &w->fsync);
  twh_prom_histogram(b, "tiltwin_state_to_alert_latency_seconds",
                     "From the take of the sample that raised an alert to its publication (after the fsync).",
                     &w->latency);
}
