#!/bin/sh
# make demo: plant, twin and monitor as three processes on loopback, on a
# small fleet (config/scenarios/demo/): vehicle 1 hits the paper's obstacle
# and recovers, vehicle 2 tips over on a side slope, vehicle 3 idles. Shows
# the monitor's console view and the alerts, then a summary; leaves no
# process. The monitor serves the live fleet view in the browser and its
# metrics, the twin its metrics (docs/http.md; the ports of
# config/prometheus/prometheus.yml, or TILTWIN_DEMO_MON_PORT and
# TILTWIN_DEMO_TWIN_PORT). KEEP=1: the fleet runs again and again, the page
# stays up, until Ctrl-C.
set -eu
build=${1:-build}
keep=${KEEP:-0}
mon_port=${TILTWIN_DEMO_MON_PORT:-9472}
twin_port=${TILTWIN_DEMO_TWIN_PORT:-9471}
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
trap 'stop_all; [ "$keep" = 1 ] && summary; exit 130' INT TERM
trap 'stop_all' EXIT

scen="$top/config/scenarios/demo"
echo "tiltwin demo: domain $domain, tag $tag, output in $out"
echo "  vehicle 1: $(sed -n 's/.*"comment": "\(.*\)".*/\1/p' "$scen/obstacle.json" | head -n 1)"
echo "  vehicle 2: $(sed -n 's/.*"comment": "\(.*\)".*/\1/p' "$scen/slope.json" | head -n 1)"
echo "  vehicle 3: $(sed -n 's/.*"comment": "\(.*\)".*/\1/p' "$scen/idle.json" | head -n 1)"
echo

summary() {
  echo
  echo "== alerts (also in $out/alerts.jsonl) =="
  cat "$out/alerts.jsonl"
  echo
  echo "== summary =="
  "$top/scripts/demo-summary.sh" "$out"
}

# started PROGRAM ERRFILE: fails the demo when PROGRAM said it cannot serve HTTP.
started() {
  sleep 0.3
  if grep -q "cannot serve HTTP" "$2"; then
    echo "tiltwin demo: $1: $(grep 'cannot serve HTTP' "$2") (set TILTWIN_DEMO_MON_PORT / TILTWIN_DEMO_TWIN_PORT)"
    exit 1
  fi
}

# The monitor first (it must see the first estimates), then the twin, then the plant.
# The console view clears the terminal: with KEEP=1 the URLs stay readable instead.
view=--view
[ "$keep" = 1 ] && view=--no-view
"$bin/monitor/tiltwin-monitor" $dds --log "$out/alerts.jsonl" --validate $view --http "127.0.0.1:$mon_port" \
  2>"$out/monitor.err" &
pids="$pids $!"
started tiltwin-monitor "$out/monitor.err"
"$bin/twin/tiltwin-twin" $dds --http "127.0.0.1:$twin_port" 2>"$out/twin.err" &
pids="$pids $!"
started tiltwin-twin "$out/twin.err"
echo "tiltwin demo: live fleet view  http://127.0.0.1:$mon_port/"
echo "              monitor metrics  http://127.0.0.1:$mon_port/metrics"
echo "              twin metrics     http://127.0.0.1:$twin_port/metrics"
echo "              alerts as JSON   http://127.0.0.1:$mon_port/api/alerts"
[ "$keep" = 1 ] && echo "              (KEEP=1: the fleet runs again every 10 s until Ctrl-C)"
sleep 1
run=1
while :; do
  "$bin/plant_ode/tiltwin-plant" run "$scen/obstacle.json" "$scen/slope.json" "$scen/idle.json" \
    --realtime --log "$out/plant.jsonl" $dds >"$out/plant.out" 2>&1 || {
    echo "tiltwin demo: the plant failed:"; cat "$out/plant.out"; exit 1; }
  [ "$keep" = 1 ] || break
  run=$((run + 1))
  echo "tiltwin demo: run $run of the fleet (live view http://127.0.0.1:$mon_port/; Ctrl-C ends)"
  sleep 2
done
sleep 1
stop_all
summary
exit 0
