#!/bin/sh
# bench_system.sh: the fleet benchmark of the real tiltwin-twin and
# tiltwin-monitor over DDS on loopback (issue 5, "Speed"). Records plant
# states once (tiltwin-plant --no-dds --fast --log), then:
#   1. ddsperf ping/pong round trip (reference), with config/dds/loopback.xml,
#      as fast as it goes and paced at 100 Hz (one vehicle's rate);
#   2. fleet sizes 10, 100, 250, 500, 1000, 2000, ... at 100 Hz per vehicle,
#      tw_loadgen against a fresh tiltwin-twin, RUNS runs each; sizes above
#      1000 only while every run of the previous size kept up (tw_benchreport
#      check: the nominal load delivered, 99 % estimated, none skipped in
#      the whole run; README.md); all of it for
#      the twin as it ships (the loopback configuration; the twin batches
#      its estimates per take, Internal/WriteBatch: config "default"), with
#      each estimate sent at once (--no-write-batch: "unbatched"), with two
#      worker threads (--threads 2); and as from site gateways (tw_loadgen
#      --gateway: 100 vehicles of one shard bucket a batch, WriteBatch on
#      its side too: twin config "gateway"); tw_loadgen times every 10th
#      vehicle (--timed-every), every vehicle's estimates are counted; on
#      request (not in the default list: each configuration adds about as
#      long again) the twin's DDS path alone, tw_nulltwin instead of the
#      twin, as "default" (config "null") and as "gateway" ("nullgateway"),
#      with, as its reference, ddsperf's subscriber CPU per sample;
#   3. alert latency: tiltwin-twin + tiltwin-monitor, tw_loadgen replays the
#      slope_tipover states ALERT_RUNS times; again with the monitor's alert
#      log on tmpfs (/dev/shm) to show what its fsync costs;
#      and one fsync'ed append alone where each alert log lives, the disk
#      idle between appends as between alerts (tw_fsync_probe);
#   4. the monitor's cost: tiltwin-twin + tiltwin-monitor, tw_loadgen with
#      MON_VEHICLES vehicles, RUNS runs: the monitor's CPU per sample it took
#      (states and estimates), beside ddsperf's subscriber of the same run;
#   5. ddsperf again; then the table of medians (tw_benchreport), with
#      ddsperf's subscriber CPU per sample receiving 100 000 samples/s one
#      datagram each and as ddsperf packs them, each run twice before the
#      fleet runs and twice after them;
#   6. the twin's engine alone on the same load, without DDS (tw_engine_replay):
#      the per-sample cost that bounds the fleet one core can serve;
#   7. last line, issue 17's summary (tw_benchreport summary): "fleet:
#      kept_up=N batched_kept_up=M twin_us_per_sample=X ... dds_us_per_sample=E
#      ddsperf_sub_us=F ddsperf_sub_batched_us=G".
# usage: bench_system.sh BUILD_DIR [OUT_DIR]
# Environment: TILTWIN_BENCH_RUNS (3), TILTWIN_BENCH_WINDOW (10 s),
# TILTWIN_BENCH_FLEETS ("10 100 250 500 1000 2000 5000"), TILTWIN_BENCH_ALERT_RUNS (20),
# TILTWIN_BENCH_DOMAIN (first of the 3 domain ids used, 200),
# TILTWIN_BENCH_TWIN_CONFIGS ("default unbatched threads2 gateway shards2"; also "null" and
# "nullgateway"), TILTWIN_BENCH_ONLY ("fleet": only the fleet runs and the table, no ddsperf,
# alert or engine runs; but the ddsperf subscriber when a null configuration ran;
# "monitor": only ddsperf's subscriber and the monitor's runs),
# TILTWIN_BENCH_MON_VEHICLES (250: the monitor's fleet),
# TILTWIN_BENCH_TWIN (the tiltwin-twin to measure, default BUILD_DIR's: for
# before/after comparisons in one session).
# Every process it starts is stopped by pid on exit. Traffic stays on loopback.
set -u

