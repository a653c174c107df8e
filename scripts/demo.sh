#!/bin/sh
# make demo: plant, twin and monitor as three processes on loopback, on a
# small fleet (config/scenarios/demo/): vehicle 1 hits the paper's obstacle
# and recovers, vehicle 2 tips over on a side slope, vehicle 3 idles. Shows
# the monitor's live view and the alerts, then a summary; leaves no process.
set -eu
build=${1:-build}
top=$(cd "$(dirname "$0")/.." && pwd)
bin="$top/$build"
out=$(mktemp -d "${TMPDIR:-/tmp}/tiltwin-demo.XXXXXX")
domain=$((120 + $$ % 100))
tag="demo-$$"
dds="--domain $domain --dds-tag $tag"
pids=""

stop_all() {
  for p in $pids; do kill -TERM "$p" 2>/dev/null || true; done
  for p in $pids; do wait "$p" 2>/dev/null || true; done
  pids=""
}
trap 'stop_all; exit 130' INT TERM
trap 'stop_all' EXIT

scen="$top/config/scenarios/demo"
echo "tiltwin demo: domain $domain, tag $tag, output in $out"
echo "  vehicle 1: $(sed -n 's/.*"comment": "\(.*\)".*/\1/p' "$scen/obstacle.json" | head -n 1)"
echo "  vehicle 2: $(sed -n 's/.*"comment": "\(.*\)".*/\1/p' "$scen/slope.json" | head -n 1)"
echo "  vehicle 3: $(sed -n 's/.*"comment": "\(.*\)".*/\1/p' "$scen/idle.json" | head -n 1)"
echo

# The monitor first (it must see the first estimates), then the twin, then the plant.
"$bin/monitor/tiltwin-monitor" $dds --log "$out/alerts.jsonl" --validate --view 2>"$out/monitor.err" &
pids="$pids $!"
"$bin/twin/tiltwin-twin" $dds 2>"$out/twin.err" &
pids="$pids $!"
sleep 1
"$bin/plant_ode/tiltwin-plant" run "$scen/obstacle.json" "$scen/slope.json" "$scen/idle.json" \
  --realtime --log "$out/plant.jsonl" $dds >"$out/plant.out" 2>&1 || {
  echo "tiltwin demo: the plant failed:"; cat "$out/plant.out"; exit 1; }
sleep 1
stop_all

echo
echo "== alerts (also in $out/alerts.jsonl) =="
cat "$out/alerts.jsonl"
echo
echo "== summary =="
"$top/scripts/demo-summary.sh" "$out"
