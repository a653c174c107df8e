#!/bin/sh
# bench.sh: the `make bench` driver. Runs every benchmark program built under
# BUILD_DIR/bench/*/ (the bench_* executables; each prints medians of several
# runs), then the system benchmark of the real processes over DDS
# (bench/system/bench_system.sh), with the plant's campaign of ten-second runs
# (bench/plant/campaign.sh) and tiltwin-campaign's 1000 runs
# (bench/campaign/bench_campaign.sh) between them, then the HTTP side's cost
# (bench/http/bench_http.sh) and DDS Security's (bench/security/bench_security.sh).
# Exit status 1 when any failed.
# usage: scripts/bench.sh [BUILD_DIR]   (default: build)
set -u
BUILD=${1:-build}
SRC=$(cd "$(dirname "$0")/.." && pwd)
[ -d "$BUILD/bench" ] || { echo "bench.sh: $BUILD/bench: not built (run make build)" >&2; exit 2; }
BUILD=$(cd "$BUILD" && pwd)
cd "$SRC" || exit 2 # some benchmarks find config/ relative to the source tree
echo "tiltwin benchmarks on $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
status=0
for exe in "$BUILD"/bench/*/bench_*; do
  [ -f "$exe" ] && [ -x "$exe" ] || continue
  echo
  echo "== $(basename "$exe")"
  "$exe" || { echo "bench.sh: $(basename "$exe") failed" >&2; status=1; }
done
echo
echo "== plant campaign (bench/plant/campaign.sh)"
sh "$SRC/bench/plant/campaign.sh" "$BUILD" || { echo "bench.sh: the plant campaign failed" >&2; status=1; }
echo
echo "== fault campaign (bench/campaign/bench_campaign.sh)"
sh "$SRC/bench/campaign/bench_campaign.sh" "$BUILD" 2 || { echo "bench.sh: the campaign benchmark failed" >&2; status=1; }
echo
echo "== system (bench/system/bench_system.sh)"
sh "$SRC/bench/system/bench_system.sh" "$BUILD" || { echo "bench.sh: the system benchmark failed" >&2; status=1; }
echo
echo "== HTTP (bench/http/bench_http.sh)"
sh "$SRC/bench/http/bench_http.sh" "$BUILD" || { echo "bench.sh: the HTTP benchmark failed" >&2; status=1; }
echo "== security (bench/security/bench_security.sh)"
sh "$SRC/bench/security/bench_security.sh" "$BUILD" || { echo "bench.sh: the security benchmark failed" >&2; status=1; }
exit $status