BUILD=${1:?usage: bench_system.sh BUILD_DIR [OUT_DIR]}
BUILD=$(cd "$BUILD" && pwd) || exit 2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${2:-$BUILD/bench/system/out}
RUNS=${TILTWIN_BENCH_RUNS:-3}
WINDOW=${TILTWIN_BENCH_WINDOW:-10}
FLEETS=${TILTWIN_BENCH_FLEETS:-"10 100 250 500 1000 2000 5000"}
ALERT_RUNS=${TILTWIN_BENCH_ALERT_RUNS:-20}
MON_VEHICLES=${TILTWIN_BENCH_MON_VEHICLES:-250}
DOMAIN=${TILTWIN_BENCH_DOMAIN:-200}
PING_S=5
PING_SIZE=320 # bytes: about one serialized ChassisState
# ddsperf_sub: samples/s (1000 vehicles at 100 Hz), size (bytes: a
# ChassisState's CDR payload, 8-byte aligned), keys (the vehicles), seconds
SUB_RATE=100000 SUB_SIZE=352 SUB_KEYS=1000 SUB_S=8

PLANT=$BUILD/plant_ode/tiltwin-plant
TWIN=${TILTWIN_BENCH_TWIN:-$BUILD/twin/tiltwin-twin}
MON=$BUILD/monitor/tiltwin-monitor
LOADGEN=$BUILD/bench/system/tw_loadgen
NULLTWIN=$BUILD/bench/system/tw_nulltwin
REPORT=$BUILD/bench/system/tw_benchreport
REPLAY=$BUILD/bench/system/tw_engine_replay
FSYNC=$BUILD/bench/system/tw_fsync_probe
for exe in "$PLANT" "$TWIN" "$MON" "$LOADGEN" "$NULLTWIN" "$REPORT" "$REPLAY" "$FSYNC"; do
  [ -x "$exe" ] || { echo "bench_system: $exe: not built" >&2; exit 2; }
done
command -v ddsperf >/dev/null || { echo "bench_system: ddsperf not found (Debian package cyclonedds-tools)" >&2; exit 2; }

mkdir -p "$OUT" || exit 2
RESULTS=$OUT/results.jsonl
: >"$RESULTS"
# Same loopback configuration for every process; a discovery tag of this run
# keeps other runs on the same domain ids out.
export CYCLONEDDS_URI="file://$SRC/config/dds/loopback.xml"
TAG="bench-$(hostname)-$$"
DDS="--dds-tag $TAG"
# Write batching for tw_loadgen as a gateway (config "gateway"; the twin
# batches its own writes, flushed after each batch it takes).
WRITEBATCH="<Internal><WriteBatch>true</WriteBatch></Internal>"
TWIN_CONFIGS=${TILTWIN_BENCH_TWIN_CONFIGS:-"default unbatched threads2 gateway shards2"}
GATEWAY=100 # vehicles per gateway batch (config "gateway")
ONLY=${TILTWIN_BENCH_ONLY:-all}

. "$SRC/bench/lib.sh"
trap 'stop_all' EXIT
trap 'stop_all; exit 130' INT TERM

now_s() { date +%s.%N; }

# Busy and total jiffies of all cores (/proc/stat), "busy total".
cpu_jiffies() {
  awk '/^cpu / { print $2 + $3 + $4 + $7 + $8 + $9, $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9; exit }' /proc/stat
}

# Cores busy between two cpu_jiffies readings.
busy_cores() {
  echo "$1 $2" | awk -v n="$(nproc)" '{ print ($4 > $2) ? n * ($3 - $1) / ($4 - $2) : 0 }'
}

record() {
  "$PLANT" run "$SRC/config/scenarios/$1.json" --no-dds --fast --quiet --log "$OUT/$1.jsonl" >"$OUT/$1.plant.txt" 2>&1 ||
    { echo "bench_system: recording $1 failed (see $OUT/$1.plant.txt)" >&2; exit 1; }
}

