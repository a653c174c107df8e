#!/bin/sh
# bench_campaign.sh: issue 15's speed goal, 1000 ten-second runs inproc in
# under 3 minutes on 2 cores: times tiltwin-campaign on
# config/campaigns/thousand.json with --jobs JOBS, REPS times, and prints each
# run's wall and CPU time (user + sys of the workers), their medians and the
# load average (other work on the machine lengthens the wall time, not the CPU
# time). Nothing goes over DDS, so no ddsperf reference is needed.
# usage: bench/campaign/bench_campaign.sh BUILD_DIR [JOBS] [REPS]   (default: nproc, 3)
set -eu
build=${1:?usage: bench_campaign.sh BUILD_DIR [JOBS] [REPS]}
jobs=${2:-$(nproc)}
reps=${3:-3}
src=$(cd "$(dirname "$0")/../.." && pwd)
prog=$build/tools/campaign/tiltwin-campaign
[ -x "$prog" ] || { echo "bench_campaign.sh: $prog: not built" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
now_ms() { date +%s%3N; }
# CPU s of this shell's children, from a file the `times` builtin wrote (its second line,
# "XmY.Zs XmY.Zs"; run in this shell, not in a $(...) subshell, whose children are others)
child_cpu() { awk 'NR == 2 { split($1, u, /[ms]/); split($2, s, /[ms]/); print u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$1"; }
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
i=1
while [ "$i" -le "$reps" ]; do
  times >"$tmp/c0"
  t0=$(now_ms)
  "$prog" "$src/config/campaigns/thousand.json" --out "$tmp/out" --jobs "$jobs" --no-plots \
    --progress-every 3600 2>/dev/null
  t1=$(now_ms)
  times >"$tmp/c1" # the parent waits for its workers, so their time is in its children's
  wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", (b - a) / 1000 }')
  cpu=$(awk -v a="$(child_cpu "$tmp/c0")" -v b="$(child_cpu "$tmp/c1")" 'BEGIN { printf "%.1f", b - a }')
  echo "run $i: 1000 runs in $wall s wall, $cpu s CPU, load average $(cut -d' ' -f1 /proc/loadavg)"
  echo "$wall $cpu" >>"$tmp/all"
  rm -rf "$tmp/out"
  i=$((i + 1))
done
w=$(cut -d' ' -f1 "$tmp/all" | median)
c=$(cut -d' ' -f2 "$tmp/all" | median)
echo "median of $reps: $w s wall (goal < 180 s) with --jobs $jobs; $c s CPU, $(awk -v c="$c" 'BEGIN { printf "%.0f", c / 2 }') s of it on each of 2 cores"
