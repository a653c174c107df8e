#!/bin/sh
# System test: bad HTTP input leaves the monitor's alerts and latency
# untouched. During slope_tipover, with the monitor on --http, a hostile
# client (http_hostile.sh) holds 48 idle or half-sent connections and keeps
# sending malformed, unknown, oversized and non-GET requests, while a slow
# client reads the live view's event stream at 2 kB/s. Each bad request
# gets its status (400, 404, 405, 413, 414, 431; a request line of one
# word is closed without an answer, as libmicrohttpd does), /metrics still answers
# meanwhile, the TIP_IMMINENT is raised with its lead time (as in
# system_tipover), and every alert's state-to-alert latency stays within
# 0.1 s (the monitor's histogram; the benchmark measures 1 to 5 ms).
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/http_lib.sh"

start_twin_monitor --http 127.0.0.1:0
http_url MON_URL "$WORK/mon.err"
PORT=${MON_URL##*:}
sys_start slow curl -s -N --limit-rate 2k "$MON_URL/api/events"
SLOW_PID=$PROC_LAST
sys_start hostile bash "$SYS_SRC/tests/system/http_hostile.sh" "$PORT" 6 "$WORK/codes.txt"
HOSTILE_PID=$PROC_LAST
sleep 1
[ "$(http_code "$MON_URL/metrics")" = 200 ] || fail "/metrics does not answer beside 48 idle connections"
run_plant tip "$SCEN/slope_tipover.json"
proc_wait "$HOSTILE_PID" 20 || fail "the hostile client failed (status $?)"
[ "$(http_code "$MON_URL/metrics")" = 200 ] || fail "/metrics does not answer after the hostile client"
curl -s --max-time 5 "$MON_URL/metrics" >"$WORK/mon.metrics"
proc_stop "$SLOW_PID"
stop_twin_monitor

grep -q "1 tipped over" "$WORK/tip.plant.err" || fail "the plant did not tip over: $(cat "$WORK/tip.plant.err")"
for want in garbage:none malformed:400 version:400 unknown:404 post:405 body:413 longurl:414 headers:431; do
  name=${want%:*}
  n=$(grep -c "^$name " "$WORK/codes.txt")
  bad=$(grep "^$name " "$WORK/codes.txt" | grep -vc " ${want#*:}\$")
  [ "$n" -ge 3 ] || fail "only $n '$name' requests were answered"
  [ "$bad" -eq 0 ] || fail "$bad of $n '$name' requests did not get ${want#*:}: $(grep "^$name " "$WORK/codes.txt" | sort | uniq -c)"
done
"$SYS_CHECK" lead "$WORK/tip.plant.jsonl" "$WORK/mon.out" 1 "$LEAD_MIN_S" "$LEAD_MAX_S" ||
  fail "no TIP_IMMINENT active when the CoM crossed the tilt axis with a lead time of $LEAD_MIN_S..$LEAD_MAX_S s"
count=$(sed -n 's/^tiltwin_state_to_alert_latency_seconds_count \([0-9]*\)$/\1/p' "$WORK/mon.metrics")
within=$(sed -n 's/^tiltwin_state_to_alert_latency_seconds_bucket{le="0.1"} \([0-9]*\)$/\1/p' "$WORK/mon.metrics")
[ "${count:-0}" -ge 1 ] || fail "no alert latency observed"
[ "$within" = "$count" ] || fail "$((count - within)) of $count alerts took more than 0.1 s from state to alert"
echo "PASS: $(wc -l <"$WORK/codes.txt") bad requests answered with their codes; $count alerts, all within 0.1 s"
