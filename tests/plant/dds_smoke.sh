#!/bin/sh
# DDS smoke test: tiltwin-plant publishes on its own domain; plant_sub receives
# ChassisState and PlantTruth and steers leg 0 by ActuatorCommand; SIGTERM stops
# the plant cleanly (exit 0).
# usage: dds_smoke.sh PLANT SUB DOMAIN SCENARIO
set -u
plant=$1 sub=$2 dom=$3 scen=$4
# The domain id alone does not isolate this run from another build tree's
# tests; a discovery tag unique to the run does (both programs read it).
TILTWIN_DDS_TAG=twplant-$$
export TILTWIN_DDS_TAG
"$plant" run "$scen" --domain "$dom" --realtime --duration 60 --quiet &
pid=$!
trap 'kill "$pid" 2>/dev/null' EXIT INT TERM
"$sub" --domain "$dom" 1 20; rc=$?
kill -TERM "$pid"
wait "$pid"; prc=$?
trap - EXIT INT TERM
echo "subscriber exit $rc, plant exit $prc"
[ "$rc" -eq 0 ] && [ "$prc" -eq 0 ]
