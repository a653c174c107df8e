#!/bin/sh
# System test: the twin with two worker threads (--threads 2, vehicles split
# by id) on the demo's fleet of three in one plant process: vehicle 1 hits
# the paper's obstacle and recovers, vehicle 2 tips over on a side slope
# (steering commands), vehicle 3 idles. Every vehicle gets its estimates
# from its own worker; a TIP_IMMINENT for vehicle 2 is active when its CoM
# crosses the tilt axis, raised 0.2 to 2 s before (lib.sh); no vehicle goes
# STALE_TWIN; the twin skips at most 5 %. Its /metrics, scraped all along
# (its HTTP threads read what the workers and the main thread write: the
# TSan build runs this test), says two workers, none hung, and the
# estimates its counter line at exit gives, but for the few in flight.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/http_lib.sh"

D=$SYS_SRC/config/scenarios/demo
SYS_TWIN_ARGS="--threads 2 --http 127.0.0.1:0"
start_twin_monitor
http_url TWIN_URL "$WORK/twin.err"
sys_start fleet.plant "$SYS_PLANT" run "$D/obstacle.json" "$D/slope.json" "$D/idle.json" $DDS --realtime \
  --log "$WORK/fleet.plant.jsonl"
PLANT=$PROC_LAST
scrapes=0
while proc_alive "$PLANT"; do
  curl -s --max-time 2 "$TWIN_URL/metrics" >"$WORK/twin.metrics.new" && mv "$WORK/twin.metrics.new" "$WORK/twin.metrics" &&
    scrapes=$((scrapes + 1))
  sleep 0.1
done
proc_wait "$PLANT" 90 || fail "plant fleet failed (status $?)"
metric() { sed -n "s/^$1 \([0-9]*\)\$/\1/p" "$WORK/twin.metrics"; }
# idle after the run, both workers come round every 50 ms: a scrape within
# 3 s says so (a loaded machine can hold one back past the 0.2 s lease)
settled() {
  curl -s --max-time 2 "$TWIN_URL/metrics" >"$WORK/twin.metrics" &&
    [ "$(metric tiltwin_twin_workers)" = 2 ] && [ "$(metric tiltwin_twin_workers_hung)" = 0 ]
}
wait_until 3 settled || fail "the twin's /metrics after the run does not say 2 workers, none hung: $(grep workers "$WORK/twin.metrics")"
echo "twin /metrics: $scrapes scrapes during the run; after it $(metric tiltwin_twin_workers) workers," \
  "$(metric tiltwin_twin_workers_hung) hung, $(metric tiltwin_twin_estimates_total) estimates"
[ "$scrapes" -ge 10 ] || fail "only $scrapes scrapes of the twin's /metrics during the run"
sleep 0.5
stop_twin_monitor
for v in 1 2 3; do
  n=$(grep -c "\"topic\":\"estimate\",[^}]*\"vehicle\":$v," "$WORK/rec.jsonl")
  [ "$n" -ge 100 ] || fail "vehicle $v: only $n estimates"
  echo "vehicle $v: $n estimates"
done
# /metrics after the run counted what the twin's own last counter line says,
# but for the last states still on their way at the scrape (a few)
est=$(metric tiltwin_twin_estimates_total)
get_counter final "$WORK/twin.err" estimates
[ "${est:-0}" -le "$final" ] && [ "$((${est:-0} + 30))" -ge "$final" ] ||
  fail "the twin's /metrics counted ${est:-no} estimates after the run, its counter line at exit $final"
twin=$(tail -n 1 "$WORK/twin.err")
echo "twin: $twin"
# a loaded machine can delay a worker past a vehicle's next sample (keep-last
# 1 overwrites it; the twin estimates the newest): allow 5 % of the samples
# (1.5 % seen under the sanitizers beside other tests on two cores); what
# must not happen, a vehicle without estimates for the stale limit, is the
# STALE_TWIN check below
get_counter samples "$WORK/twin.err" samples
get_counter skipped "$WORK/twin.err" skipped
[ "$((skipped * 20))" -le "$samples" ] || fail "the twin skipped $skipped of $samples samples, more than 5 %"
N=$(count_alerts "$WORK/mon.out" --kind STALE_TWIN --state RAISED)
[ "$N" -eq 0 ] || fail "$N STALE_TWIN alerts"
"$SYS_CHECK" lead "$WORK/fleet.plant.jsonl" "$WORK/mon.out" 2 "$LEAD_MIN_S" "$LEAD_MAX_S" ||
  fail "no TIP_IMMINENT for vehicle 2 active when the CoM crossed the tilt axis with a lead time of $LEAD_MIN_S..$LEAD_MAX_S s"
echo "PASS"
