#!/bin/sh
# Type discovery: tp_xtypes, which has no generated header, resolves
# ChassisState from a running plant and Alert from a running monitor through
# their XTypes type information, lists the members the IDL has (tw_probe's
# tables, which fields_idl.sh checks against idl/tiltwin.idl) and reads
# samples with the resolved type: the vehicles the plant runs.
. "$(dirname "$0")/lib.sh"
start mon "$TP_MON" $DDS --json --no-view --log "$WORK/alerts.jsonl"
MON_PID=$PROC_LAST
start twin "$TP_TWIN" $DDS
TWIN_PID=$PROC_LAST
start x_state "$TP_XTYPES" tiltwin/ChassisState 20 $DDS
XS_PID=$PROC_LAST
start x_alert "$TP_XTYPES" tiltwin/Alert 1 $DDS
XA_PID=$PROC_LAST
wait_until 5 grep -q "alert ids continue" "$WORK/mon.err" || fail "the monitor did not start"
fleet x 3
proc_wait "$XS_PID" 15 || fail "tp_xtypes on ChassisState: exit status $?"
proc_wait "$XA_PID" 15 || fail "tp_xtypes on Alert: exit status $?"
proc_stop "$MON_PID" || fail "monitor exit status $?"
proc_stop "$TWIN_PID" || fail "twin exit status $?"
for t in ChassisState:x_state Alert:x_alert; do
  type=${t%%:*}
  out=$WORK/${t#*:}.out
  grep -qx "type tiltwin::$type" "$out" || fail "$type: the writer's type is '$(grep '^type' "$out")'"
  want=$("$TP_PROBE" fields | awk -v t="$type" '$1 == t { $1 = ""; print "members" $0 }')
  got=$(grep '^members' "$out")
  [ "$got" = "$want" ] || fail "$type: the type object's '$got' is not the IDL's '$want'"
  bad=$(grep '^sample' "$out" | grep -cv '^sample vehicle_id=[123]$')
  [ "$bad" -eq 0 ] || fail "$type: $bad samples of no vehicle of the fleet: $(grep '^sample' "$out" | head -3)"
  echo "$type: resolved without the generated header, $(grep -c '^sample' "$out") samples read, $got"
done
echo "PASS"
