#!/bin/sh
# test_model_calc: tiltwin-calc end to end: the rectangle sanity case, a
# prediction, the command line (--help, --version, bad options), and every
# kind of bad input -> exit status 2 with one line.
# usage: test_model_calc.sh PATH/TO/tiltwin-calc SOURCE_DIR
set -u
CALC=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT INT TERM
fails=0

fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

RECT='"contacts": [[[2,1.3,0],[2,-1.3,0],[-2,-1.3,0],[-2,1.3,0]], "m"], "com": [[0,0,1.3], "m"]'
INERTIA='"inertia": [[[800,0,0],[0,2000,0],[0,0,2400]], "kg m^2"]'
PRED="$RECT, \"mass\": [1000, \"kg\"], $INERTIA, \"edge\": 1"
ONE='"mass": [1, "kg"]'


# expect_ok NAME JSON SUBCOMMAND PATTERN...: exit 0 and every pattern in stdout
expect_ok() {
  name=$1 json=$2 sub=$3
  shift 3
  if ! printf '%s' "$json" | "$CALC" "$sub" >"$TMP/out" 2>"$TMP/err"; then
    fail "$name: exit status $? ($(cat "$TMP/err"))"
    return
  fi
  for pat in "$@"; do
    grep -Eq "$pat" "$TMP/out" || fail "$name: no /$pat/ in output"
  done
}

# expect_bad NAME JSON ARGS...: exit 2, exactly one line on stderr, nothing on stdout
expect_bad() {
  name=$1 json=$2
  shift 2
  printf '%s' "$json" | "$CALC" "$@" >"$TMP/out" 2>"$TMP/err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "$name: exit status $rc, want 2"
  [ "$(wc -l <"$TMP/err")" -eq 1 ] || fail "$name: stderr not one line: $(cat "$TMP/err")"
  [ -s "$TMP/out" ] && fail "$name: wrote to stdout"
  grep -q '^tiltwin-calc: ' "$TMP/err" || fail "$name: message lacks the program name"
}

# expect_says NAME TEXT JSON ARGS...: expect_bad, and the line contains TEXT
expect_says() {
  name=$1 text=$2
  shift 2
  expect_bad "$name" "$@"
  grep -qF -- "$text" "$TMP/err" || fail "$name: message does not say '$text': $(cat "$TMP/err")"
}

# the rectangle of stability-measures.md: edge 1 (right side)
expect_ok rectangle "{$RECT, $ONE}" margins \
  '"static_margin_m":[[:space:]]*1\.3,' '"nesm_m":[[:space:]]*0\.5384776' \
  '"force_angle_deg":[[:space:]]*45,' '"critical_edge":[[:space:]]*(1|3),'
# a lateral acceleration toward +y makes the right edge (1) critical
expect_ok lateral "{$RECT, $ONE, \"gravity\": [9.81, \"m/s^2\"], \"accel\": [[0, 3, 0], \"m/s^2\"]}" margins \
  '"critical_edge":[[:space:]]*1,'
expect_ok predict "{$PRED, \"tilt_rate\": [20, \"deg/s\"], \"horizon\": [3, \"s\"]}" predict \
  '"tips_over":[[:space:]]*false' '"time_to_tip_s":[[:space:]]*null' '"trajectory":'
expect_ok tips "{$PRED, \"tilt_rate\": [120, \"deg/s\"], \"horizon\": [3000, \"ms\"], \"method\": \"fixed\", \"dt\": [0.01, \"s\"]}" predict \
  '"tips_over":[[:space:]]*true' '"time_to_tip_s":[[:space:]]*0\.'
"$CALC" chassis "$SRC/config/chassis/ecolog570d.json" >"$TMP/out" 2>"$TMP/err" ||
  fail "chassis: exit status $? ($(cat "$TMP/err"))"

"$CALC" scenarios "$SRC/config/chassis/ecolog570d.json" 40 >"$TMP/out" 2>"$TMP/err" ||
  fail "scenarios: exit status $? ($(cat "$TMP/err"))"
[ "$(grep -c '"case":' "$TMP/out")" -eq 7 ] || fail "scenarios: want 7 cases"
# tilting right, and gamma > 0 steers right (docs/kinematics.md): toward the
# tilting side is +30 deg/s^2, away -30
for want in "to the tilting side|30" "away from the tilting side|-30"; do
  grep -A1 "\"case\":[[:space:]]*\"steer ${want%|*}\"" "$TMP/out" |
    grep -Eq "\"steer_accel_dps2\":[[:space:]]*${want#*|}," ||
    fail "scenarios: steering ${want%|*} is not ${want#*|} deg/s^2"