# ddsperf round trip for PING_S s in its own domain, the pong side taking
# in a listener (ddsperf's default) or after a waitset wakes (as the twin and
# the monitor do), pinging as fast as it goes (RATE max) or at RATE (e.g.
# 100Hz, the pace of one vehicle's states: processes that sleep between
# samples wake slower); one JSON line per one-second report into RESULTS.
# usage: ddsperf_ping LABEL listener|waitset [RATE]
ddsperf_ping() {
  rate=${3:-max}
  f="$OUT/ping-$1-$2-$rate.txt"
  ddsperf -D $((PING_S + 4)) -i $((DOMAIN + 2)) pong "$2" >"$OUT/pong-$1-$2-$rate.txt" 2>&1 &
  pp=$!
  PIDS="$PIDS $pp"
  if [ "$rate" = max ]; then
    ddsperf -D "$PING_S" -i $((DOMAIN + 2)) ping size $PING_SIZE "$2" >"$f" 2>&1
  else
    ddsperf -D "$PING_S" -i $((DOMAIN + 2)) ping "$rate" size $PING_SIZE "$2" >"$f" 2>&1
  fi
  stop_pid "$pp"
  awk -v size=$PING_SIZE -v mode="$2" -v rate="$rate" '/ size [0-9]+ .* 50% / {
      for (i = 1; i < NF; i++) { v = $(i + 1); sub(/us$/, "", v); if ($i == "50%") p50 = v; if ($i == "99%") p99 = v }
      printf "{\"kind\":\"ddsperf\",\"mode\":\"%s\",\"rate\":\"%s\",\"size\":%d,\"p50_us\":%s,\"p99_us\":%s}\n", mode, rate, size, p50, p99 }' \
    "$f" >>"$RESULTS"
}

# UDP datagrams the kernel has delivered to every socket of the host
# (/proc/net/snmp, Udp InDatagrams).
udp_in() {
  awk '$1 == "Udp:" { if (seen) print $2; seen = 1 }' /proc/net/snmp
}

# ddsperf's own subscriber, the reference of the twin's DDS path alone
# (configs null*): a ddsperf publisher sends SUB_RATE samples/s of SUB_SIZE
# bytes over SUB_KEYS keys, best effort, for SUB_S s in its own domain;
# ddsperf sub takes them after a waitset wakes (as the twin). PACKING
# single: both with Cyclone's General/MaxMessageSize at 600 bytes, so each
# sample travels in a datagram of its own, as tw_loadgen sends states
# without gateways; ddsperf: as ddsperf packs them (it batches its writes
# and flushes them after each millisecond's sleep, some 30 samples a
# datagram at this rate), the gateways' case. Its CPU time (/proc: every
# thread) from 2 s after the start to 1 s before the end, over the samples
# its one-second reports count in that stretch, the publisher's over the
# same samples (best effort: no acknowledgements, unlike the estimates),
# and the datagrams received meanwhile (nothing else runs then); one JSON
# line into RESULTS.
# usage: ddsperf_sub PACKING
ddsperf_sub() {
  f="$OUT/ddsperf-sub-$1.txt" uri=$CYCLONEDDS_URI
  [ "$1" = single ] && uri="$uri,<General><MaxMessageSize>600B</MaxMessageSize></General>"
  t_sub=$(now_s)
  CYCLONEDDS_URI=$uri ddsperf -D $((SUB_S + 3)) -i $((DOMAIN + 2)) -u -n $SUB_KEYS sub waitset >"$f" 2>&1 &
  dsub=$!
  PIDS="$PIDS $dsub"
  sleep 1 # discovery
  CYCLONEDDS_URI=$uri ddsperf -D "$SUB_S" -i $((DOMAIN + 2)) -u -n $SUB_KEYS pub ${SUB_RATE}Hz size $SUB_SIZE \
    >"$OUT/ddsperf-pub-$1.txt" 2>&1 &
  dpub=$!
  PIDS="$PIDS $dpub"
  sleep 2
  c0=$(cpu_of "$dsub") p0=$(cpu_of "$dpub") d0=$(udp_in) t0=$(now_s)
  sleep $((SUB_S - 3))
  c1=$(cpu_of "$dsub") p1=$(cpu_of "$dpub") d1=$(udp_in) t1=$(now_s)
  wait "$dpub"
  PIDS=$(echo " $PIDS " | sed "s/ $dpub / /")
  stop_pid "$dsub"
  # reports "[pid] T  size S total N lost L delta D lost L rate ...": those
  # whose second lies inside [t0, t1] (T: s since the subscriber started)
  awk -v a="$t0" -v b="$t1" -v ts="$t_sub" -v c0="$c0" -v c1="$c1" -v p0="$p0" -v p1="$p1" -v rate="$SUB_RATE" -v size="$SUB_SIZE" \
    -v keys="$SUB_KEYS" -v packing="$1" -v dg="$((d1 - d0))" '$3 == "size" && $2 - 1 >= a - ts && $2 <= b - ts { n += $10; lost += $12; s++ }
    END { if (s == 0 || n == 0 || dg <= 0) exit 1
      cores = (c1 - c0) / (b - a); pcores = (p1 - p0) / (b - a); got = n / s; dhz = dg / (b - a)
      printf "{\"kind\":\"ddsperf_sub\",\"mode\":\"waitset\",\"packing\":\"%s\",\"size\":%d,\"keys\":%d,\"rate_asked_hz\":%d,\"rate_hz\":%.0f,\"datagrams_hz\":%.0f,\"samples_per_datagram\":%.2f,\"lost\":%d,\"reports\":%d,\"sub_cores\":%.3f,\"us_per_sample\":%.2f,\"pub_cores\":%.3f,\"pub_us_per_sample\":%.2f}\n", packing, size, keys, rate, got, dhz, got / dhz, lost, s, cores, 1e6 * cores / got, pcores, 1e6 * pcores / got }' \
    "$f" >>"$RESULTS" || echo "bench_system: ddsperf sub reported nothing in its window (see $f)" >&2
}

