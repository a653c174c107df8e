#!/bin/sh
# System test 1: slope_tipover over DDS with plant, twin and monitor as three
# processes: TIP_IMMINENT is active before the plant's CoM crosses the tilt
# axis (from the plant's PlantTruth log); prints the lead time.
# The plant runs in real time: with --fast (9x) the twin skips about a quarter
# of the samples (README.md), which is not the situation to judge it in.
. "$(dirname "$0")/lib.sh"

start_twin_monitor
run_plant tip "$SCEN/slope_tipover.json"
sleep 0.5
stop_twin_monitor
grep -q "1 tipped over" "$WORK/tip.plant.err" || fail "the plant did not tip over: $(cat "$WORK/tip.plant.err")"
echo "twin: $(tail -n 1 "$WORK/twin.err")"
"$SYS_CHECK" lead "$WORK/tip.plant.jsonl" "$WORK/mon.out" 1 || fail "TIP_IMMINENT not raised before the CoM crossed the tilt axis"
echo "PASS"
