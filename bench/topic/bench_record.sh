#!/bin/sh
# bench_record.sh: tiltwin-topic's recorder under the fleet load (issue 14,
# "Speed"): tw_loadgen sends 1000 vehicles' ChassisState at 100 Hz each (the
# fleet benchmark's load, bench/system/) for WINDOW s while `tiltwin-topic
# record` writes them to SQLite; RUNS runs, medians. Per run: samples
# recorded and dropped (per vehicle the states' t_ns step 10 ms, so a gap is
# a drop), samples/s, the recorder's CPU, bytes per vehicle-hour. Then the
# first run's recording played at 10x into a second recorder: the time it
# took against a tenth of the recording's. A ddsperf throughput run of the
# same sample size on the same loopback configuration is the reference.
# tw_probe stands in for the twin (tw_loadgen waits for an estimate writer):
# the cores go to the load and the recorder, not to estimates.
# Per run also the datagrams the kernel dropped at the recorder's sockets
# (ss's skmem d counter: a best-effort sample lost, which Cyclone 0.10.2 does
# not count as SAMPLE_LOST), the CPU of Cyclone's receive thread (recvUC)
# apart, and the load average. As root the script raises net.core.rmem_max
# to the 64 MiB the recorder asks for (it holds 1 s of this load) and puts it
# back at the end; otherwise the kernel's cap stands and the output says so.
# usage: bench_record.sh BUILD_DIR [OUT_DIR]
# Environment: TILTWIN_BENCH_RUNS (3), TILTWIN_BENCH_WINDOW (60 s),
# TILTWIN_BENCH_VEHICLES (1000), TILTWIN_BENCH_DOMAIN (210).
set -u
BUILD=${1:?usage: bench_record.sh BUILD_DIR [OUT_DIR]}
BUILD=$(cd "$BUILD" && pwd) || exit 2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${2:-$BUILD/bench/topic/out}
RUNS=${TILTWIN_BENCH_RUNS:-3}
WINDOW=${TILTWIN_BENCH_WINDOW:-60}
VEHICLES=${TILTWIN_BENCH_VEHICLES:-1000}
DOMAIN=${TILTWIN_BENCH_DOMAIN:-210}
SIZE=352 # bytes: one serialized ChassisState (encapsulation header included)
TOPIC=$BUILD/tools/topic/tiltwin-topic
PLANT=$BUILD/plant_ode/tiltwin-plant
LOADGEN=$BUILD/bench/system/tw_loadgen
PROBE=$BUILD/tests/dds/tw_probe
for exe in "$TOPIC" "$PLANT" "$LOADGEN" "$PROBE"; do
  [ -x "$exe" ] || { echo "bench_record: $exe: not built" >&2; exit 2; }
done
for tool in ddsperf sqlite3 jq; do
  command -v "$tool" >/dev/null || { echo "bench_record: $tool not found" >&2; exit 2; }
done
mkdir -p "$OUT" || exit 2
export CYCLONEDDS_URI="file://$SRC/config/dds/loopback.xml"
DDS="--domain $DOMAIN --dds-tag bench-record-$(hostname)-$$"

. "$SRC/bench/lib.sh"
RMEM_WANT=67108864 # bytes: the recorder's receive buffer request (tools/topic/twtp_record.c)
RMEM_OLD=$(cat /proc/sys/net/core/rmem_max)
restore_rmem() {
  [ "$(cat /proc/sys/net/core/rmem_max)" = "$RMEM_OLD" ] || echo "$RMEM_OLD" >/proc/sys/net/core/rmem_max
}
stop_record() {
  stop_all
  restore_rmem
}
trap 'stop_record' EXIT
trap 'stop_record; exit 130' INT TERM
if [ "$RMEM_OLD" -lt "$RMEM_WANT" ]; then
  if echo "$RMEM_WANT" 2>/dev/null >/proc/sys/net/core/rmem_max; then
    echo "bench_record: net.core.rmem_max raised from $RMEM_OLD to $RMEM_WANT B for the run"
  else
    echo "bench_record: net.core.rmem_max is $RMEM_OLD B (not root): the recorder gets less buffer than it asks for"
  fi
