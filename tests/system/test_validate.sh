#!/bin/sh
# System test 6: the twin's estimated support, tilt axis and static margin
# against PlantTruth over one shipped scenario (argument: its name in
# config/scenarios). Plant in real time (at --fast a loaded machine can let
# the whole run pass before the recorder has matched), twin, monitor
# --validate (its numbers are printed) and the recorder; sys_check compare
# asserts the tolerances justified in README.md (arguments 2-5 override the
# defaults for scenarios whose README entry says why):
#   |static margin error| p95 <= 0.10 m where both see the same wheels loaded,
#   axis angle p95 <= 0.05 rad and axis offset near the CoM p95 <= 0.05 m where
#   both name the same axis wheels, same wheels carrying load in >= 70 % of
#   the samples.
. "$(dirname "$0")/lib.sh"
NAME=${1:?scenario name}
TOL_MARGIN=${2:-0.10}
TOL_ANGLE=${3:-0.05}
TOL_OFFSET=${4:-0.05}
TOL_WHEELS=${5:-0.70}

start_twin_monitor --validate
sys_start plant "$SYS_PLANT" run "$SCEN/$NAME.json" $DDS --realtime --log "$WORK/plant.jsonl"
proc_wait "$PROC_LAST" 100 || fail "plant failed"
sleep 0.5
stop_twin_monitor
echo "plant: $(cat "$WORK/plant.err")"
echo "twin: $(tail -n 1 "$WORK/twin.err")"
sed -n 's/^  \(validation.*\)/monitor \1/p' "$WORK/mon.err"
"$SYS_CHECK" compare "$NAME" "$WORK/plant.jsonl" "$WORK/rec.jsonl" "$TOL_MARGIN" "$TOL_ANGLE" "$TOL_OFFSET" "$TOL_WHEELS" ||
  fail "estimates of $NAME outside the tolerances"
echo "PASS"