# ddsperf_sub with each packing, twice (WHEN: words for the progress line).
# usage: ddsperf_subs WHEN
ddsperf_subs() {
  for packing in single ddsperf single ddsperf; do
    echo "bench_system: ddsperf subscriber$1, $SUB_RATE samples/s, packing $packing" >&2
    ddsperf_sub $packing
  done
}

# twin_start NAME ARGS: a tiltwin-twin (or twin_exe: tw_nulltwin), with the
# loopback configuration of every process (its write batching is its own), whose
# counters go to $base.NAME.txt every 0.5 s, each line stamped by the twin
# itself with its time and CPU time (t_s, cpu_s) to cut them to the window;
# sets tp. Not stamped here: a date and an awk per line, two processes every
# 0.5 s, took the twin's latency p99 at 250 vehicles from 0.14-0.20 ms to
# 2.1-2.2 ms on this VM.
twin_start() {
  "${twin_exe:-$TWIN}" --domain "$DOMAIN" $DDS $2 --stats-every 0.5 2>"$base.$1.txt" &
  tp=$!
  PIDS="$PIDS $tp"
}

# The twin's last counters line in $base.NAME.txt, or null.
twin_counters() {
  tw=$(grep '^{' "$base.$1.txt" | tail -n 1)
  echo "${tw:-null}"
}