fi
# Datagrams the kernel dropped at process $1's UDP sockets (they overflowed).
udp_drops() {
  ss -uamp 2>/dev/null | awk -v p="pid=$1," 'index($0, p) { want = 1; next }
    want { if (match($0, /,d[0-9]+\)/)) n += substr($0, RSTART + 2, RLENGTH - 3); want = 0 } END { print n + 0 }'
}
# CPU seconds of process $1's thread named $2.
thread_cpu() {
  for t in /proc/"$1"/task/*; do
    awk -v hz="$(getconf CLK_TCK)" -v want="($2)" '{ c = $0; sub(/^[0-9]+ /, "", c); n = split(c, f, " ")
      if (f[1] == want) print (f[13] + f[14]) / hz }' "$t/stat" 2>/dev/null
  done | awk '{ s += $1 } END { print s + 0 }'
}
loadavg() { cut -d ' ' -f 1 /proc/loadavg; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

echo "bench_record: $VEHICLES vehicles at 100 Hz, $WINDOW s windows, $RUNS runs, on $(nproc) cores"
"$PLANT" run "$SRC/config/scenarios/paper_obstacle.json" --no-dds --fast --quiet --log "$OUT/states.jsonl" \
  >/dev/null 2>&1 || { echo "bench_record: the plant failed" >&2; exit 1; }

# Reference: ddsperf's throughput of SIZE-byte samples, as fast as it goes.
ddsperf -D 5 -i "$DOMAIN" sub >"$OUT/ddsperf.sub" 2>&1 &
PIDS="$PIDS $!"
ddsperf -D 5 -i "$DOMAIN" pub size "$SIZE" >/dev/null 2>&1
sleep 1
ref=$(awk '/samples\/s|kS\/s/ { l = $0 } END { print l }' "$OUT/ddsperf.sub")
echo "ddsperf reference (pub/sub, $SIZE B, loopback): $ref"

: >"$OUT/runs.txt"
for r in $(seq 1 "$RUNS"); do
  rec=$OUT/run$r.db
  rm -f "$rec" "$rec-wal" "$rec-shm"
  "$TOPIC" record --out "$rec" tiltwin/ChassisState $DDS 2>"$OUT/run$r.rec.err" &
  RP=$!
  PIDS="$PIDS $RP"
  "$PROBE" pub estimate --count 1 --hold-ms $(((WINDOW + 60) * 1000)) $DDS >/dev/null 2>&1 &
  PP=$!
  PIDS="$PIDS $PP"
  sleep 1
  la0=$(loadavg)
  t0=$(date +%s.%N)
  "$LOADGEN" --states "$OUT/states.jsonl" --vehicles "$VEHICLES" --window "$WINDOW" $DDS >"$OUT/run$r.lg" 2>&1
  sleep 1
  cpu=$(cpu_of "$RP")
  recv_cpu=$(thread_cpu "$RP" recvUC)
  kdrops=$(udp_drops "$RP")
  la1=$(loadavg)
  t1=$(date +%s.%N)
  stop_pid "$RP"
  stop_pid "$PP"
  n=$(sqlite3 "$rec" "SELECT count(*) FROM messages WHERE kind = 0")
  dropped=$(sqlite3 "$rec" "SELECT sum(d) FROM (SELECT (max(t_ns) - min(t_ns)) / 10000000 + 1 - count(*) AS d
    FROM messages WHERE kind = 0 GROUP BY vehicle_id)")
  span=$(sqlite3 "$rec" "SELECT (max(recv_ns) - min(recv_ns)) / 1e9 FROM messages WHERE kind = 0")
  bytes=$(wc -c <"$rec")
  sent_hz=$(jq -r '.send_rate_hz' "$OUT/run$r.lg" 2>/dev/null | tail -n 1)
  awk -v n="$n" -v d="$dropped" -v s="$span" -v c="$cpu" -v b="$bytes" -v v="$VEHICLES" -v hz="$sent_hz" -v t="$t0 $t1" \
    -v rc="$recv_cpu" -v k="$kdrops" -v la="$la0 $la1" \
    'BEGIN { split(t, w, " "); printf "%d %d %.0f %.3f %.0f %.0f %.0f %.0f %d %s\n", n, d, n / s, c / (w[2] - w[1]), b / n * 360000, hz, c / n * 1e9, rc / n * 1e9, k, la }' \
    >>"$OUT/runs.txt"
  echo "run $r: $(tail -n 1 "$OUT/runs.txt" | awk '{ printf "%d samples, %d dropped (%d datagrams dropped by the kernel), %d samples/s recorded (load sent %d/s), recorder %.2f cores, %.0f ns CPU/sample (%.0f of them the receive thread), %.0f MB per vehicle-hour, load average %s to %s", $1, $2, $9, $3, $6, $4, $7, $8, $5 / 1e6, $10, $11 }')"
done
echo "medians over $RUNS runs: samples/s $(awk '{ print $3 }' "$OUT/runs.txt" | median)," \
  "dropped $(awk '{ print $2 }' "$OUT/runs.txt" | median)," \
  "recorder cores $(awk '{ print $4 }' "$OUT/runs.txt" | median)," \
  "CPU ns/sample $(awk '{ print $7 }' "$OUT/runs.txt" | median)," \
  "MB per vehicle-hour $(awk '{ print $5 / 1e6 }' "$OUT/runs.txt" | median)," \
  "load sent/s $(awk '{ print $6 }' "$OUT/runs.txt" | median)"

# Replay at 10x into a second recorder.
rm -f "$OUT/replay.db"
"$TOPIC" record --out "$OUT/replay.db" tiltwin/ChassisState $DDS 2>"$OUT/replay.rec.err" &
RP=$!
PIDS="$PIDS $RP"
sleep 1
want=$(sqlite3 "$OUT/run1.db" "SELECT (max(recv_ns) - min(recv_ns)) / 1e10 FROM messages")
t0=$(date +%s.%N)
"$TOPIC" play "$OUT/run1.db" --rate 10 $DDS 2>"$OUT/replay.play.err" || echo "bench_record: play failed" >&2
t1=$(date +%s.%N)
sleep 1
stop_pid "$RP"
got=$(sqlite3 "$OUT/replay.db" "SELECT count(*) FROM messages WHERE kind = 0")
all=$(sqlite3 "$OUT/run1.db" "SELECT count(*) FROM messages WHERE kind = 0")
awk -v a="$t0" -v b="$t1" -v w="$want" -v g="$got" -v n="$all" \
  'BEGIN { printf "replay at 10x: %.2f s for a tenth of the recording (%.2f s), %d of %d samples recorded again, play %.0f samples/s\n", b - a, w, g, n, n / (b - a) }'
echo "load average after the replay: $(loadavg)"
