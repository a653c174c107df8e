#!/bin/sh
# campaign.sh: what the issue's speed goal is for: an experiment of many
# ten-second runs. Times N runs of config/scenarios/paper_obstacle.json
# stretched to 10 s (--duration 10, seeds 1..N, no DDS, as fast as it goes),
# three ways: one process per run one after the other; one process per run,
# one per core side by side; and the N runs as one fleet in one process per
# core. Prints the wall time and what 1000 runs would take at that pace
# (median of RUNS repetitions). ddsperf is not needed: nothing goes over DDS.
# Usage: bench/plant/campaign.sh BUILD_DIR [N] [RUNS]   (default 100 runs, 3 repetitions)
set -eu
build=${1:?usage: campaign.sh BUILD_DIR [N] [RUNS]}
n=${2:-100}
reps=${3:-3}
src=$(cd "$(dirname "$0")/../.." && pwd)
plant="$build/plant_ode/tiltwin-plant"
scen="$src/config/scenarios/paper_obstacle.json"
[ -x "$plant" ] || { echo "campaign.sh: $plant: not built" >&2; exit 2; }
cores=$(nproc)

now_ms() { date +%s%3N; }

# every run: the scenario stretched to 10 s, no DDS, as fast as it goes
flags="--no-dds --fast --quiet --duration 10"
plant_run() { "$plant" run "$scen" $flags "$@" >/dev/null; }

sequential() {
  i=1
  while [ "$i" -le "$n" ]; do plant_run --seed "$i"; i=$((i + 1)); done
}

parallel() {
  seq 1 "$n" | xargs -P "$cores" -I{} "$plant" run "$scen" $flags --seed {} >/dev/null
}

# the N runs as fleets of N / cores vehicles, one process per core
fleets() {
  per=$(((n + cores - 1) / cores))
  pids=""
  c=0
  while [ "$c" -lt "$cores" ]; do
    plant_run --fleet "$per" --seed "$((c + 1))" &
    pids="$pids $!"
    c=$((c + 1))
  done
  for p in $pids; do wait "$p"; done
}

# median wall time (ms) of reps runs of function $1
timed() {
  times=""
  r=0
  while [ "$r" -lt "$reps" ]; do
    t0=$(now_ms)
    "$1"
    times="$times $(($(now_ms) - t0))"
    r=$((r + 1))
  done
  echo "$times" | tr ' ' '\n' | grep . | sort -n | sed -n "$(((reps + 1) / 2))p"
}

echo "campaign: $n runs of 10 s (paper_obstacle, --duration 10), $cores cores, median of $reps; load $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-42s %10s %12s %16s\n" "how" "wall (s)" "x real time" "1000 runs (s)"
for how in sequential parallel fleets; do
  ms=$(timed "$how")
  awk -v how="$how" -v ms="$ms" -v n="$n" 'BEGIN {
    label = how == "sequential" ? "one process per run, one at a time" : how == "parallel" ? "one process per run, one per core" : "one fleet per core (N / cores vehicles)";
    printf "%-42s %10.2f %12.1f %16.1f\n", label, ms / 1000, n * 10 / (ms / 1000), ms / 1000 * 1000 / n }'
done
