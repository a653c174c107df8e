#!/bin/sh
# System test 5: garbage on the wire. While the plant (idle_flat, vehicle 1)
# runs, sys_garbage publishes, for vehicles 901..903, good samples (a real
# plant state as template) alternating with bad ones: NaN fields, wild values
# (gyro 100 rad/s, speed 300 m/s), time going backwards. The twin rejects and
# counts each (its counter JSON at exit), logs one line per vehicle and kind,
# keeps estimating the garbage vehicles' good samples and keeps serving
# vehicle 1 at the plant's rate. (sys_garbage first waits for the twin and the
# recorder to match, so none of its samples is lost to discovery.)
. "$(dirname "$0")/lib.sh"
N=25          # bad samples per garbage vehicle
PERIOD_MS=20  # between samples of one garbage vehicle
REC=$WORK/rec.jsonl

"$SYS_PLANT" run "$SCEN/idle_flat.json" --no-dds --fast --quiet --duration 0.5 --log "$WORK/template.jsonl" ||
  fail "template run of the plant failed"
sys_start rec "$SYS_REC" $DDS --out "$REC"
REC_PID=$PROC_LAST
sys_start twin "$SYS_TWIN" $DDS
TWIN_PID=$PROC_LAST
sleep 0.5
sys_start plant "$SYS_PLANT" run "$SCEN/idle_flat.json" $DDS --realtime --duration 5 --log "$WORK/plant.jsonl"
PLANT_PID=$PROC_LAST
wait_until 5 sh -c "[ \$('$SYS_CHECK' estimates '$REC' 1 | cut -d' ' -f1) -ge 10 ]" || fail "no estimates for vehicle 1"
T0=$(now_ns)
"$SYS_GARBAGE" $DDS --template "$WORK/template.jsonl" --base 901 --count $N --period-ms $PERIOD_MS --readers 2 >"$WORK/garbage.out" 2>&1 ||
  fail "sys_garbage failed: $(cat "$WORK/garbage.out")"
T1=$(now_ns)
cat "$WORK/garbage.out"
proc_wait "$PLANT_PID" 20 || fail "plant failed"
sleep 0.3
proc_alive "$TWIN_PID" || fail "the twin died"
proc_stop "$TWIN_PID" || fail "twin exit status $?"
proc_stop "$REC_PID"
echo "twin: $(tail -n 1 "$WORK/twin.err")"

counter() { "$SYS_CHECK" counter "$WORK/twin.err" "$@"; }
expect() { # expect NAME GOT WANT
  [ "$2" -eq "$3" ] || fail "$1: $2, expected $3"
}
# ChassisState is best effort (the latest value is what counts), so on a
# loaded machine a sample can be lost on the way: of what was sent, at least
# 90 % must arrive, and every sample that arrived must be accounted for.
expect_most() { # expect_most NAME GOT SENT
  [ "$2" -le "$3" ] && [ $((10 * $2)) -ge $((9 * $3)) ] || fail "$1: $2 of $3 sent"
}
expect_most "rejected nonfinite" "$(counter rejected_by nonfinite)" $N
expect_most "rejected gyro-range" "$(counter rejected_by gyro-range)" $(((N + 1) / 2))
expect_most "rejected velocity-range" "$(counter rejected_by velocity-range)" $((N / 2))
expect_most "rejected time-backwards" "$(counter rejected_by time-backwards)" $N
expect_most "rejected in all" "$(counter rejected)" $((3 * N))
expect "samples = estimates + rejected + model errors" "$(counter samples)" \
  $(($(counter estimates) + $(counter rejected) + $(counter model_errors)))
for v in 901:1 902:2 903:1; do
  expect "log lines for vehicle ${v%:*}" "$(grep -c "vehicle ${v%:*}: rejected sample" "$WORK/twin.err")" "${v#*:}"
done
for v in 901 902 903; do
  expect_most "estimates of vehicle $v (its good samples)" "$("$SYS_CHECK" estimates "$REC" $v | cut -d' ' -f1)" $N
done
# Vehicle 1 while the garbage flowed: its samples arrive at 100 Hz; every one
# of them must have had its estimate (the recorder sees both).
W_S=$(awk "BEGIN{print ($T1 - $T0) / 1e9}")
S1=$(awk -v a="$T0" -v b="$T1" -F'"recv_ns":' '/"topic":"state"/ && /"vehicle":1,/ { split($2, x, ","); if (x[1] + 0 >= a + 0 && x[1] + 0 <= b + 0) n++ } END { print n + 0 }' "$REC")
E1=$(( $("$SYS_CHECK" estimates "$REC" 1 "$T0" | cut -d' ' -f1) - $("$SYS_CHECK" estimates "$REC" 1 "$T1" | cut -d' ' -f1) ))
echo "during the garbage ($W_S s): vehicle 1 published $S1 states, the twin published $E1 estimates for it"
ge "$E1" "$(awk "BEGIN{print 0.95 * $S1}")" || fail "vehicle 1 lost estimates while the garbage flowed"
ge "$S1" "$(awk "BEGIN{print 90 * $W_S}")" || fail "vehicle 1's states did not arrive at 100 Hz"
echo "PASS"
