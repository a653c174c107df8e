#!/bin/sh
# DDS test: the twin dies and comes back. A plant process (states) and a twin
# process (estimates) feed the real tiltwin-monitor; SIGKILL the twin: every
# vehicle goes STALE_TWIN (and none STALE_PLANT) between the 0.5 s stale limit
# (less two 10 ms estimate periods) and the 1 s liveliness lease (plus 150 ms:
# this script polls every 50 ms, the monitor sweeps every 50 ms); restart it:
# within 5 s the alerts clear with their own ids.
# usage: test_mon_twin.sh MONITOR TESTPUB DOMAIN WORKDIR
set -u
MON=$1 PUB=$2 DOM=$3 WORK=$4
. "$(dirname "$0")/lib.sh"
ms() { echo $(($(date +%s%N) / 1000000)); }

# Stale limits of 0.5 s: a loaded CI machine can stall a publisher for more
# than the 0.1 / 0.2 s deadlines; the lease bound below still holds.
proc_start "$MON" --domain "$DOM" --log "$WORK/alerts.jsonl" --json --no-view --stale-plant 0.5 --stale-twin 0.5 \
  >"$WORK/mon.out" 2>"$WORK/mon.err"
M=$PROC_LAST
PUBARGS="--domain $DOM --vehicles 3 --tip-vehicle 0 --pause-vehicle 0"
proc_start "$PUB" $PUBARGS --duration 9 --topics state >"$WORK/plant.out" 2>&1
P=$PROC_LAST
proc_start "$PUB" $PUBARGS --duration 9 --topics estimate >"$WORK/twin1.out" 2>&1
T=$PROC_LAST
sleep 2
[ "$(grep -c . "$WORK/mon.out")" -eq 0 ] || fail "alerts while plant and twin run normally"

T0=$(ms)
proc_kill "$T"
wait_n 3 3 "$WORK/mon.out" '"kind":"STALE_TWIN"' '"state":"RAISED"' || fail "not every vehicle went STALE_TWIN within 3 s"
DT=$(($(ms) - T0))
DT_MIN=480  # ms: the 500 ms stale limit less two estimate periods
DT_MAX=1150 # ms: the 1000 ms lease plus the polling here and the monitor's sweep
echo "twin killed: STALE_TWIN for 3 vehicles after $DT ms (accepted $DT_MIN..$DT_MAX ms: stale limit 500 ms, lease 1000 ms)"
[ "$DT" -ge "$DT_MIN" ] && [ "$DT" -le "$DT_MAX" ] || fail "STALE_TWIN after $DT ms, accepted $DT_MIN..$DT_MAX ms"
[ "$(matching "$WORK/mon.out" '"kind":"STALE_PLANT"')" -eq 0 ] || fail "STALE_PLANT although the plant runs"

T1=$(ms)
proc_start "$PUB" $PUBARGS --duration 3 --topics estimate >"$WORK/twin2.out" 2>&1
T=$PROC_LAST
wait_n 5 3 "$WORK/mon.out" '"kind":"STALE_TWIN"' '"state":"CLEARED"' ||
  fail "STALE_TWIN not cleared for every vehicle within 5 s after the restart"
echo "twin restarted: STALE_TWIN cleared for 3 vehicles after $(($(ms) - T1)) ms (process start and discovery included)"
for v in 1 2 3; do
  R=$(grep "\"vehicle_id\":$v," "$WORK/mon.out" | grep RAISED | sed 's/.*"alert_id":\([0-9]*\),.*/\1/')
  C=$(grep "\"vehicle_id\":$v," "$WORK/mon.out" | grep CLEARED | sed 's/.*"alert_id":\([0-9]*\),.*/\1/')
  [ -n "$R" ] && [ "$R" = "$C" ] || fail "vehicle $v: raise id '$R', clear id '$C'"
done
[ "$(grep -c . "$WORK/mon.out")" -eq 6 ] || fail "expected exactly 3 raises and 3 clears"
proc_stop "$M" || fail "monitor exit status $? after SIGTERM"
echo "PASS"
