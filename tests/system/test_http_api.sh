#!/bin/sh
# System test: the monitor's JSON API and event stream (docs/http.md) during
# slope_tipover: the stream sends 5 to 15 fleet events a second (snapshots
# at 10 Hz); while the vehicle runs /api/vehicles lists it and
# /api/vehicles/1 has its tilt history; after the run /api/alerts has its
# TIP_IMMINENT raise, the kind and state filters hold, since= the last id
# gives nothing, the vehicle's page says it left the fleet; bad ids and
# queries get 400, an unknown vehicle 404, HEAD an empty 200.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/http_lib.sh"

start_twin_monitor --http 127.0.0.1:0
http_url URL "$WORK/mon.err"
curl -s -N --max-time 3 "$URL/api/events" >"$WORK/events.txt"
n=$(grep -c '^event: fleet$' "$WORK/events.txt")
[ "$n" -ge 15 ] && [ "$n" -le 45 ] || fail "$n fleet events in 3 s (want 5 to 15 a second)"

sys_start tip.plant "$SYS_PLANT" run "$SCEN/slope_tipover.json" $DDS --realtime --log "$WORK/tip.plant.jsonl"
PLANT_PID=$PROC_LAST
wait_until 5 sh -c "curl -s '$URL/api/vehicles' | grep -q '\"id\":1,'" || fail "/api/vehicles never listed vehicle 1"
sleep 0.5
curl -s "$URL/api/vehicles/1" >"$WORK/vehicle1.json"
grep -q '^{"in_fleet":true,"vehicle":{"id":1,' "$WORK/vehicle1.json" || fail "/api/vehicles/1: $(cut -c1-200 "$WORK/vehicle1.json")"
pts=$(sed -n 's/.*"history":{"t_s":\[\([^]]*\)\].*/\1/p' "$WORK/vehicle1.json" | tr ',' '\n' | grep -c .)
[ "$pts" -ge 3 ] || fail "vehicle 1's history has $pts points after 0.5 s at 10 Hz"
# the twin keeps up with one vehicle: its estimate at most a few samples behind the newest state (one
# ahead when the monitor took an estimate before its state)
lag=$(sed -n 's/.*"twin_lag_s":\([-0-9.e]*\).*/\1/p' "$WORK/vehicle1.json")
awk -v x="$lag" 'BEGIN { exit !(x != "" && x >= -0.01 && x <= 0.1) }' ||
  fail "vehicle 1's twin_lag_s '$lag' not in [-0.01, 0.1] s"
proc_wait "$PLANT_PID" 60 || fail "the plant failed (status $?)"

curl -s "$URL/api/alerts" >"$WORK/alerts.json"
grep -q '"vehicle_id":1,"monitor_id":1,"kind":"TIP_IMMINENT","severity":"CRITICAL","state":"RAISED"' "$WORK/alerts.json" ||
  fail "/api/alerts has no TIP_IMMINENT raise of vehicle 1: $(cut -c1-300 "$WORK/alerts.json")"
curl -s "$URL/api/alerts?kind=TIP_IMMINENT&state=RAISED&vehicle=1" | tr '{' '\n' | grep '"alert_id"' >"$WORK/filtered.txt"
[ -s "$WORK/filtered.txt" ] || fail "the filters left nothing"
grep -v '"kind":"TIP_IMMINENT","severity":"CRITICAL","state":"RAISED"' "$WORK/filtered.txt" && fail "the filters let other events through"
last=$(tr '{' '\n' <"$WORK/alerts.json" | sed -n 's/^"alert_id":\([0-9]*\),.*/\1/p' | sort -n | tail -n 1)
[ "$(curl -s "$URL/api/alerts?since=$last")" = '{"alerts":[]}' ] || fail "since=$last (the last id) is not empty"
wait_until 3 sh -c "curl -s '$URL/api/vehicles/1' | grep -q '^{\"in_fleet\":false,'" || fail "vehicle 1's page does not say it left"
for q in "api/vehicles/abc:400" "api/vehicles/99999:404" "api/vehicles/1x:400" "api/alerts?since=-1:400" \
         "api/alerts?kind=BOGUS:400" "api/alerts?state=x:400" "api/alerts?vehicle=4294967296:400"; do
  code=$(http_code "$URL/${q%:*}")
  [ "$code" = "${q##*:}" ] || fail "/${q%:*} answered $code, not ${q##*:}"
done
head=$(curl -s -I --max-time 5 "$URL/metrics")
echo "$head" | grep -q '^HTTP/1.1 200' || fail "HEAD /metrics: $head"
[ -z "$(curl -s --head --max-time 5 -o - "$URL/metrics" | sed -n '/^\r$/,$p' | tail -n +2)" ] || fail "HEAD sent a body"
stop_twin_monitor
echo "PASS: $n fleet events in 3 s, $pts history points, the API's answers and filters"
