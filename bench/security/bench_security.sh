#!/bin/sh
# bench_security.sh: what DDS Security costs (issue 16, "Speed"), secured
# against plain in the same run, on loopback, alternating plain and secured
# RUNS times:
#   1. round trip: tw_rtt ping (plant identity) writes a ChassisState, tw_rtt
#      pong (twin identity) answers with a TwinEstimate; COUNT pings at 200 Hz;
#      p50 and p99 per run;
#   2. the real tiltwin-twin at 100 vehicles x 100 Hz (bench/system's
#      tw_loadgen, a 5 s window after 2 s of warm-up): its CPU time over its
#      whole run divided by the samples it processed, and the state-to-estimate
#      latency tw_loadgen measures;
#   plus ddsperf ping/pong (plain; its topics are granted to no role) at 200 Hz
#   before and after, the reference.
# Credentials from scripts/pki.sh into OUT/pki. Prints a table of medians and
# the overhead; raw results in OUT/results.jsonl. Every process it starts is
# stopped by pid.
# usage: bench_security.sh BUILD_DIR [OUT_DIR]   (about 2 minutes)
# Environment: TILTWIN_BENCH_RUNS (5), TILTWIN_BENCH_DOMAIN (first of 2 ids, 210).
set -u
BUILD=${1:?usage: bench_security.sh BUILD_DIR [OUT_DIR]}
BUILD=$(cd "$BUILD" && pwd) || exit 2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${2:-$BUILD/bench/security/out}
RUNS=${TILTWIN_BENCH_RUNS:-5}
DOMAIN=${TILTWIN_BENCH_DOMAIN:-210}
COUNT=1000
PLANT=$BUILD/plant_ode/tiltwin-plant
TWIN=$BUILD/twin/tiltwin-twin
LOADGEN=$BUILD/bench/system/tw_loadgen
RTT=$BUILD/bench/security/tw_rtt
for exe in "$PLANT" "$TWIN" "$LOADGEN" "$RTT"; do
  [ -x "$exe" ] || { echo "bench_security: $exe: not built" >&2; exit 2; }
done
command -v ddsperf >/dev/null || { echo "bench_security: ddsperf not found (Debian package cyclonedds-tools)" >&2; exit 2; }
rm -rf "$OUT" && mkdir -p "$OUT" || exit 2
RESULTS=$OUT/results.jsonl
export CYCLONEDDS_URI="file://$SRC/config/dds/loopback.xml"
export TILTWIN_DDS_TAG="bench-sec-$$"
D="--domain $DOMAIN"

. "$SRC/bench/lib.sh"
trap 'stop_all' EXIT
trap 'exit 130' INT TERM
start() { "$@" & PIDS="$PIDS $!"; LAST=$!; }
sec() { [ "$1" = secured ] && echo "--security $OUT/pki/$2"; }

sh "$SRC/scripts/pki.sh" "$OUT/pki" >"$OUT/pki.log" 2>&1 || { echo "bench_security: pki.sh failed" >&2; exit 1; }
"$PLANT" run "$SRC/config/scenarios/paper_obstacle.json" --no-dds --fast --quiet --log "$OUT/states.jsonl" ||
  { echo "bench_security: recording failed" >&2; exit 1; }

ddsperf_ref() {
  ddsperf -D 9 -i $((DOMAIN + 1)) pong waitset >/dev/null 2>&1 &
  pp=$!
  PIDS="$PIDS $pp"
  ddsperf -D 5 -i $((DOMAIN + 1)) ping 200Hz size 320 waitset >"$OUT/ddsperf-$1.txt" 2>&1
  stop_pid "$pp"
  awk -v when="$1" '/ size [0-9]+ .* 50% / { for (i = 1; i < NF; i++) { v = $(i + 1); sub(/us$/, "", v);
      if ($i == "50%") p50 = v; if ($i == "99%") p99 = v } }
    END { printf "{\"kind\":\"ddsperf\",\"when\":\"%s\",\"p50_us\":%s,\"p99_us\":%s}\n", when, p50 + 0, p99 + 0 }' \
    "$OUT/ddsperf-$1.txt" >>"$RESULTS"
}

# rtt MODE RUN
rtt() {
  start "$RTT" pong $D $(sec "$1" twin)
  pong=$LAST
  res=$("$RTT" ping $D $(sec "$1" plant) --count $COUNT --rate 200 2>"$OUT/rtt-$1-$2.err")
  stop_pid "$pong"
  [ -n "$res" ] || res='{"n":0}'
  echo "{\"kind\":\"rtt\",\"mode\":\"$1\",\"run\":$2,${res#?}" >>"$RESULTS"
}

