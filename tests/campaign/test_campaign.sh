#!/bin/sh
# test_campaign.sh: tiltwin-campaign in inproc mode.
#  - config/campaigns/smoke.json gives byte-identical runs.csv with --jobs 1 and 3;
#  - its scores against hand-checked cases on level ground standing still:
#    the fault-free run raises nothing; a 0.3 rad/s roll-rate gyro bias raises
#    DIVERGENCE no sooner than the low-pass passes div_rate (div_tau ln(0.3 /
#    0.15) = 0.347 s) plus div_time (0.5 s), its closed form for a tilt axis
#    along x; the standing machine's critical axis is oblique (the bias shows
#    as 0.3 cos(angle) on it), measured 1.24 s, so up to 1.5 s; a 4 t payload 5 m out (the system test's
#    fault_payload_shift) raises DIVERGENCE inside the 0.5 .. 2 s the system
#    test measured around (1.3 s); a total loss of the state stream raises
#    STALE_PLANT once, stale_plant (0.1 s) after the last state;
#  - malformed specs are refused with one line and status 2 before anything
#    runs (no output folder);
#  - a swept threshold reaches the monitor and gives a ROC figure;
#  - progress: one updating line on a terminal, whole lines otherwise;
#  - SIGINT stops it: no new runs, the done ones scored, status 130, no
#    worker left running.
# usage: test_campaign.sh TILTWIN-CAMPAIGN SOURCE_DIR
set -uf
prog=$1 src=$2
. "$src/tests/lib/proc.sh"
tmp=$(mktemp -d)
trap 'proc_cleanup; rm -rf "$tmp"' EXIT
. "$src/tests/campaign/lib.sh"

# ---------------------------------------------------------------- smoke, determinism
smoke=$src/config/campaigns/smoke.json
"$prog" "$smoke" --out "$tmp/j1" --jobs 1 --no-plots 2>"$tmp/j1.err" || fail "smoke --jobs 1: status $?: $(cat "$tmp/j1.err")"
"$prog" "$smoke" --out "$tmp/j3" --jobs 3 2>"$tmp/j3.err" || fail "smoke --jobs 3: status $?: $(cat "$tmp/j3.err")"
if cmp -s "$tmp/j1/runs.csv" "$tmp/j3/runs.csv"; then
  echo "ok: runs.csv identical with --jobs 1 and 3 ($(($(wc -l <"$tmp/j1/runs.csv") - 1)) runs)"
else
  fail "runs.csv differs between --jobs 1 and 3"
fi
for f in summary.json summary.md spec.json figures.gp latency.png; do
  [ -s "$tmp/j3/$f" ] || fail "smoke: no $f"
done
csv=$tmp/j1/runs.csv
[ "$(get "$csv" 0 fault)" = none ] && [ "$(get "$csv" 0 scenario)" = idle_flat ] || fail "run 0 is not idle_flat without a fault"
for k in TIP_WARNING TIP_IMMINENT DIVERGENCE STALE_PLANT STALE_TWIN; do
  [ "$(get "$csv" 0 "raised_$k")" = 0 ] || fail "fault-free idle run raised $k"
done
echo "ok: the fault-free run raised nothing"
[ "$(get "$csv" 1 expected)" = DIVERGENCE ] && [ "$(get "$csv" 1 detected)" = 1 ] || fail "gyro bias not detected as DIVERGENCE"
# the RMS of the gyro-attitude residual passes div_rate (0.15) when 0.09 (1 - e^(-t / 0.5)) > 0.0225:
# t = 0.5 ln(4/3) = 0.14 s, then div_time (0.5 s): 0.64 s, a sample either way
check "gyro bias 0.3 rad/s: DIVERGENCE latency (s)" "$(get "$csv" 1 latency_s)" 0.62 0.68
[ "$(get "$csv" 2 expected)" = DIVERGENCE ] && [ "$(get "$csv" 2 detected)" = 1 ] || fail "payload shift not detected as DIVERGENCE"
check "payload shift 4 t at 5 m: DIVERGENCE latency (s)" "$(get "$csv" 2 latency_s)" 0.5 2.0
[ "$(get "$csv" 3 expected)" = STALE_PLANT ] && [ "$(get "$csv" 3 detected)" = 1 ] || fail "state loss not detected as STALE_PLANT"
check "state loss: STALE_PLANT latency (s)" "$(get "$csv" 3 latency_s)" 0.09 0.111
[ "$(get "$csv" 3 raised_STALE_PLANT)" = 1 ] || fail "state loss raised STALE_PLANT $(get "$csv" 3 raised_STALE_PLANT) times, not once"
for r in 1 2 3; do
  [ "$(get "$csv" $r false_DIVERGENCE)" = 0 ] || fail "run $r: a DIVERGENCE before the fault"
done

# ---------------------------------------------------------------- threshold sweep
# The swept threshold reaches the monitor: a 0.3 rad/s gyro bias is outside a
# 0.1 rad/s band (detected) and inside a 0.4 rad/s one (missed); roc.png drawn.
cat >"$tmp/sweep.json" <<EOS
{"name": "sweep", "duration": [4, "s"], "scenarios": [{"file": "$src/config/scenarios/idle_flat.json"}],
 "faults": [{"kind": "sensor_bias", "sensor": "gyro", "index": 0, "magnitudes": [[0.3], "rad/s"], "onsets": [[1], "s"]}],
 "sweep": {"param": "div_rate", "values": [[0.1, 0.4], "rad/s"]}}
