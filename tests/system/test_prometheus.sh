#!/bin/sh
# System test: a real Prometheus scrapes the real twin and monitor (--http)
# every 250 ms during slope_tipover, with the shipped alert rules
# (config/prometheus/tiltwin-rules.yml). Through Prometheus' HTTP API: both
# targets are up, the tipping vehicle's tiltwin_alert_active{kind=
# "TIP_IMMINENT"} became 1, the rule's TiltwinTipImminent alert fired
# (ALERTS), the twin's estimates were counted, the twin is the primary of
# every vehicle with no bucket left without one and no conflict. promtool check metrics passes
# on both live expositions, and the vehicle is gone from the monitor's
# metrics once it left the fleet.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/http_lib.sh"

SYS_TWIN_ARGS="--http 127.0.0.1:0" start_twin_monitor --http 127.0.0.1:0
http_url MON_URL "$WORK/mon.err"
http_url TWIN_URL "$WORK/twin.err"

# The shipped rules; the test's own targets and a scrape fast enough for an
# alert that is active for a second or two.
cat >"$WORK/prometheus.yml" <<CFG
global:
  scrape_interval: 250ms
  scrape_timeout: 250ms
  evaluation_interval: 250ms
rule_files:
  - $SYS_SRC/config/prometheus/tiltwin-rules.yml
scrape_configs:
  - job_name: tiltwin-twin
    static_configs: [{targets: ["${TWIN_URL#http://}"]}]
  - job_name: tiltwin-monitor
    static_configs: [{targets: ["${MON_URL#http://}"]}]
CFG
promtool check config "$WORK/prometheus.yml" >"$WORK/promtool-config.out" 2>&1 ||
  fail "promtool check config: $(cat "$WORK/promtool-config.out")"
prom_start "$WORK/prometheus.yml"
wait_until 10 prom_is 'sum(up{job=~"tiltwin-.*"})' 2 || fail "Prometheus does not see both targets up"

run_plant tip "$SCEN/slope_tipover.json"
grep -q "1 tipped over" "$WORK/tip.plant.err" || fail "the plant did not tip over: $(cat "$WORK/tip.plant.err")"

# What the scrapes recorded (a sample or two may still be on the way).
ACTIVE='max(max_over_time(tiltwin_alert_active{kind="TIP_IMMINENT"}[5m]))'
FIRED='max(max_over_time(ALERTS{alertname="TiltwinTipImminent",alertstate="firing"}[5m]))'
wait_until 5 prom_is "$ACTIVE" 1 || fail "tiltwin_alert_active{kind=\"TIP_IMMINENT\"} never 1 in Prometheus ($(prom_value "$ACTIVE"))"
wait_until 5 prom_is "$FIRED" 1 || fail "the TiltwinTipImminent rule never fired ($(prom_value "$FIRED"))"
VEH=$(curl -s -G "$PROM_URL/api/v1/query" \
  --data-urlencode 'query=max_over_time(tiltwin_alert_active{kind="TIP_IMMINENT"}[5m]) == 1' |
  sed -n 's/.*"vehicle":"\([0-9]*\)".*/\1/p')
[ -n "$VEH" ] || fail "no vehicle label on the TIP_IMMINENT series"
EST=$(prom_value 'max(tiltwin_twin_estimates_total)')
ge "${EST:-0}" 100 || fail "Prometheus has ${EST:-no} twin estimates"
# A lone twin as a fleet sees it: the primary of every vehicle, no bucket
# without a primary, no other twin in its way.
ROLE='max(tiltwin_twin_info{shard="all",role="primary"})'
FLEET='max(tiltwin_twin_buckets_without_primary) + max(tiltwin_twin_shard_conflicts) + max(tiltwin_twin_workers_warming_up)'
prom_is "$ROLE" 1 || fail "no tiltwin_twin_info{shard=\"all\",role=\"primary\"} 1 in Prometheus ($(prom_value "$ROLE"))"
prom_is "$FLEET" 0 || fail "the lone twin's buckets without a primary, conflicts and warming workers add up to $(prom_value "$FLEET"), not 0"
# One vehicle at 100 Hz: the twin's takes return one state, now and then
# two (the histogram's count is the takes, its sum the states; each ratio in
# one query, so both sides come from the same scrape).
TAKES=$(prom_value 'max(tiltwin_twin_states_per_take_count)')
MEAN=$(prom_value 'max(tiltwin_twin_states_per_take_sum) / max(tiltwin_twin_states_per_take_count)')
SMALL=$(prom_value 'max(tiltwin_twin_states_per_take_bucket{le="2"}) / max(tiltwin_twin_states_per_take_count)')
ge "${TAKES:-0}" 100 || fail "Prometheus has ${TAKES:-no} twin takes"
ge "${MEAN:-0}" 1 && ge 1.5 "$MEAN" || fail "the twin's takes returned ${MEAN:-no} states each on average (1 to 1.5)"
ge "${SMALL:-0}" 0.9 && ge 1 "$SMALL" || fail "a share ${SMALL:-none} of the twin's takes returned one or two states (0.9 to 1)"

for who in mon twin; do
  eval "url=\$$(echo "$who" | tr a-z A-Z)_URL"
  curl -s --max-time 5 "$url/metrics" >"$WORK/$who.metrics" || fail "no /metrics from the $who"
  promtool check metrics <"$WORK/$who.metrics" >"$WORK/$who.promtool" 2>&1 ||
    fail "promtool check metrics on the $who's exposition: $(cat "$WORK/$who.promtool")"
done
# The run ended and the plant disposed the vehicle: it left the metrics.
wait_until 3 sh -c "! curl -s '$MON_URL/metrics' | grep -q 'vehicle=\"$VEH\"'" ||
  fail "vehicle $VEH is still in the monitor's metrics after it left the fleet"

proc_stop "$PROM_PID" || fail "prometheus exit status $?"
stop_twin_monitor
echo "PASS: vehicle $VEH's TIP_IMMINENT in Prometheus, TiltwinTipImminent fired, $EST estimates counted, $TAKES takes of $MEAN states on average"