# fleet MODE RUN: 100 vehicles at 100 Hz against a fresh twin.
fleet() {
  "$TWIN" $D $(sec "$1" twin) 2>"$OUT/twin-$1-$2.err" &
  twin=$!
  PIDS="$PIDS $twin"
  lg=$("$LOADGEN" --states "$OUT/states.jsonl" --vehicles 100 --warmup 2 --window 5 $D $(sec "$1" plant) \
    2>"$OUT/fleet-$1-$2.err")
  cpu=$(cpu_of "$twin")
  stop_pid "$twin"
  samples=$(sed -n 's/^{.*"samples":\([0-9]*\),.*/\1/p' "$OUT/twin-$1-$2.err" | tail -n 1)
  skipped=$(sed -n 's/^{.*"skipped":\([0-9]*\),.*/\1/p' "$OUT/twin-$1-$2.err" | tail -n 1)
  [ -n "$lg" ] || lg=null
  echo "{\"kind\":\"fleet\",\"mode\":\"$1\",\"run\":$2,\"twin_cpu_s\":$cpu,\"twin_samples\":${samples:-0},\"twin_skipped\":${skipped:-0},\"loadgen\":$lg}" >>"$RESULTS"
}

echo "bench_security: $RUNS runs each, plain and secured alternating; output in $OUT"
ddsperf_ref before
r=1
while [ "$r" -le "$RUNS" ]; do
  for m in plain secured; do
    rtt "$m" "$r"
    fleet "$m" "$r"
  done
  echo "  run $r done" >&2
  r=$((r + 1))
done
ddsperf_ref after

# The table: medians over the runs.
med() { sort -n | awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
field() { grep "\"kind\":\"$1\",\"mode\":\"$2\"" "$RESULTS" | sed -n "s/.*\"$3\":\([-0-9.e+]*\).*/\1/p"; }
# cpu_per MODE [received]: the twin's CPU time per sample processed (or per
# sample received: processed + skipped, the skipped ones still decoded).
cpu_per() { grep "\"kind\":\"fleet\",\"mode\":\"$1\"" "$RESULTS" |
  sed -n 's/.*"twin_cpu_s":\([0-9.]*\),"twin_samples":\([0-9]*\),"twin_skipped":\([0-9]*\),.*/\1 \2 \3/p' |
  awk -v rx="${2:-}" '{ n = $2 + (rx != "" ? $3 : 0) } n > 0 { print $1 * 1e6 / n }'; }
ratio() { field fleet "$1" ratio | awk '{ print 100 * $1 }'; }
printf '\n%-44s %12s %12s %10s\n' "median of $RUNS runs" plain secured overhead
row() { awk -v n="$1" -v a="$2" -v b="$3" 'BEGIN { printf "%-44s %12.1f %12.1f %+9.0f%%\n", n, a, b, (a > 0 ? 100 * (b - a) / a : 0) }'; }
row "round trip ChassisState->TwinEstimate p50 us" "$(field rtt plain p50_us | med)" "$(field rtt secured p50_us | med)"
row "round trip p99 us" "$(field rtt plain p99_us | med)" "$(field rtt secured p99_us | med)"
row "twin CPU per sample processed, 100 veh., us" "$(cpu_per plain | med)" "$(cpu_per secured | med)"
row "twin CPU per sample received, 100 veh., us" "$(cpu_per plain received | med)" "$(cpu_per secured received | med)"
row "states estimated in the window, %" "$(ratio plain | med)" "$(ratio secured | med)"
row "state->estimate latency p50 us (tw_loadgen)" "$(field fleet plain lat_median_us | med)" "$(field fleet secured lat_median_us | med)"
row "state->estimate latency p99 us (tw_loadgen)" "$(field fleet plain lat_p99_us | med)" "$(field fleet secured lat_p99_us | med)"
echo "ddsperf reference (plain, 320 B at 200 Hz), p50/p99 us: before $(grep '"when":"before"' "$RESULTS" |
  sed 's/.*"p50_us":\([0-9.]*\),"p99_us":\([0-9.]*\).*/\1\/\2/'), after $(grep '"when":"after"' "$RESULTS" |
  sed 's/.*"p50_us":\([0-9.]*\),"p99_us":\([0-9.]*\).*/\1\/\2/')"