# One fleet run: a fresh twin (CONFIG: default, as it ships; unbatched:
# --no-write-batch; threads2: --threads 2; gateway: tw_loadgen batching as
# site gateways; shards2: two twins, --shard 0/2 and 1/2, their CPU and
# counters added up; null, nullgateway: tw_nulltwin as default, as gateway),
# tw_loadgen with N vehicles; one JSON line. twin_rss_kib: the twins' resident
# memory at the end of the load (VmRSS).
# usage: fleet_run N RUN CONFIG
fleet_run() {
  n=$1 r=$2 base="$OUT/fleet-$3-$1-$2"
  twin_args="" lg_uri=$CYCLONEDDS_URI lg_args="" shards=1 twin_exe=$TWIN
  case $3 in
    null) twin_exe=$NULLTWIN ;;
    nullgateway) twin_exe=$NULLTWIN lg_uri="$CYCLONEDDS_URI,$WRITEBATCH" lg_args="--gateway $GATEWAY" ;;
    unbatched) twin_args="--no-write-batch" ;;
    threads2) twin_args="--threads 2" ;;
    gateway) lg_uri="$CYCLONEDDS_URI,$WRITEBATCH" lg_args="--gateway $GATEWAY" ;;
    shards2) twin_args="--shard 0/2" shards=2 ;;
  esac
  twin_start twin "$twin_args"
  tp1=$tp
  if [ "$shards" = 2 ]; then
    twin_start twin2 "--shard 1/2"
    tp2=$tp
  fi
  t0=$(now_s)
  j0=$(cpu_jiffies)
  CYCLONEDDS_URI=$lg_uri "$LOADGEN" --states "$OUT/paper_obstacle.jsonl" --vehicles "$n" --window "$WINDOW" \
    --domain "$DOMAIN" $DDS $lg_args >"$base.loadgen.json" 2>"$base.loadgen.txt"
  lrc=$?
  cpu=$(cpu_of "$tp1") rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$tp1/status" 2>/dev/null)
  if [ "$shards" = 2 ]; then
    cpu=$(awk -v a="$cpu" -v b="$(cpu_of "$tp2")" 'BEGIN { print a + b }')
    rss=$(awk -v a="${rss:-0}" -v b="$(awk '/^VmRSS:/ { print $2 }' "/proc/$tp2/status" 2>/dev/null)" 'BEGIN { print a + b }')
  fi
  wall=$(awk -v a="$t0" -v b="$(now_s)" 'BEGIN { print b - a }')
  busy=$(busy_cores "$j0" "$(cpu_jiffies)")
  stop_pid "$tp1"
  tw=$(twin_counters twin) tw2=null stats="$base.twin.txt"
  if [ "$shards" = 2 ]; then
    stop_pid "$tp2"
    tw2=$(twin_counters twin2) stats="$stats $base.twin2.txt"
  fi
  lg=$(cat "$base.loadgen.json")
  [ "$lrc" -eq 0 ] && [ -n "$lg" ] || lg=null
  win=null
  # shellcheck disable=SC2086 # one argument per twin's stats file
  [ "$lg" = null ] || win=$("$REPORT" window $stats "$base.loadgen.json") || win=null
  printf '{"kind":"fleet","twin_config":"%s","vehicles":%s,"run":%s,"twin_cpu_s":%s,"twin_wall_s":%s,"twin_rss_kib":%s,"machine_busy":%s,"loadgen":%s,"twin":%s,"twin2":%s,"twin_window":%s}\n' \
    "$3" "$n" "$r" "$cpu" "$wall" "${rss:-null}" "$busy" "$lg" "$tw" "$tw2" "$win" >>"$RESULTS"
  echo "  fleet $3 $n run $r: $(cut -c1-160 "$base.loadgen.json" 2>/dev/null)" >&2
}

# alert_runs LABEL LOGDIR: twin + monitor (alert log in LOGDIR), ALERT_RUNS tip-overs.
alert_runs() {
  base="$OUT/alert-$1"
  log="$2/tiltwin-bench-alerts-$$.jsonl"
  rm -f "$log"
  "$TWIN" --domain $((DOMAIN + 1)) $DDS 2>"$base.twin.txt" &
  tp=$!
  "$MON" --domain $((DOMAIN + 1)) $DDS --no-view --log "$log" >"$base.monitor.txt" 2>&1 &
  mp=$!
  PIDS="$PIDS $tp $mp"
  sleep 1 # twin and monitor discover each other
  "$LOADGEN" --mode alert --states "$OUT/slope_tipover.jsonl" --runs "$ALERT_RUNS" --readers 2 \
    --domain $((DOMAIN + 1)) $DDS >"$base.loadgen.json" 2>"$base.loadgen.txt"
  lrc=$?
  stop_pid "$mp"
  stop_pid "$tp"
  mv -f "$log" "$base.alerts.jsonl" 2>/dev/null
  if [ "$lrc" -eq 0 ]; then
    sed "s|^{|{\"kind\":\"alert\",\"log\":\"$3\",|" "$base.loadgen.json" >>"$RESULTS"
  else
    echo "bench_system: alert runs failed (see $base.loadgen.txt)" >&2
  fi
}

