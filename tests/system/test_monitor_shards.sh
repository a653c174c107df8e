#!/bin/sh
# System test: the monitor sharded as the twins are (docs/twin.md "Fleets"):
# the demo's fleet of three in one plant process (vehicle 1 hits the
# paper's obstacle and recovers, 2 tips over on a side slope, 3 idles);
# twins --shard 0/2 (vehicle 2) and 1/2 (1 and 3); monitors --shard 0/2
# (--monitor-id 10) and 1/2 (11). Each monitor knows its shard's vehicles
# alone (its /metrics, scraped during the run, and its alerts); vehicle 2's
# TIP_IMMINENT comes from monitor 10, active when its CoM crosses the tilt
# axis with the usual lead; no STALE_TWIN at either (each reads the
# estimates of its own shard's twin, in that shard's partitions: no
# sample of another shard's vehicle reaches either monitor); a
# recorder of every vehicle still gets every vehicle's estimates. A monitor
# shard without its twins says so, and says when one comes.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/http_lib.sh"

D=$SCEN/demo
sys_start rec "$SYS_REC" $DDS --out "$WORK/rec.jsonl"
REC_PID=$PROC_LAST
sys_start mon0 "$SYS_MON" $DDS --json --no-view --log "$WORK/alerts0.jsonl" --shard 0/2 --monitor-id 10 \
  --http 127.0.0.1:0
MON0=$PROC_LAST
sys_start mon1 "$SYS_MON" $DDS --json --no-view --log "$WORK/alerts1.jsonl" --shard 1/2 --monitor-id 11 \
  --http 127.0.0.1:0
MON1=$PROC_LAST
sys_start twin0 "$SYS_TWIN" $DDS --shard 0/2
TWIN0=$PROC_LAST
sys_start twin1 "$SYS_TWIN" $DDS --shard 1/2
TWIN1=$PROC_LAST
for k in 0 1; do
  wait_until 5 grep -q "alert ids continue" "$WORK/mon$k.err" || fail "monitor $k did not start"
  grep -q "shard $k/2: the vehicles with vehicle_id % 120 % 2 == $k" "$WORK/mon$k.err" ||
    fail "monitor $k did not say which vehicles it monitors"
done
http_url URL0 "$WORK/mon0.err"
http_url URL1 "$WORK/mon1.err"
sleep 0.5

sys_start fleet.plant "$SYS_PLANT" run "$D/obstacle.json" "$D/slope.json" "$D/idle.json" $DDS --realtime \
  --log "$WORK/fleet.plant.jsonl"
PLANT=$PROC_LAST
# the vehicles each monitor knows, every 0.2 s of the run: "K N" lines
while proc_alive "$PLANT"; do
  for k in 0 1; do
    eval "url=\$URL$k"
    n=$(curl -s --max-time 2 "$url/metrics" | sed -n 's/^tiltwin_monitor_vehicles \([0-9]*\)$/\1/p')
    [ -n "$n" ] && echo "$k $n" >>"$WORK/vehicles.txt"
  done
  sleep 0.2
done
proc_wait "$PLANT" 90 || fail "plant fleet failed (status $?)"
info0=$(curl -s --max-time 2 "$URL0/metrics" | grep '^tiltwin_monitor_info{')
outside() { curl -s --max-time 2 "$1/metrics" | sed -n 's/^tiltwin_monitor_samples_outside_shard_total \([0-9]*\)$/\1/p'; }
out0=$(outside "$URL0") out1=$(outside "$URL1")
sleep 0.5
proc_stop "$MON0" || fail "monitor 0 exit status $?"
proc_stop "$MON1" || fail "monitor 1 exit status $?"
proc_stop "$TWIN0" || fail "twin 0 exit status $?"
proc_stop "$TWIN1" || fail "twin 1 exit status $?"
proc_stop "$REC_PID"

most() { awk -v k="$1" '$1 == k && $2 > m { m = $2 } END { print m + 0 }' "$WORK/vehicles.txt"; }
scrapes=$(wc -l <"$WORK/vehicles.txt")
echo "monitor 0 knew at most $(most 0) vehicles, monitor 1 $(most 1) ($scrapes scrapes); $info0"
[ "$scrapes" -ge 20 ] || fail "only $scrapes scrapes of the monitors' /metrics"
[ "$(most 0)" = 1 ] && [ "$(most 1)" = 2 ] || fail "the monitors did not know 1 and 2 vehicles"
[ "$info0" = 'tiltwin_monitor_info{monitor_id="10",shard="0/2"} 1' ] || fail "monitor 0's info line"
# the partitions kept every other vehicle's samples away (none reached the core to be ignored)
[ "$out0" = 0 ] && [ "$out1" = 0 ] || fail "samples outside their shard reached the monitors: '$out0', '$out1'"
for v in 1 3; do
  n=$(count_alerts "$WORK/mon0.out" --vehicle $v)
  [ "$n" = 0 ] || fail "monitor 0 (shard 0/2) raised $n alert events for vehicle $v of shard 1/2"
done
n=$(count_alerts "$WORK/mon1.out" --vehicle 2)
[ "$n" = 0 ] || fail "monitor 1 (shard 1/2) raised $n alert events for vehicle 2 of shard 0/2"
for k in 0 1; do
  n=$(count_alerts "$WORK/mon$k.out" --kind STALE_TWIN --state RAISED)
  [ "$n" = 0 ] || fail "monitor $k raised $n STALE_TWIN alerts"
done
grep '"kind":"TIP_IMMINENT"' "$WORK/mon0.out" | grep -q '"monitor_id":10' ||
  fail "no TIP_IMMINENT of monitor 10 for vehicle 2"
"$SYS_CHECK" lead "$WORK/fleet.plant.jsonl" "$WORK/mon0.out" 2 "$LEAD_MIN_S" "$LEAD_MAX_S" ||
  fail "no TIP_IMMINENT for vehicle 2 active when the CoM crossed the tilt axis with a lead time of $LEAD_MIN_S..$LEAD_MAX_S s"
for v in 1 2 3; do
  n=$(grep -c "\"topic\":\"estimate\",[^}]*\"vehicle\":$v," "$WORK/rec.jsonl")
  echo "vehicle $v: $n estimates recorded"
  [ "$n" -ge 100 ] || fail "the recorder of every vehicle got only $n estimates of vehicle $v"
done

# A monitor shard whose twins are missing says so (2 s after the states
# came), and says when one writes again.
sys_start mon2 "$SYS_MON" $DDS --no-view --log "$WORK/alerts2.jsonl" --shard 1/2 --monitor-id 12
MON2=$PROC_LAST
wait_until 5 grep -q "alert ids continue" "$WORK/mon2.err" || fail "monitor 12 did not start"
sys_start idle.plant "$SYS_PLANT" run "$SCEN/idle_flat.json" $DDS --realtime --duration 8
PLANT=$PROC_LAST
wait_until 5 grep -q "plants write the states of shard 1/2 but no twin writes its estimates" "$WORK/mon2.err" ||
  fail "monitor 12 did not say that no twin of shard 1/2 runs"
sys_start twin1b "$SYS_TWIN" $DDS --shard 1/2
TWIN1=$PROC_LAST
wait_until 3 grep -q "a twin writes the estimates again" "$WORK/mon2.err" ||
  fail "monitor 12 did not say that a twin of its shard writes again"
grep "no twin writes\|writes the estimates again" "$WORK/mon2.err"
proc_stop "$PLANT"
proc_stop "$TWIN1" || fail "twin 1 (again) exit status $?"
proc_stop "$MON2" || fail "monitor 12 exit status $?"
echo "PASS"
