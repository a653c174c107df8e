#!/bin/sh
# System test: the twin with two worker threads (--threads 2, vehicles split
# by id) on the demo's fleet of three in one plant process: vehicle 1 hits
# the paper's obstacle and recovers, vehicle 2 tips over on a side slope
# (steering commands), vehicle 3 idles. Every vehicle gets its estimates
# from its own worker; a TIP_IMMINENT for vehicle 2 is active when its CoM
# crosses the tilt axis, raised 0.2 to 2 s before (lib.sh); no vehicle goes
# STALE_TWIN; the twin skips at most 5 %.
. "$(dirname "$0")/lib.sh"

D=$SYS_SRC/config/scenarios/demo
SYS_TWIN_ARGS="--threads 2"
start_twin_monitor
sys_start fleet.plant "$SYS_PLANT" run "$D/obstacle.json" "$D/slope.json" "$D/idle.json" $DDS --realtime \
  --log "$WORK/fleet.plant.jsonl"
proc_wait "$PROC_LAST" 90 || fail "plant fleet failed (status $?)"
sleep 0.5
stop_twin_monitor
for v in 1 2 3; do
  n=$(grep -c "\"topic\":\"estimate\",[^}]*\"vehicle\":$v," "$WORK/rec.jsonl")
  [ "$n" -ge 100 ] || fail "vehicle $v: only $n estimates"
  echo "vehicle $v: $n estimates"
done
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