# fsync_probe LABEL DIR: one fsync'ed alert-sized append in DIR, the disk idle
# 0.7 s before each as between two alerts (tw_fsync_probe, 10 of them), alone,
# for the alert goal of issue 17; one JSON line with the alert group's LABEL.
fsync_probe() {
  p=$("$FSYNC" "$2" 10 700) || { echo "bench_system: tw_fsync_probe in $2 failed" >&2; return; }
  echo "$p" | sed "s|^{|{\"kind\":\"fsync\",\"log\":\"$1\",|" >>"$RESULTS"
}

# monitor_run RUN: a fresh twin and monitor (its alert log on tmpfs where
# there is one: the alerts are not what is measured), tw_loadgen playing the
# obstacle recording for MON_VEHICLES vehicles; the monitor's CPU time over
# its whole run (cpu_of, just before it stops) over the states and estimates
# its summary at exit says it accepted; one JSON line into RESULTS.
monitor_run() {
  base="$OUT/monitor-$1" logdir=$OUT
  [ -d /dev/shm ] && [ -w /dev/shm ] && logdir=/dev/shm
  log="$logdir/tiltwin-bench-monitor-$$.jsonl"
  rm -f "$log"
  "$TWIN" --domain "$DOMAIN" $DDS 2>"$base.twin.txt" &
  tp=$!
  "$MON" --domain "$DOMAIN" $DDS --no-view --log "$log" >"$base.monitor.txt" 2>&1 &
  mp=$!
  PIDS="$PIDS $tp $mp"
  sleep 1 # discovery
  "$LOADGEN" --states "$OUT/paper_obstacle.jsonl" --vehicles "$MON_VEHICLES" --window "$WINDOW" \
    --domain "$DOMAIN" $DDS >"$base.loadgen.json" 2>"$base.loadgen.txt" ||
    echo "bench_system: tw_loadgen failed in the monitor's run $1 (see $base.loadgen.txt)" >&2
  cpu=$(cpu_of "$mp")
  stop_pid "$mp"
  stop_pid "$tp"
  rm -f "$log"
  # its summary: "  states: N accepted, ..." and "  estimates: N accepted, ..."
  awk -v cpu="$cpu" -v n="$MON_VEHICLES" -v r="$1" '$1 == "states:" { s = $2 } $1 == "estimates:" { e = $2 }
    END { if (s + e == 0) exit 1
      printf "{\"kind\":\"monitor\",\"vehicles\":%d,\"run\":%d,\"cpu_s\":%s,\"states\":%d,\"estimates\":%d,\"us_per_sample\":%.2f}\n", n, r, cpu, s, e, 1e6 * cpu / (s + e) }' \
    "$base.monitor.txt" >>"$RESULTS" || echo "bench_system: no monitor summary in $base.monitor.txt" >&2
}

# RUNS monitor runs.
monitor_runs() {
  r=1
  while [ "$r" -le "$RUNS" ]; do
    echo "bench_system: the monitor, $MON_VEHICLES vehicles, run $r" >&2
    monitor_run "$r"
    r=$((r + 1))
  done
}

