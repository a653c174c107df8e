#!/bin/sh
# System test 4: processes that die. Plant (idle_flat, 16 s), twin, monitor
# and a recorder over DDS:
#  - SIGKILL the twin: STALE_TWIN no sooner than the monitor's 0.2 s stale
#    limit allows (less a sample period and the recorder's wake-up) and
#    within the twin's liveliness lease (1 s, idl/tw_qos.h); restart it:
#    estimates resume within 5 s and the alert clears within 3 s;
#  - kill the twin again, then SIGKILL the monitor while that STALE_TWIN is
#    open; restart the twin and then the monitor on the same log: the
#    restarted monitor continues the alert ids and clears the open alert with
#    its old id; the log and a late-joining Alert reader hold every alert
#    event exactly once, and every event seen live on the topic is in the log.
. "$(dirname "$0")/lib.sh"
LEASE=1.0      # s, TW_QOS_LIVELINESS_LEASE_NS: STALE_TWIN at the latest
STALE_MIN=0.15 # s, the 0.2 s --stale-twin default less a 10 ms sample and margin: STALE_TWIN at the soonest
REC=$WORK/rec.jsonl

# first_recv FILTERS...: arrival (wall ns) of the first matching alert event in the recording.
first_recv() {
  "$SYS_CHECK" alerts "$REC" "$@" | cut -d' ' -f3
}
recv_after() { [ "$("$SYS_CHECK" estimates "$REC" 1 "$1" | cut -d' ' -f1)" -ge 1 ]; }
since_s() { awk "BEGIN{printf \"%.3f\", ($1 - $2) / 1e9}"; }

start_twin_monitor
sys_start plant "$SYS_PLANT" run "$SCEN/idle_flat.json" $DDS --realtime --duration 16 --log "$WORK/plant.jsonl"
PLANT_PID=$PROC_LAST
wait_until 5 recv_after 0 || fail "no estimate for vehicle 1"
sleep 1

# 1. the twin dies and comes back
K1=$(now_ns)
proc_kill "$TWIN_PID"
wait_until 3 has_alert "$REC" --kind STALE_TWIN --state RAISED --vehicle 1 ||
  fail "no STALE_TWIN within 3 s after the twin was killed"
D1=$(since_s "$(first_recv --kind STALE_TWIN --state RAISED)" "$K1")
echo "twin killed: STALE_TWIN after $D1 s (accepted $STALE_MIN..$LEASE s)"
ge "$LEASE" "$D1" && ge "$D1" "$STALE_MIN" || fail "STALE_TWIN $D1 s after the kill, accepted $STALE_MIN..$LEASE s"
sleep 0.5
R1=$(now_ns)
sys_start twin2 "$SYS_TWIN" $DDS
TWIN_PID=$PROC_LAST
wait_until 5 recv_after "$R1" || fail "no estimate within 5 s after the twin restarted"
wait_until 3 has_alert "$REC" --kind STALE_TWIN --state CLEARED --vehicle 1 ||
  fail "STALE_TWIN not cleared within 3 s after the first new estimate"
E1=$(since_s "$("$SYS_CHECK" estimates "$REC" 1 "$R1" | cut -d' ' -f2)" "$R1")
C1=$(since_s "$(first_recv --kind STALE_TWIN --state CLEARED)" "$R1")
echo "twin restarted: first estimate after $E1 s, STALE_TWIN cleared after $C1 s"

# 2. the monitor dies while an alert is open
proc_kill "$TWIN_PID"
wait_until 3 sh -c "[ \$('$SYS_CHECK' alerts '$WORK/mon.out' --kind STALE_TWIN --state RAISED | cut -d' ' -f1) -ge 2 ]" ||
  fail "no second STALE_TWIN"
proc_kill "$MON_PID"
LAST_A=$(count_alerts "$WORK/alerts.jsonl" --state RAISED)
sys_start twin3 "$SYS_TWIN" $DDS
TWIN_PID=$PROC_LAST
sys_start mon2 "$SYS_MON" $DDS --json --no-view --log "$WORK/alerts.jsonl"
MON_PID=$PROC_LAST
wait_until 5 grep -q "alert ids continue after $LAST_A\$" "$WORK/mon2.err" ||
  fail "restarted monitor does not continue after id $LAST_A: $(cat "$WORK/mon2.err")"
wait_until 5 has_alert "$WORK/mon2.out" --kind STALE_TWIN --state CLEARED --vehicle 1 ||
  fail "restarted monitor did not clear the open STALE_TWIN"
OPEN_ID=$(sed -n 's/.*"alert_id":\([0-9]*\),.*"kind":"STALE_TWIN".*"state":"RAISED".*/\1/p' "$WORK/alerts.jsonl" | tail -n 1)
grep -q "\"alert_id\":$OPEN_ID,.*\"kind\":\"STALE_TWIN\".*\"state\":\"CLEARED\"" "$WORK/mon2.out" ||
  fail "the open STALE_TWIN (id $OPEN_ID) was not cleared with its own id"
proc_wait "$PLANT_PID" 30 || fail "plant failed"
sleep 0.5

# 3. a late reader, then the comparison
sys_start dump "$SYS_DUMP" $DDS --duration 2
proc_wait "$PROC_LAST" 10 || fail "late Alert reader failed"
proc_stop "$MON_PID" || fail "monitor exit status $?"
proc_stop "$TWIN_PID"
proc_stop "$REC_PID"
"$SYS_CHECK" once "$WORK/alerts.jsonl" "$WORK/dump.out" "$REC" || fail "log and Alert topic do not hold every alert exactly once"
echo "PASS"