done
expect_says scenarios-rate "TILT_RATE_DPS: '0' is not a number in [0.001, 10000]" '' scenarios "$SRC/config/chassis/ecolog570d.json" 0
# options come anywhere: a negative rate reads as one, unless after --
expect_says scenarios-rate-option "unknown option '-3'" '' scenarios "$SRC/config/chassis/ecolog570d.json" -3
expect_says scenarios-rate-negative "TILT_RATE_DPS: '-3' is not a number" '' scenarios "$SRC/config/chassis/ecolog570d.json" -- -3
expect_says scenarios-rate-text "TILT_RATE_DPS: 'fast' is not a number" '' scenarios "$SRC/config/chassis/ecolog570d.json" fast

# the command line: --help on stdout, --version, unknown options
"$CALC" --help >"$TMP/out" 2>"$TMP/err" || fail "--help: exit status $?"
grep -q '^usage: tiltwin-calc margins' "$TMP/out" || fail "--help: no usage on stdout"
[ -s "$TMP/err" ] && fail "--help: wrote to stderr"
"$CALC" -h >"$TMP/out" 2>&1 && grep -q '^usage:' "$TMP/out" || fail "-h: no usage"
"$CALC" --version >"$TMP/out" 2>"$TMP/err" || fail "--version: exit status $?"
grep -Eq '^tiltwin-calc [0-9]+\.[0-9]+\.[0-9]+$' "$TMP/out" || fail "--version: $(cat "$TMP/out")"
expect_says unknown-long "unknown option '--bogus'" '' --bogus margins
expect_says unknown-short "unknown option '-x'" '' -x
expect_says version-value "--version" '' --version=3

