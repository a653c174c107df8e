#!/bin/sh
# System test 3: a scheduled fault (argument 1: a scenario in
# tests/system/scenarios) over DDS with plant, twin and monitor: no alert
# before the fault's onset, and alert kind $2 raised for vehicle 1 after it:
# DIVERGENCE where the fault makes the motion differ from the twin's
# prediction for longer than the monitor's hold time, TIP_WARNING where it
# mainly takes away stability margin (README.md says which and why), with a
# detection delay (data time from the onset to the first raise) of $3 to $4
# seconds (CMakeLists.txt says why). Prints the delay and the residuals.
. "$(dirname "$0")/lib.sh"
NAME=${1:?scenario} KIND=${2:?alert kind} MIN_S=${3:?least delay, s} MAX_S=${4:?greatest delay, s}

start_twin_monitor
run_plant fault "$MY_SCEN/$NAME.json"
sleep 0.5
stop_twin_monitor
set -- $("$SYS_CHECK" fault "$WORK/fault.plant.jsonl" 1)
FKIND=$1 ONSET=$2
[ "$FKIND" != none ] || fail "the plant log shows no fault"
echo "fault $FKIND at $ONSET s; twin: $(tail -n 1 "$WORK/twin.err")"
sed -n 's/^  \(tilt.*residual.*\)/monitor \1/p' "$WORK/mon.err"
UNTIL=$(awk "BEGIN{print $ONSET - 0.001}")
for k in TIP_WARNING TIP_IMMINENT DIVERGENCE; do
  BEFORE=$(count_alerts "$WORK/mon.out" --kind $k --state RAISED --until "$UNTIL")
  [ "$BEFORE" -eq 0 ] || fail "$BEFORE $k alerts before the fault's onset"
done
check_stale "$WORK/mon.out" "$UNTIL" # STALE only where the data really stopped (a stalled process)
set -- $("$SYS_CHECK" alerts "$WORK/mon.out" --kind "$KIND" --state RAISED --vehicle 1 --from "$ONSET")
[ "$1" -ge 1 ] || fail "no $KIND after the $FKIND fault at $ONSET s"
echo "alerts after the onset: $(sed -n 's/.*"kind":"\([A-Z_]*\)".*"state":"RAISED".*"raise_t_ns":\([0-9]*\),.*/\1@\2ns/p' "$WORK/mon.out" | tr '\n' ' ')"
DELAY=$(awk "BEGIN{print $2 - $ONSET}")
ge "$DELAY" "$MIN_S" && ge "$MAX_S" "$DELAY" ||
  fail "$KIND raised $DELAY s after the $FKIND onset, accepted $MIN_S..$MAX_S s"
echo "PASS: $KIND raised at $2 s, $DELAY s after the $FKIND onset (accepted $MIN_S..$MAX_S s)"
