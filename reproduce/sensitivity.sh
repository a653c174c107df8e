#!/bin/sh
# sensitivity.sh: how the plant-against-model agreement of tiltwin-reproduce
# depends on the obstacle, which the paper does not give. Runs the nine
# situations (quick mode) with the hump of paper_obstacle.json at each radius
# given (height kept), and prints one Markdown row per radius: the change
# rates of the average acceleration (plant / model CVODE) per adjustment and
# the series' mean errors. docs/reproduction.md, "How much the obstacle matters".
# Usage: reproduce/sensitivity.sh BUILD_DIR RADIUS_M...
set -eu
build=${1:?usage: sensitivity.sh BUILD_DIR RADIUS_M...}
shift
[ $# -gt 0 ] || { echo "sensitivity.sh: no radius given" >&2; exit 2; }
src=$(cd "$(dirname "$0")/.." && pwd)
exe="$build/reproduce/tiltwin-reproduce"
[ -x "$exe" ] || { echo "sensitivity.sh: $exe: not built" >&2; exit 2; }
work=$(mktemp -d /tmp/tiltwin-sensitivity.XXXXXX)
trap 'rm -rf "$work"' EXIT INT TERM

echo "| hump radius (m) | tilt_lift | tilt_shorten | other_lift | other_shorten | steer_toward | steer_away | series errors (%) |"
echo "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |"
for r in "$@"; do
  mkdir -p "$work/s" "$work/chassis"
  cp "$src"/config/scenarios/paper_*.json "$work/s/"
  cp "$src"/config/chassis/*.json "$work/chassis/"
  # the hump's radius; the chassis path stays relative (../chassis/)
  sed -i "s#\"radius\": \[[0-9.]*, \"m\"\]#\"radius\": [$r, \"m\"]#" "$work/s/paper_obstacle.json"
  grep -q "\"radius\": \[$r, \"m\"\]" "$work/s/paper_obstacle.json" ||
    { echo "sensitivity.sh: no hump radius in paper_obstacle.json to change" >&2; exit 1; }
  "$exe" --quick --no-plots --scenarios "$work/s" --out "$work/out" >/dev/null
  # table.md: the main table's change columns (plant, CVODE: cells 17, 18),
  # then the series errors' table (CVODE: cell 2)
  awk -F'|' -v r="$r" '
    function trim(x) { gsub(/^ +| +$/, "", x); return x }
    /^\| [123] \| [a-z_]+ \|/ && trim($18) != "-" { row = row " | " trim($18) " / " trim($19) }
    /^\| [123] \| [0-9.]+ \| [0-9.]+ \| [0-9.]+ \|$/ { err = err (err == "" ? "" : " / ") trim($3) }
    END { print "| " r row " | " err " |" }' "$work/out/table.md"
  rm -rf "$work/s" "$work/out"
done