expect_bad not-json '{"contacts": [' margins
expect_bad empty '' margins
expect_bad not-object '[1, 2, 3]' margins
expect_says no-contacts "field 'contacts': missing" "{\"com\": [[0,0,1], \"m\"], $ONE}" margins
expect_says two-contacts "field 'contacts': expected [[3 to 4 rows of 3 numbers]" "{\"contacts\": [[[0,0,0],[1,0,0]], \"m\"], \"com\": [[0,0,1], \"m\"], $ONE}" margins
expect_bad five-contacts "{\"contacts\": [[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,2,0]], \"m\"], \"com\": [[0,0,1], \"m\"], $ONE}" margins
expect_bad collinear "{\"contacts\": [[[0,0,0],[1,0,0],[2,0,0]], \"m\"], \"com\": [[0,0,1], \"m\"], $ONE}" margins
expect_bad bow-tie "{\"contacts\": [[[2,1.3,0],[-2,-1.3,0],[2,-1.3,0],[-2,1.3,0]], \"m\"], \"com\": [[0,0,1], \"m\"], $ONE}" margins
expect_says contact-string "element [1][2] is not a number" "{\"contacts\": [[[2,1.3,0],[2,-1.3,\"z\"],[-2,-1.3,0]], \"m\"], \"com\": [[0,0,1], \"m\"], $ONE}" margins
expect_bad contact-short "{\"contacts\": [[[2,1.3],[2,-1.3,0],[-2,-1.3,0]], \"m\"], \"com\": [[0,0,1], \"m\"], $ONE}" margins
expect_says no-com "field 'com': missing" "{\"contacts\": [[[2,1.3,0],[2,-1.3,0],[-2,-1.3,0]], \"m\"], $ONE}" margins
expect_bad no-mass "{$RECT}" margins
expect_says mass-zero "field 'mass': must be positive" "{$RECT, \"mass\": [0, \"kg\"]}" margins
expect_bad mass-negative "{$RECT, \"mass\": [-5, \"t\"]}" margins
expect_bad mass-string "{$RECT, \"mass\": [\"heavy\", \"kg\"]}" margins
expect_bad gravity-zero "{$RECT, $ONE, \"gravity\": [0, \"m/s^2\"]}" margins
expect_bad accel-wrong "{$RECT, $ONE, \"accel\": [3, \"m/s^2\"]}" margins
expect_bad free-fall "{$RECT, $ONE, \"accel\": [[0, 0, -9.81], \"m/s^2\"]}" margins
expect_says wheel-loads "field 'wheel_loads': expected [[4 numbers]" "{$RECT, $ONE, \"wheel_loads\": [[1, 2, 3], \"N\"]}" margins
expect_says wheel-load-negative "-2 kN is outside [0, inf] kN" "{$RECT, $ONE, \"wheel_loads\": [[1, -2, 3, 4], \"kN\"]}" margins
# the convention: units of the right kind, no bare numbers, the old form named
expect_says bare-mass "field 'mass': no unit; write [1000, \"unit\"] with a mass unit" "{$RECT, \"mass\": 1000}" margins
expect_says bare-com "field 'com': no unit; write [[0,0,1.3], \"unit\"]" '{"contacts": [[[2,1.3,0],[2,-1.3,0],[-2,-1.3,0]], "m"], "com": [0,0,1.3], "mass": [1, "kg"]}' margins
expect_says wrong-kind "field 'mass': unit 'm' is a length unit; expected a mass unit" "{$RECT, \"mass\": [1, \"m\"]}" margins
expect_says unknown-unit "field 'gravity': unknown unit 'g'" "{$RECT, $ONE, \"gravity\": [1, \"g\"]}" margins
expect_says unknown-key "field 'colour': unknown key" "{$RECT, $ONE, \"colour\": \"red\"}" margins
expect_says old-rate "field 'tilt_rate_dps': old form; write \"tilt_rate\": [20, \"deg/s\"]" "{$PRED, \"tilt_rate_dps\": 20, \"horizon\": [3, \"s\"]}" predict
expect_says old-horizon "field 'horizon_s': old form; write \"horizon\": [3, \"s\"]" "{$PRED, \"tilt_rate\": [20, \"deg/s\"], \"horizon_s\": 3}" predict
expect_says old-tilt "field 'tilt_deg': old form; write \"tilt\": [2, \"deg\"]" "{$PRED, \"tilt_rate\": [20, \"deg/s\"], \"horizon\": [3, \"s\"], \"tilt_deg\": 2}" predict
expect_says edge-unit "field 'edge': a plain number (dimensionless)" "{$RECT, \"mass\": [1000, \"kg\"], $INERTIA, \"edge\": [1, \"m\"], \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"]}" predict
expect_bad no-inertia "{$RECT, $ONE, \"edge\": 1, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"]}" predict
expect_says inertia-asym "field 'inertia': must be symmetric" "{$RECT, $ONE, \"inertia\": [[[1,2,0],[0,1,0],[0,0,1]], \"kg m^2\"], \"edge\": 1, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"]}" predict
expect_bad no-edge "{$RECT, \"mass\": [1000, \"kg\"], $INERTIA, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"]}" predict
expect_bad edge-range "{$RECT, \"mass\": [1000, \"kg\"], $INERTIA, \"edge\": 4, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"]}" predict
expect_says edge-fraction "field 'edge': must be a whole number" "{$RECT, \"mass\": [1000, \"kg\"], $INERTIA, \"edge\": 1.5, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"]}" predict
expect_says no-rate "field 'tilt_rate': missing" "{$PRED, \"horizon\": [3, \"s\"]}" predict
# a fixed step that would take more than 1e6 steps over the horizon (it ran for minutes)
expect_says fixed-steps-bound "field 'dt': too small" "$(cat "$SRC/tests/fuzz/corpus/calc/fixed-steps-bound.json")" predict
expect_bad rate-kind "{$PRED, \"tilt_rate\": [5, \"deg/s^2\"], \"horizon\": [3, \"s\"]}" predict
expect_bad no-horizon "{$PRED, \"tilt_rate\": [5, \"deg/s\"]}" predict
expect_bad horizon-negative "{$PRED, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [-1, \"s\"]}" predict
expect_bad method "{$PRED, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"], \"method\": \"rk4\"}" predict
expect_bad samples "{$PRED, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"], \"samples\": 100}" predict
expect_bad dt "{$PRED, \"tilt_rate\": [5, \"deg/s\"], \"horizon\": [3, \"s\"], \"method\": \"fixed\", \"dt\": [0, \"s\"]}" predict
expect_bad no-subcommand '{}'
expect_bad bad-subcommand '{}' frobnicate
expect_bad margins-extra '{}' margins extra
expect_bad chassis-missing '' chassis "$TMP/no-such-file.json"
printf '{"name": 3' >"$TMP/broken.json"
expect_bad chassis-broken '' chassis "$TMP/broken.json"

[ "$fails" -eq 0 ] && echo "test_model_calc: all passed"
exit $((fails > 0))
