#!/bin/sh
# run_reproduce.sh: runs tiltwin-reproduce --quick --out DIR, checks what it
# wrote (JSON, table.md, runs/*.csv, the three PNG figures) with
# check_reproduce, checks --no-plots, and that a missing scenarios folder,
# an --out onto a file and a bad scenario file give one line on stderr and
# exit status 2 (the options themselves: run_reproduce_cli.sh).
# Usage: run_reproduce.sh TILTWIN_REPRODUCE CHECK_REPRODUCE SCENARIOS_DIR WORKDIR
set -u
exe=$1 check=$2 scen=$3 work=$4
fail=0
mkdir -p "$work" || exit 1
out="$work/out"
rm -rf "$out" "$work/out-noplots"

"$exe" --quick --scenarios "$scen" --out "$out" >"$work/table.txt" || { echo "tiltwin-reproduce failed ($?)"; fail=1; }
cat "$work/table.txt"
grep -q "^3 steer_away" "$work/table.txt" || { echo "table lacks the last situation"; fail=1; }
"$check" "$out" || fail=1

# --no-plots: everything but the figures, the same table
"$exe" --quick --no-plots --scenarios "$scen" --out "$work/out-noplots" >/dev/null || { echo "--no-plots failed"; fail=1; }
"$check" "$work/out-noplots" --no-plots || fail=1
ls "$work/out-noplots"/*.png >/dev/null 2>&1 && { echo "--no-plots drew figures"; fail=1; }
cmp -s "$out/table.md" "$work/out-noplots/table.md" || { echo "--no-plots changed table.md"; fail=1; }

# --calibrate with the ADAMS tyre: the hump's height fitted on the base run to
# the paper's -13.57 deg, the uncalibrated table beside the calibrated one
"$exe" --quick --no-plots --tyre adams --calibrate --scenarios "$scen" --out "$work/out-cal" >"$work/cal.txt" ||
  { echo "--calibrate failed ($?)"; fail=1; }
jnum() { sed -n "s/.*\"$1\":[[:space:]]*\(-\{0,1\}[0-9.eE+-]*\).*/\1/p" "$work/out-cal/reproduce.json" | head -n 1; }
awk -v h="$(jnum fitted_m)" -v p="$(jnum plant_peak_deg)" 'BEGIN { exit !(h > 0.05 && h < 0.6 && p > -13.62 && p < -13.52) }' ||
  { echo "--calibrate: fitted $(jnum fitted_m) m, plant peak $(jnum plant_peak_deg) deg (want -13.57 +- 0.05)"; fail=1; }
grep -q "^setup: .*CALIBRATED" "$work/cal.txt" || { echo "--calibrate: the table does not say it is calibrated"; fail=1; }
"$check" "$work/out-cal" --no-plots --tyres || fail=1
grep -q "uncalibrated" "$work/out-cal/table_uncalibrated.md" && ! cmp -s "$work/out-cal/table.md" "$work/out-cal/table_uncalibrated.md" ||
  { echo "--calibrate: no uncalibrated table beside the calibrated one"; fail=1; }

# without gnuplot on PATH: exit status 1 and a line that says what to install
PATH=/nonexistent "$exe" --quick --scenarios "$scen" --out "$work/out-nognuplot" >/dev/null 2>"$work/err.txt"
rc=$?
[ "$rc" -eq 1 ] && grep -q "gnuplot not found (Debian package gnuplot-nox" "$work/err.txt" ||
  { echo "no gnuplot: exit $rc, stderr:"; cat "$work/err.txt"; fail=1; }

# exit status 2 and a one-line reason naming the problem
expect2() {
  what=$1; shift
  "$exe" "$@" >/dev/null 2>"$work/err.txt"
  rc=$?
  lines=$(wc -l <"$work/err.txt")
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ]; then
    echo "$what: exit $rc, stderr:"; cat "$work/err.txt"; fail=1
  fi
}
expect2 "missing scenarios directory" --quick --scenarios "$work/no-such-dir"
: >"$work/a-file"
expect2 "--out onto a file" --quick --no-plots --scenarios "$scen" --out "$work/a-file"
grep -q "a-file: not a directory" "$work/err.txt" || { echo "--out onto a file: unclear error"; cat "$work/err.txt"; fail=1; }

# a scenarios directory whose base file is broken JSON: the error names it
bad="$work/bad-scenarios"
mkdir -p "$bad" && cp "$scen"/paper_*.json "$bad"/ || exit 1
printf '{"name": "paper_obstacle",\n' >"$bad/paper_obstacle.json"
expect2 "broken scenario file" --quick --scenarios "$bad"
grep -q "paper_obstacle.json" "$work/err.txt" || { echo "error does not name the broken file:"; cat "$work/err.txt"; fail=1; }
rm -rf "$bad"

exit $fail
