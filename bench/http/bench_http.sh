#!/bin/sh
# bench_http.sh: what the HTTP side costs (issue 13, "Speed"). The real
# tiltwin-twin and tiltwin-monitor (--http) on loopback with 1000 vehicles on
# the monitor (tw_loadgen's fleet mode through the twin, 10 Hz each), then:
#   1. SCRAPES scrapes of the monitor's /metrics one after the other (curl):
#      time and size of each, median and max (goal: < 50 ms, < 1 MB);
#      the same for /api/vehicles (the live view's fleet JSON);
#   2. ROUNDS rounds of the alert latency (tw_loadgen --mode alert, ALERT_RUNS
#      slope_tipover replays under fresh ids, state write -> Alert arrival),
#      each round quiet, with 10 live views (10 event streams of /api/events,
#      each also fetching /api/vehicles every second as the page does), and
#      with a scraper hammering /metrics back to back; a ddsperf round trip
#      (ping/pong through a waitset, 10 s) before and after as the machine's
#      reference. The goal: the loaded medians within the quiet rounds'
#      spread (run-to-run noise), measured in the same run.
# usage: bench_http.sh BUILD_DIR [OUT_DIR]
# Environment: TILTWIN_BENCH_SCRAPES (20), TILTWIN_BENCH_ROUNDS (3),
# TILTWIN_BENCH_ALERT_RUNS (10), TILTWIN_BENCH_DOMAIN (first of 2 ids, 230),
# TILTWIN_BENCH_VEHICLES (1000). Every process it starts is stopped by pid.
set -u
BUILD=${1:?usage: bench_http.sh BUILD_DIR [OUT_DIR]}
BUILD=$(cd "$BUILD" && pwd) || exit 2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${2:-$BUILD/bench/http/out}
SCRAPES=${TILTWIN_BENCH_SCRAPES:-20}
ROUNDS=${TILTWIN_BENCH_ROUNDS:-3}
ALERT_RUNS=${TILTWIN_BENCH_ALERT_RUNS:-10}
DOMAIN=${TILTWIN_BENCH_DOMAIN:-230}
VEHICLES=${TILTWIN_BENCH_VEHICLES:-1000}
PLANT=$BUILD/plant_ode/tiltwin-plant
TWIN=$BUILD/twin/tiltwin-twin
MON=$BUILD/monitor/tiltwin-monitor
LOADGEN=$BUILD/bench/system/tw_loadgen
for exe in "$PLANT" "$TWIN" "$MON" "$LOADGEN"; do
  [ -x "$exe" ] || { echo "bench_http: $exe: not built" >&2; exit 2; }
done
command -v curl >/dev/null || { echo "bench_http: curl not found" >&2; exit 2; }
mkdir -p "$OUT" || exit 2
export CYCLONEDDS_URI="file://$SRC/config/dds/loopback.xml"
DDS="--domain $DOMAIN --dds-tag bench-http-$$"

PIDS=""
CLIENTS=""
stop_list() { for p in $1; do kill -TERM "$p" 2>/dev/null; done; for p in $1; do wait "$p" 2>/dev/null; done; }
trap 'stop_list "$CLIENTS"; stop_list "$PIDS"' EXIT
trap 'exit 130' INT TERM

# median of the numbers on stdin (nearest rank, the lower middle), and their max
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR) printf "%s", v[int((NR + 1) / 2)] }'; }
maxof() { sort -g | tail -n 1; }

"$PLANT" run "$SRC/config/scenarios/slope_tipover.json" --no-dds --fast --quiet --log "$OUT/slope.jsonl" >/dev/null 2>&1 &&
  "$PLANT" run "$SRC/config/scenarios/paper_obstacle.json" --no-dds --fast --quiet --log "$OUT/obstacle.jsonl" \
    >/dev/null 2>&1 || { echo "bench_http: recording the plant's states failed" >&2; exit 1; }

"$TWIN" $DDS 2>"$OUT/twin.err" &
PIDS="$PIDS $!"
LOG=/dev/shm/tiltwin-bench-http-$$.jsonl
# The fleet sends at 10 Hz, a tenth of the contract's 100 Hz: the staleness
# limits scale with it (at 0.1 s every vehicle would go stale between two
# samples, an alert storm that is not what this measures).
"$MON" $DDS --no-view --log "$LOG" --http 127.0.0.1:0 --stale-plant 1 --stale-twin 2 >"$OUT/mon.out" 2>"$OUT/mon.err" &
PIDS="$PIDS $!"
sleep 1
URL=$(grep -o 'http://127.0.0.1:[0-9]*' "$OUT/mon.err" | head -n 1)
[ -n "$URL" ] || { echo "bench_http: the monitor did not serve HTTP" >&2; cat "$OUT/mon.err" >&2; exit 1; }
"$LOADGEN" --mode fleet --states "$OUT/obstacle.jsonl" --vehicles "$VEHICLES" --rate 10 --warmup 1 --window 3600 \
  --drain 0 $DDS >"$OUT/fleet.json" 2>"$OUT/fleet.err" &
PIDS="$PIDS $!"
n=0
until [ "$(curl -s "$URL/metrics" | sed -n 's/^tiltwin_monitor_vehicles \([0-9]*\)$/\1/p')" = "$VEHICLES" ]; do
  n=$((n + 1))
  [ $n -gt 300 ] && { echo "bench_http: the monitor never saw $VEHICLES vehicles" >&2; exit 1; }
  sleep 0.1
done