# The monitor's runs and ddsperf's subscriber (one datagram a sample) of
# this run, medians: one line.
monitor_line() {
  awk '/"kind":"monitor"/ { if (match($0, /"us_per_sample":[0-9.]+/)) m[nm++] = substr($0, RSTART + 16, RLENGTH - 16) }
    /"kind":"ddsperf_sub"/ && /"packing":"single"/ { if (match($0, /"us_per_sample":[0-9.]+/)) d[nd++] = substr($0, RSTART + 16, RLENGTH - 16) }
    function med(a, n,   i, j, t) { for (i = 1; i < n; i++) for (j = i; j > 0 && a[j - 1] + 0 > a[j] + 0; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
      return n == 0 ? "nan" : a[int((n - 1) / 2)] } # nearest rank: the lower middle
    END { printf "monitor: %s us of CPU per sample it took (states and estimates; median of %d runs at %s vehicles), ddsperf subscriber %s us per sample one datagram each (median of %d)\n", med(m, nm), nm, veh, med(d, nd), nd }' \
    veh="$MON_VEHICLES" "$RESULTS"
}

printf '{"kind":"machine","cores":%s,"load_start":"%s"}\n' "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" >>"$RESULTS"
echo "bench_system: recording plant states" >&2
record paper_obstacle
record slope_tipover
if [ "$ONLY" != fleet ]; then
  echo "bench_system: ddsperf round trip" >&2
  ddsperf_ping before listener
  ddsperf_ping before waitset
  ddsperf_ping before listener 100Hz
  ddsperf_ping before waitset 100Hz
fi
# ddsperf's subscriber, twice before the fleet runs and twice after (this
# VM's speed drifts within minutes): always, but with TILTWIN_BENCH_ONLY=fleet
# only when a null configuration runs, as their reference
case "$ONLY: $TWIN_CONFIGS " in
  monitor:*)
    ddsperf_subs ""
    monitor_runs
    monitor_line
    exit 0 ;;
  fleet:*" null"*) SUB=yes ;;
  fleet:*) SUB=no ;;
  *) SUB=yes ;;
esac
if [ "$SUB" = yes ]; then
  ddsperf_subs ""
fi
for config in $TWIN_CONFIGS; do
  for n in $FLEETS; do
    echo "bench_system: fleet of $n vehicles, twin configuration $config, $RUNS runs" >&2
    r=1
    while [ "$r" -le "$RUNS" ]; do
      fleet_run "$n" "$r" "$config"
      r=$((r + 1))
    done
    # Sizes up to the goal of 1000 always run (their counters show where the
    # twin's time goes); larger ones only while every run keeps up.
    if ! "$REPORT" check "$RESULTS" "$n" "$config" && [ "$n" -ge 1000 ]; then break; fi
  done
done
if [ "$SUB" = yes ]; then
  ddsperf_subs " again"
fi
if [ "$ONLY" = fleet ]; then
  printf '{"kind":"machine","load_end":"%s"}\n' "$(cut -d' ' -f1-3 /proc/loadavg)" >>"$RESULTS"
  "$REPORT" table "$RESULTS"
  echo "(raw results: $RESULTS)"
  exit 0
fi
echo "bench_system: alert latency, $ALERT_RUNS tip-overs" >&2
alert_runs disk "$OUT" "disk ($OUT)"
fsync_probe "disk ($OUT)" "$OUT"
# The same with the log on tmpfs, where fsync costs next to nothing: the
# difference is what the monitor's durable log costs.
if [ -d /dev/shm ] && [ -w /dev/shm ]; then
  echo "bench_system: alert latency, alert log on tmpfs" >&2
  alert_runs tmpfs /dev/shm "tmpfs (/dev/shm)"
  fsync_probe "tmpfs (/dev/shm)" /dev/shm
fi
monitor_runs
echo "bench_system: ddsperf round trip again" >&2
ddsperf_ping after listener
ddsperf_ping after waitset
ddsperf_ping after listener 100Hz
ddsperf_ping after waitset 100Hz
printf '{"kind":"machine","load_end":"%s"}\n' "$(cut -d' ' -f1-3 /proc/loadavg)" >>"$RESULTS"
echo "bench_system: the twin's engine alone" >&2
"$REPLAY" "$OUT/paper_obstacle.jsonl" 1000 >"$OUT/engine.txt" 2>&1 || echo "bench_system: tw_engine_replay failed" >&2
echo
"$REPORT" table "$RESULTS"
monitor_line
cat "$OUT/engine.txt"
echo "(raw results: $RESULTS)"
# tw_engine_replay's "per sample  9.88 us (wall, one thread) ..." line
engine_us=$(awk '$1 == "per" && $2 == "sample" { print $3; exit }' "$OUT/engine.txt")
"$REPORT" summary "$RESULTS" "${engine_us:-0}"
