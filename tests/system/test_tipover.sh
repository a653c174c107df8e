#!/bin/sh
# System test 1: slope_tipover over DDS with plant, twin and monitor as three
# processes: a TIP_IMMINENT is active when the plant's CoM crosses the tilt
# axis (from the plant's PlantTruth log), raised 0.2 to 2 s before (the lead
# time; LEAD_MIN_S, LEAD_MAX_S in lib.sh say why).
# The plant runs in real time: with --fast (about 40x) the twin skips about a
# quarter of the samples (README.md), which is not the situation to judge it in.
. "$(dirname "$0")/lib.sh"

start_twin_monitor
run_plant tip "$SCEN/slope_tipover.json"
sleep 0.5
stop_twin_monitor
grep -q "1 tipped over" "$WORK/tip.plant.err" || fail "the plant did not tip over: $(cat "$WORK/tip.plant.err")"
echo "twin: $(tail -n 1 "$WORK/twin.err")"
"$SYS_CHECK" lead "$WORK/tip.plant.jsonl" "$WORK/mon.out" 1 "$LEAD_MIN_S" "$LEAD_MAX_S" ||
  fail "no TIP_IMMINENT active when the CoM crossed the tilt axis with a lead time of $LEAD_MIN_S..$LEAD_MAX_S s"
echo "PASS"