# ddsperf round trip (ping/pong, waitset, 320 bytes at 100 Hz, 10 s): its 50% in us (the reference).
ddsperf_rtt() {
  command -v ddsperf >/dev/null || { echo "n/a (no ddsperf)"; return 0; }
  ddsperf -D 14 -i $((DOMAIN + 1)) pong waitset >/dev/null 2>&1 &
  pp=$!
  ddsperf -D 10 -i $((DOMAIN + 1)) ping 100Hz size 320 waitset 2>&1 |
    awk '/ size [0-9]+ .* 50% / { for (i = 1; i < NF; i++) if ($i == "50%") { v = $(i + 1); sub(/us$/, "", v); print v } }' |
    median
  kill "$pp" 2>/dev/null
  wait "$pp" 2>/dev/null
}

echo "bench_http: $VEHICLES vehicles on the monitor; $SCRAPES scrapes"
for path in metrics api/vehicles; do
  : >"$OUT/scrape-$(echo $path | tr / -).txt"
  for i in $(seq "$SCRAPES"); do
    curl -s -o /dev/null -w '%{time_total} %{size_download}\n' "$URL/$path" >>"$OUT/scrape-$(echo $path | tr / -).txt"
  done
  f=$OUT/scrape-$(echo $path | tr / -).txt
  printf '  /%-13s time median %s s, max %s s; size median %s bytes, max %s\n' "$path" \
    "$(cut -d' ' -f1 "$f" | median)" "$(cut -d' ' -f1 "$f" | maxof)" "$(cut -d' ' -f2 "$f" | median)" \
    "$(cut -d' ' -f2 "$f" | maxof)"
done

# views: 10 live views (event stream + /api/vehicles every second); scraper:
# /metrics back to back. The clients stand for browsers and a Prometheus on
# other machines: they run at nice 19 so that their own CPU does not count
# against the monitor on a 2-core host (the monitor's serving threads are
# its cost, and are measured).
clients_start() {
  if [ "$1" = views ]; then
    for i in 1 2 3 4 5 6 7 8 9 10; do
      nice -n 19 curl -s -N "$URL/api/events" >/dev/null &
      CLIENTS="$CLIENTS $!"
      nice -n 19 sh -c "while :; do curl -s -o /dev/null '$URL/api/vehicles'; sleep 1; done" &
      CLIENTS="$CLIENTS $!"
    done
  else
    nice -n 19 sh -c "while :; do curl -s -o /dev/null '$URL/metrics'; done" &
    CLIENTS="$CLIENTS $!"
  fi
}

# The TIP_IMMINENT latencies (us) of one alert-mode result: state -> alert,
# and the monitor's share (state -> alert less state -> estimate).
tip_kind() { sed -n 's/.*{"kind":1,\(.*\)},{"kind":2.*/\1/p' "$1"; }
tip_lat() { tip_kind "$1" | sed -n 's/^"runs":[0-9]*,"lat_us":\[\([^]]*\)\].*/\1/p' | tr ',' '\n'; }
tip_est() { tip_kind "$1" | sed -n 's/.*"est_lat_us":\[\([^]]*\)\].*/\1/p' | tr ',' '\n'; }

echo "bench_http: ddsperf round trip at 100 Hz (reference): $(ddsperf_rtt) us median"
printf '%-6s %-7s %-22s %-22s\n' round clients "TIP_IMMINENT median us" "monitor share median us"
for r in $(seq "$ROUNDS"); do
  for mode in quiet views scraper; do
    [ "$mode" != quiet ] && clients_start "$mode"
    res=$OUT/alert-$r-$mode.json
    "$LOADGEN" --mode alert --states "$OUT/slope.jsonl" --runs "$ALERT_RUNS" --readers 2 \
      --id-base $((100000 + r * 1000 + $(case $mode in quiet) echo 0 ;; views) echo 300 ;; *) echo 600 ;; esac))) $DDS >"$res" 2>"$OUT/alert-$r-$mode.err" ||
      echo "bench_http: alert round $r $mode failed (see $OUT/alert-$r-$mode.err)" >&2
    [ "$mode" != quiet ] && { stop_list "$CLIENTS"; CLIENTS=""; }
    tip_lat "$res" >"$res.lat"
    tip_est "$res" >"$res.est"
    paste "$res.lat" "$res.est" | awk '{ print $1 - $2 }' >"$res.mon"
    printf '%-6s %-7s %-22s %-22s\n' "$r" "$mode" "$(median <"$res.lat")" "$(median <"$res.mon")"
  done
done
for mode in quiet views scraper; do
  printf '  %s: medians of the rounds %s us; monitor share %s us\n' "$mode" \
    "$(for r in $(seq "$ROUNDS"); do median <"$OUT/alert-$r-$mode.json.lat"; echo; done | sort -g | tr '\n' ' ')" \
    "$(for r in $(seq "$ROUNDS"); do median <"$OUT/alert-$r-$mode.json.mon"; echo; done | sort -g | tr '\n' ' ')"
done
echo "bench_http: ddsperf round trip at 100 Hz after: $(ddsperf_rtt) us median"
# What the monitor itself counted over the whole run (an alert storm would show here).
curl -s "$URL/metrics" | awk '/^tiltwin_alerts_raised_total/ { printf "  %s %s\n", $1, $2 }
  /^tiltwin_state_to_alert_latency_seconds_(sum|count)/ { v[$1] = $2 }
  END { c = v["tiltwin_state_to_alert_latency_seconds_count"]
        if (c > 0) printf "  monitor state-to-alert latency: %d alerts, mean %.3f ms\n", c, 1e3 * v["tiltwin_state_to_alert_latency_seconds_sum"] / c }'
rm -f "$LOG"
