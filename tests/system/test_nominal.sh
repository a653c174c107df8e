#!/bin/sh
# System test 2: a nominal scenario (argument: its name in config/scenarios)
# over DDS with plant, twin and monitor: the plant does not tip over; no
# TIP_WARNING, TIP_IMMINENT or DIVERGENCE while it runs (data times up to its
# last sample; how the vehicle leaves at the end is system_plant_leaves), a
# STALE alert only where the recording shows the data really stopped; the
# twin made estimates and no model errors. A second
# argument narrows the alerts that must not be raised: a scenario that tilts
# and recovers (the paper's obstacle) may warn, but must not raise
# TIP_IMMINENT (docs/monitor.md).
. "$(dirname "$0")/lib.sh"
NAME=${1:?scenario name}
KINDS=${2:-TIP_WARNING TIP_IMMINENT DIVERGENCE}

start_twin_monitor
run_plant nom "$SCEN/$NAME.json"
sleep 0.5
stop_twin_monitor
grep -q " 0 tipped over" "$WORK/nom.plant.err" || fail "the plant tipped over in $NAME"
echo "plant: $(cat "$WORK/nom.plant.err")"
echo "twin: $(tail -n 1 "$WORK/twin.err")"
sed -n 's/^  \(tilt.*residual.*\)/monitor \1/p' "$WORK/mon.err"
END=$(sed -n 's/.* \([0-9.]*\) s simulated.*/\1/p' "$WORK/nom.plant.err")
UNTIL=$(awk "BEGIN{print $END - 0.002}")
for k in $KINDS; do
  N=$(count_alerts "$WORK/mon.out" --kind $k --state RAISED --until "$UNTIL")
  [ "$N" -eq 0 ] || fail "$N $k alerts in $NAME: $(grep $k "$WORK/mon.out" | cut -c1-300)"
done
check_stale "$WORK/mon.out" "$UNTIL"
get_counter estimates "$WORK/twin.err" estimates
get_counter model_errors "$WORK/twin.err" model_errors
[ "$estimates" -gt 0 ] || fail "the twin made no estimate"
[ "$model_errors" -eq 0 ] || fail "the twin had $model_errors model errors"
echo "raised (allowed): $(grep -o '"kind":"[A-Z_]*","severity":"[A-Z]*","state":"RAISED"' "$WORK/mon.out" | cut -d'"' -f4 | sort | uniq -c | tr '\n' ' ')"
echo "PASS: $NAME raised none of: $KINDS"