EOS
"$prog" "$tmp/sweep.json" --out "$tmp/sweep" 2>"$tmp/sweep.err" || fail "sweep: status $?: $(cat "$tmp/sweep.err")"
if [ "$(get "$tmp/sweep/runs.csv" 0 sweep_value)" = 0.1 ] && [ "$(get "$tmp/sweep/runs.csv" 0 detected)" = 1 ] &&
  [ "$(get "$tmp/sweep/runs.csv" 1 sweep_value)" = 0.4 ] && [ "$(get "$tmp/sweep/runs.csv" 1 detected)" = 0 ] &&
  [ -s "$tmp/sweep/roc.png" ] && [ "$(wc -l <"$tmp/sweep/figures/roc.csv")" -eq 3 ]; then
  echo "ok: div_rate swept: detected at 0.1 rad/s, missed at 0.4 rad/s, ROC drawn"
else
  fail "sweep: $(cut -d, -f1,16-20 "$tmp/sweep/runs.csv" | tr '\n' ' ')"
fi

# ---------------------------------------------------------------- progress
# Off a terminal (above) whole lines; on one (script(1) gives it a pty) one line
# rewritten in place: carriage returns, and the last count is the total.
if command -v script >/dev/null; then
  timeout 60 script -qec "'$prog' '$smoke' --out '$tmp/tty' --no-plots" /dev/null >"$tmp/tty.out" </dev/null
  if grep -q "$(printf '\r')" "$tmp/tty.out" && tr '\r' '\n' <"$tmp/tty.out" | grep -q '^.*12/12 runs, 0 failed'; then
    echo "ok: on a terminal: one updating progress line"
  else
    fail "no updating progress line on a terminal: $(od -c "$tmp/tty.out" | head -3)"
  fi
fi
if [ "$(grep -c 'runs, 0 failed' "$tmp/j1.err")" -ge 1 ] && ! grep -q "$(printf '\r')" "$tmp/j1.err"; then
  echo "ok: off a terminal: whole progress lines"
else
  fail "progress off a terminal: $(head -c 200 "$tmp/j1.err")"
fi

# ---------------------------------------------------------------- malformed specs
# bad NAME WORD JSON-FAULT-ENTRY [SCENARIO]: a spec with that fault entry is refused.
bad() {
  scen=${4-../scenarios/idle_flat.json}
  cat >"$tmp/$1.json" <<EOS
{"name": "$1", "scenarios": [{"file": "$src/config/scenarios/${scen#../scenarios/}"}], "faults": [$3]}
EOS
  refused "$1" "$2" "$tmp/$1.json"
}
bad unknown_kind "faults\[0\].kind" '{"kind": "gremlins", "onsets": [[1], "s"]}'
bad negative_magnitude "faults\[0\].magnitudes" \
  '{"kind": "payload_shift", "magnitudes": [[-100], "kg"], "pos": [[0, 0, 1], "m"], "onsets": [[1], "s"]}'
bad missing_scenario "scenarios\[0\].file" '{"kind": "none"}' no_such_scenario.json
bad unknown_key "faults\[0\].magnitude" '{"kind": "drop_samples", "magnitude": [1.0], "onsets": [[1], "s"]}'
bad wrong_unit "faults\[0\].magnitudes" \
  '{"kind": "sensor_bias", "sensor": "gyro", "magnitudes": [[0.1], "kg"], "onsets": [[1], "s"]}'

# ---------------------------------------------------------------- SIGINT
cat >"$tmp/long.json" <<EOS
{"name": "long", "repeat": 200, "duration": [4, "s"],
 "scenarios": [{"file": "$src/config/scenarios/idle_flat.json"}], "faults": [{"kind": "none"}]}
EOS
proc_start "$prog" "$tmp/long.json" --out "$tmp/long" --jobs 2 --no-plots 2>"$tmp/long.err"
pid=$PROC_LAST
n=0
while [ ! -s "$tmp/long.err" ] && [ $n -lt 100 ]; do # the first progress line: the runs have started
  sleep 0.1
  n=$((n + 1))
done
sleep 1
kill -INT "$pid"
proc_wait "$pid" 20
rc=$?
# its workers are forks with the same command line: none may outlive it
left=$(grep -las "$tmp/long\\.jso[n]" /proc/[0-9]*/cmdline) # [n]: not its own command line
[ -z "$left" ] || fail "SIGINT: workers still running after the campaign exited: $left"
rows=$(($(wc -l <"$tmp/long/runs.csv" 2>/dev/null || echo 1) - 1))
if [ "$rc" -eq 130 ] && [ "$rows" -ge 2 ] && [ "$rows" -lt 200 ] && grep -q '"stopped":[[:space:]]*true' "$tmp/long/summary.json"; then
  echo "ok: SIGINT: status 130, $rows of 200 runs done and summarised"
else
  fail "SIGINT: status $rc, $rows rows, stderr: $(tail -c 300 "$tmp/long.err")"
fi

finish
