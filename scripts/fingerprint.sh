#!/bin/sh
# fingerprint.sh: what a behaviour-preserving change must leave byte-identical.
# Runs every shipped scenario through the plant (no DDS, fast), the demo fleet
# as one run, the twin's engine over each of those logs (tw_engine_replay's
# checksum of every estimate) and the reproduction's table; writes them to
# OUT_DIR and prints one sha256 line each. Compare two builds with
#   scripts/fingerprint.sh build-a /tmp/a > a.txt; scripts/fingerprint.sh build-b /tmp/b > b.txt; diff a.txt b.txt
# usage: scripts/fingerprint.sh BUILD_DIR OUT_DIR
set -eu
[ $# -eq 2 ] || { echo "usage: fingerprint.sh BUILD_DIR OUT_DIR" >&2; exit 2; }
build=$(cd "$1" && pwd) || exit 2
mkdir -p "$2" && out=$(cd "$2" && pwd) || exit 2
src=$(cd "$(dirname "$0")/.." && pwd)
plant=$build/plant_ode/tiltwin-plant
replay=$build/bench/system/tw_engine_replay
repro=$build/reproduce/tiltwin-reproduce
for exe in "$plant" "$replay" "$repro"; do
  [ -x "$exe" ] || { echo "fingerprint.sh: $exe: not built" >&2; exit 2; }
done

# The estimates checksum only: the costs beside it are timings.
replay_sum() {
  "$replay" "$1" 3 | sed -n 's/.*estimates checksum \([0-9a-f]*\).*/\1/p'
}

scen=$src/config/scenarios
for f in "$scen"/*.json "$src"/tests/plant/data/*.json; do
  name=$(basename "$f" .json)
  "$plant" run "$f" --no-dds --fast --quiet --log "$out/$name.jsonl" >/dev/null 2>&1 ||
    { echo "fingerprint.sh: $f: the plant failed" >&2; exit 1; }
  printf '%s  log %s\n' "$(sha256sum <"$out/$name.jsonl" | cut -c1-16)" "$name"
done
"$plant" run "$scen/demo/obstacle.json" "$scen/demo/slope.json" "$scen/demo/idle.json" \
  --no-dds --fast --quiet --log "$out/demo.jsonl" >/dev/null 2>&1 ||
  { echo "fingerprint.sh: the demo fleet failed" >&2; exit 1; }
printf '%s  log demo fleet\n' "$(sha256sum <"$out/demo.jsonl" | cut -c1-16)"
for name in paper_obstacle slope_tipover rough_ground tilt_table drive_flat; do
  printf '%s  engine replay %s\n' "$(replay_sum "$out/$name.jsonl")" "$name"
done
"$repro" --out "$out/reproduction" --no-plots >"$out/reproduce.txt" 2>&1 ||
  { echo "fingerprint.sh: tiltwin-reproduce failed" >&2; exit 1; }
printf '%s  reproduction table.md\n' "$(sha256sum <"$out/reproduction/table.md" | cut -c1-16)"
printf '%s  reproduction stdout\n' "$(sha256sum <"$out/reproduce.txt" | cut -c1-16)"
# reproduce.json names the scenario files by path: the checkout's is left out.
printf '%s  reproduction reproduce.json\n' "$(sed "s#$src#SRC#g" "$out/reproduction/reproduce.json" | sha256sum | cut -c1-16)"
for f in "$out"/reproduction/runs/*.csv; do
  printf '%s  reproduction run %s\n' "$(sha256sum <"$f" | cut -c1-16)" "$(basename "$f")"
done
