#!/bin/sh
# System test: bench/system's tw_nulltwin (the twin's DDS path without its
# engine) answers tw_loadgen's 10 vehicles at 100 Hz for 2 s as the twin
# would: tw_loadgen gets an estimate for 90 to 100 % of the 1.5 s window's
# states; the null twin took 90 to 101 % of the 2000 states sent (warm-up
# and window), answered each and skipped at most 10 %; a tiltwin-monitor
# beside it accepts every estimate (the validator's bar) and rejects none.
# Then the same as two site gateways of 5 vehicles (their ids 120 apart,
# WriteBatch as bench_system.sh's "gateway"): every vehicle's estimates
# come back to its own id, and the timed ones are matched to their states.
# Bad arguments: one line on stderr, exit 2. Then SIGTERM: exit 0.
# usage: test_nulltwin.sh TW_NULLTWIN TW_LOADGEN
. "$(dirname "$0")/lib.sh"
NULLTWIN=$1 LOADGEN=$2
VEHICLES=10 RATE=100 WARMUP=0.5 WINDOW=1.5
SENT=$((VEHICLES * RATE * 2 * 2)) # states over warm-up and window, two runs

for bad in "--points 1" "--horizon x" "--stats-every -1" "--domain 999" "extra"; do
  # shellcheck disable=SC2086 # one option and its value per case
  "$NULLTWIN" $bad >"$WORK/bad.out" 2>"$WORK/bad.err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "tw_nulltwin $bad: exit $rc, not 2"
  [ "$(wc -l <"$WORK/bad.err")" -eq 1 ] || fail "tw_nulltwin $bad: not one line on stderr"
done

"$SYS_PLANT" run "$SCEN/paper_obstacle.json" --no-dds --fast --quiet --log "$WORK/states.jsonl" >/dev/null 2>&1 ||
  fail "recording paper_obstacle failed"
sys_start mon "$SYS_MON" $DDS --json --no-view --log "$WORK/alerts.jsonl"
MON_PID=$PROC_LAST
sys_start null "$NULLTWIN" $DDS
NULL_PID=$PROC_LAST
wait_until 5 grep -q "alert ids continue" "$WORK/mon.err" || fail "monitor did not start"
"$LOADGEN" --states "$WORK/states.jsonl" --vehicles $VEHICLES --rate $RATE --warmup $WARMUP --window $WINDOW \
  --drain 0.5 --readers 2 --match-timeout 10 $DDS >"$WORK/lg.json" 2>"$WORK/lg.err" || fail "tw_loadgen failed (status $?)"
CYCLONEDDS_URI="file://$SYS_SRC/config/dds/loopback.xml,<Internal><WriteBatch>true</WriteBatch></Internal>" \
  "$LOADGEN" --states "$WORK/states.jsonl" --vehicles $VEHICLES --rate $RATE --warmup $WARMUP --window $WINDOW \
  --drain 0.5 --readers 2 --match-timeout 10 --gateway 5 --id-base 5000 --timed-every 1 $DDS \
  >"$WORK/lg_gw.json" 2>"$WORK/lg_gw.err" || fail "tw_loadgen --gateway 5 failed (status $?)"
proc_stop "$NULL_PID" || fail "tw_nulltwin exit status $?"
proc_stop "$MON_PID" || fail "monitor exit status $?"

echo "tw_loadgen: $(cat "$WORK/lg.json")"
echo "tw_nulltwin: $(tail -n 1 "$WORK/null.err")"
ratio=$(sed -n 's/.*"ratio":\([0-9.e+-]*\).*/\1/p' "$WORK/lg.json")
[ -n "$ratio" ] || fail "no ratio in tw_loadgen's result"
ge "$ratio" 0.90 || fail "estimates per state $ratio, below 0.90"
ge 1.0 "$ratio" || fail "estimates per state $ratio, above 1"
echo "tw_loadgen --gateway 5: $(cat "$WORK/lg_gw.json")"
ratio=$(sed -n 's/.*"ratio":\([0-9.e+-]*\).*/\1/p' "$WORK/lg_gw.json")
[ -n "$ratio" ] && ge "$ratio" 0.90 && ge 1.0 "$ratio" || fail "from gateways: estimates per state ${ratio:-none}, not 0.90 to 1"
grep -q '"lat_median_us":[0-9]' "$WORK/lg_gw.json" || fail "from gateways: no estimate matched to its state's write"
grep -q '"unmatched":0,' "$WORK/lg_gw.json" || fail "from gateways: estimates not matched to their states"
grep -q "\"vehicles_answered\":$VEHICLES," "$WORK/lg_gw.json" || fail "from gateways: not every vehicle's estimates came back"
grep -q "\"vehicles_answered\":$VEHICLES," "$WORK/lg.json" || fail "not every vehicle's estimates came back"
get_counter samples "$WORK/null.err" samples
get_counter estimates "$WORK/null.err" estimates
get_counter skipped "$WORK/null.err" skipped
[ "$((samples * 10))" -ge "$((SENT * 9))" ] || fail "tw_nulltwin took $samples of the $SENT states sent"
[ "$((samples * 100))" -le "$((SENT * 101))" ] || fail "tw_nulltwin took $samples states, more than the $SENT sent"
[ "$estimates" -eq "$samples" ] || fail "tw_nulltwin answered $estimates of $samples states"
[ "$((skipped * 10))" -le "$samples" ] || fail "tw_nulltwin skipped $skipped of $samples states, more than 10 %"
get_mon_estimates_rejected rejected "$WORK/mon.err"
[ "$rejected" -eq 0 ] || fail "the monitor rejected $rejected of tw_nulltwin's estimates"
accepted=$(grep '^  estimates: ' "$WORK/mon.err" | tail -n 1 | sed -n 's/^  estimates: \([0-9]*\) accepted.*/\1/p')
[ -n "$accepted" ] && [ "$((accepted * 10))" -ge "$((SENT * 9))" ] ||
  fail "the monitor accepted ${accepted:-no} estimates of the $SENT states"
echo "PASS"
