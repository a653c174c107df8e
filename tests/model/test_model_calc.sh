#!/bin/sh
# test_model_calc: tiltwin-calc end to end: the rectangle sanity case, a
# prediction, and every kind of bad input -> exit status 2 with one line.
# usage: test_model_calc.sh PATH/TO/tiltwin-calc SOURCE_DIR
set -u
CALC=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT INT TERM
fails=0

fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

RECT='"contacts": [[2,1.3,0],[2,-1.3,0],[-2,-1.3,0],[-2,1.3,0]], "com": [0,0,1.3]'
PRED="$RECT, \"mass\": 1000, \"inertia\": [[800,0,0],[0,2000,0],[0,0,2400]], \"edge\": 1"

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

# the rectangle of stability-measures.md: edge 1 (right side)
expect_ok rectangle "{$RECT, \"mass\": 1}" margins \
  '"static_margin_m":[[:space:]]*1\.3,' '"nesm_m":[[:space:]]*0\.5384776' \
  '"force_angle_deg":[[:space:]]*45,' '"critical_edge":[[:space:]]*(1|3),'
# a lateral acceleration toward +y makes the right edge (1) critical
expect_ok lateral "{$RECT, \"mass\": 1, \"gravity\": 9.81, \"accel\": [0, 3, 0]}" margins \
  '"critical_edge":[[:space:]]*1,'
expect_ok predict "{$PRED, \"tilt_rate_dps\": 20, \"horizon_s\": 3}" predict \
  '"tips_over":[[:space:]]*false' '"time_to_tip_s":[[:space:]]*null' '"trajectory":'
expect_ok tips "{$PRED, \"tilt_rate_dps\": 120, \"horizon_s\": 3, \"method\": \"fixed\", \"dt_s\": 0.01}" predict \
  '"tips_over":[[:space:]]*true' '"time_to_tip_s":[[:space:]]*0\.'
"$CALC" --help >/dev/null || fail "--help: exit status $?"
"$CALC" chassis "$SRC/config/chassis/ecolog570d.json" >"$TMP/out" 2>"$TMP/err" ||
  fail "chassis: exit status $? ($(cat "$TMP/err"))"

"$CALC" scenarios "$SRC/config/chassis/ecolog570d.json" 40 >"$TMP/out" 2>"$TMP/err" ||
  fail "scenarios: exit status $? ($(cat "$TMP/err"))"
[ "$(grep -c '"case":' "$TMP/out")" -eq 7 ] || fail "scenarios: want 7 cases"
expect_bad scenarios-rate '' scenarios "$SRC/config/chassis/ecolog570d.json" -3

expect_bad not-json '{"contacts": [' margins
expect_bad empty '' margins
expect_bad not-object '[1, 2, 3]' margins
expect_bad no-contacts '{"com": [0,0,1], "mass": 1}' margins
expect_bad two-contacts '{"contacts": [[0,0,0],[1,0,0]], "com": [0,0,1], "mass": 1}' margins
expect_bad five-contacts '{"contacts": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,2,0]], "com": [0,0,1], "mass": 1}' margins
expect_bad collinear '{"contacts": [[0,0,0],[1,0,0],[2,0,0]], "com": [0,0,1], "mass": 1}' margins
expect_bad bow-tie '{"contacts": [[2,1.3,0],[-2,-1.3,0],[2,-1.3,0],[-2,1.3,0]], "com": [0,0,1], "mass": 1}' margins
expect_bad contact-string "{\"contacts\": [[2,1.3,0],[2,-1.3,\"z\"],[-2,-1.3,0]], \"com\": [0,0,1], \"mass\": 1}" margins
expect_bad contact-short "{\"contacts\": [[2,1.3],[2,-1.3,0],[-2,-1.3,0]], \"com\": [0,0,1], \"mass\": 1}" margins
expect_bad no-com "{\"contacts\": [[2,1.3,0],[2,-1.3,0],[-2,-1.3,0]], \"mass\": 1}" margins
expect_bad no-mass "{$RECT}" margins
expect_bad mass-zero "{$RECT, \"mass\": 0}" margins
expect_bad mass-negative "{$RECT, \"mass\": -5}" margins
expect_bad mass-string "{$RECT, \"mass\": \"heavy\"}" margins
expect_bad gravity-zero "{$RECT, \"mass\": 1, \"gravity\": 0}" margins
expect_bad accel-wrong "{$RECT, \"mass\": 1, \"accel\": 3}" margins
expect_bad free-fall "{$RECT, \"mass\": 1, \"accel\": [0, 0, -9.81]}" margins
expect_bad wheel-loads "{$RECT, \"mass\": 1, \"wheel_loads\": [1, 2, 3]}" margins
expect_bad no-inertia "{$RECT, \"mass\": 1, \"edge\": 1, \"tilt_rate_dps\": 5, \"horizon_s\": 3}" predict
expect_bad inertia-asym "{$RECT, \"mass\": 1, \"inertia\": [[1,2,0],[0,1,0],[0,0,1]], \"edge\": 1, \"tilt_rate_dps\": 5, \"horizon_s\": 3}" predict
expect_bad no-edge "{$RECT, \"mass\": 1000, \"inertia\": [[800,0,0],[0,2000,0],[0,0,2400]], \"tilt_rate_dps\": 5, \"horizon_s\": 3}" predict
expect_bad edge-range "{$RECT, \"mass\": 1000, \"inertia\": [[800,0,0],[0,2000,0],[0,0,2400]], \"edge\": 4, \"tilt_rate_dps\": 5, \"horizon_s\": 3}" predict
expect_bad edge-fraction "{$RECT, \"mass\": 1000, \"inertia\": [[800,0,0],[0,2000,0],[0,0,2400]], \"edge\": 1.5, \"tilt_rate_dps\": 5, \"horizon_s\": 3}" predict
expect_bad no-rate "{$PRED, \"horizon_s\": 3}" predict
expect_bad no-horizon "{$PRED, \"tilt_rate_dps\": 5}" predict
expect_bad horizon-negative "{$PRED, \"tilt_rate_dps\": 5, \"horizon_s\": -1}" predict
expect_bad method "{$PRED, \"tilt_rate_dps\": 5, \"horizon_s\": 3, \"method\": \"rk4\"}" predict
expect_bad samples "{$PRED, \"tilt_rate_dps\": 5, \"horizon_s\": 3, \"samples\": 100}" predict
expect_bad dt "{$PRED, \"tilt_rate_dps\": 5, \"horizon_s\": 3, \"method\": \"fixed\", \"dt_s\": 0}" predict
expect_bad no-subcommand '{}'
expect_bad bad-subcommand '{}' frobnicate
expect_bad chassis-missing '' chassis "$TMP/no-such-file.json"
printf '{"name": 3' >"$TMP/broken.json"
expect_bad chassis-broken '' chassis "$TMP/broken.json"

[ "$fails" -eq 0 ] && echo "test_model_calc: all passed"
exit $((fails > 0))
