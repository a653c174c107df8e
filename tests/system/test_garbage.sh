#!/bin/sh
# System test 5: garbage on the wire. The plant runs idle_flat for a fleet of
# three (vehicles 1-3, 100 Hz, real time) with twin (counters every 0.2 s),
# monitor and recorder (states of vehicles 1-3 only), while sys_garbage
# publishes bad samples made by sys_bad.c, one maker per rejection reason of
# the validator:
#  1. table: every state maker on its own vehicle (901...): N good samples
#     alternating with N bad ones; every estimate maker on its own vehicle
#     (951...): N bad TwinEstimates for the monitor. Then, from a snapshot of
#     both processes' counters: the twin counts every reason's bad states
#     under that reason (rejected_by) and logs one line per vehicle naming
#     it, and estimates the good ones; the monitor counts every reason's bad
#     states under it and rejects every bad estimate (one line each).
#  2. flood: 10 000 bad samples a second for 3 s of vehicle 990 (the makers in
#     turn): the twin accounts for every one (rejected, or skipped when a newer
#     one overwrote it), vehicles 1-3 get their states and estimates at the
#     plant's 100 Hz meanwhile, and vehicle 990's first good sample after the
#     flood is estimated.
. "$(dirname "$0")/lib.sh"
N=20            # bad samples per table maker
RATE=10000      # flood, bad samples per second
FLOOD_S=3
FLOOD_V=990
REC=$WORK/rec.jsonl

# within WHAT GOT LO HI: fails unless LO <= GOT <= HI (numbers).
within() {
  awk -v g="$2" -v a="$3" -v b="$4" 'BEGIN { exit !(g >= a && g <= b) }' || fail "$1: $2, accepted $3..$4"
}
# estimated VEHICLE SEQ: the recorder has the twin's estimate of that state.
estimated() {
  grep "\"topic\":\"estimate\"," "$REC" | grep "\"vehicle\":$1," | grep -q "\"state_seq\":$2,"
}
# most WHAT GOT SENT: ChassisState is best effort (the latest value is what
# counts), so on a loaded machine a sample can be lost on the way: of what
# was sent at least 90 % must be counted, and never more than was sent.
most() { within "$1 (of $3 sent)" "$2" "$(((9 * $3 + 9) / 10))" "$3"; }

"$SYS_PLANT" run "$SCEN/idle_flat.json" --no-dds --fast --quiet --duration 0.5 --log "$WORK/template.jsonl" ||
  fail "template run of the plant failed"
SYS_TWIN_ARGS="--stats-every 0.2"
SYS_REC_ARGS="--state-max-id 3"
start_twin_monitor
sys_start plant "$SYS_PLANT" run "$SCEN/idle_flat.json" $DDS --realtime --fleet 3 --duration 14 \
  --log "$WORK/plant.jsonl"
PLANT_PID=$PROC_LAST
for v in 1 2 3; do
  wait_until 5 sh -c "[ \$('$SYS_CHECK' estimates '$REC' $v | cut -d' ' -f1) -ge 10 ]" ||
    fail "no estimates for vehicle $v"
done

# 1. the table, then a snapshot of the counters
"$SYS_GARBAGE" table $DDS --template "$WORK/template.jsonl" --base 901 --count $N --period-ms 20 \
  --state-readers 3 --estimate-readers 2 >"$WORK/table.out" 2>"$WORK/table.err" || fail "sys_garbage table failed"
sleep 0.6 # three counter lines of the twin after the last sample
cp "$WORK/twin.err" "$WORK/twin.table.err"
kill -USR1 "$MON_PID"
wait_until 3 grep -q " summary: " "$WORK/mon.err" || fail "the monitor printed no summary on SIGUSR1"
sleep 0.2
cp "$WORK/mon.err" "$WORK/mon.table.err"

# 2. the flood
"$SYS_GARBAGE" flood $DDS --template "$WORK/template.jsonl" --base $FLOOD_V --rate $RATE --seconds $FLOOD_S \
  --state-readers 3 >"$WORK/flood.out" 2>"$WORK/flood.err" || fail "sys_garbage flood failed"
proc_wait "$PLANT_PID" 20 || fail "plant failed"
# the twin's count of the flood closes with vehicle 990's first good sample
# after it: stop the twin once that is estimated, not at a fixed time after
# the plant's end (a twin behind the load may not have got there)
set -- $(grep '^recover ' "$WORK/flood.out")
[ "$#" -eq 3 ] || fail "sys_garbage flood printed no recover line"
wait_until 20 estimated "$2" "$3" || fail "vehicle $2: no estimate of its first good sample after the flood (seq $3)"
sleep 0.3
proc_alive "$TWIN_PID" || fail "the twin died"
stop_twin_monitor
cat "$WORK/table.out" "$WORK/flood.out"
echo "twin after the table: $(tail -n 1 "$WORK/twin.table.err")"
echo "twin at exit:         $(tail -n 1 "$WORK/twin.err")"
grep -A 2 " summary: " "$WORK/mon.table.err" | sed 's/^/monitor after the table: /'

# ---- the table: every reason counted under its name by both, and logged
T=$WORK/twin.table.err
M=$WORK/mon.table.err
bad_sum=0
for reason in $(awk '$1 == "state" { print $4 }' "$WORK/table.out" | sort -u); do
  sent=$(awk -v r="$reason" '$1 == "state" && $4 == r { n += $5 } END { print n }' "$WORK/table.out")
  get_counter twin_n "$T" rejected_by "$reason"
  get_mon_rejected mon_n "$M" "$reason"
  most "twin: states rejected as $reason" "$twin_n" "$sent"
  most "monitor: states rejected as $reason" "$mon_n" "$sent"
  echo "ok: $reason: $sent sent; the twin counted $twin_n, the monitor $mon_n"
  bad_sum=$((bad_sum + sent))
done
while read -r what maker v reason sent; do
  case $what in
  state)
    tl=$(grep "tiltwin-twin: vehicle $v: rejected sample" "$WORK/twin.err")
    [ "$(echo "$tl" | grep -c .)" -eq 1 ] && echo "$tl" | grep -q "further '$reason' rejections" ||
      fail "twin: vehicle $v ($maker) should have one log line naming '$reason': $tl"
    ml=$(grep "tiltwin-monitor: vehicle $v: state seq [0-9]* rejected: " "$WORK/mon.err")
    [ "$(echo "$ml" | grep -c .)" -eq 1 ] && echo "$ml" | grep -q "rejected: $reason: " ||
      fail "monitor: vehicle $v ($maker) should have one log line naming '$reason': $ml"
    most "twin: estimates of vehicle $v's good samples" "$("$SYS_CHECK" estimates "$REC" "$v" | cut -d' ' -f1)" $N
    ;;
  estimate)
    n=$(grep -c "tiltwin-monitor: vehicle $v: estimate [0-9]* rejected: " "$WORK/mon.err")
    if [ "$sent" = refused ]; then
      [ "$n" -eq 0 ] || fail "monitor: $n estimates of vehicle $v ($maker), although the writer refused them all"
      echo "ok: $reason: no such estimate can be written (the writer refuses it), none arrived"
    else
      [ "$n" -eq 1 ] || fail "monitor: vehicle $v ($maker) should have one log line for its $reason estimates, has $n"
      get_mon_est_rejected mon_n "$M" "$reason"
      [ "$mon_n" -eq "$sent" ] || fail "monitor: $mon_n of $sent $reason estimates rejected (reliable: all)"
      echo "ok: $reason: the monitor rejected all $sent estimates of vehicle $v, logged once"
      est_sum=$((${est_sum:-0} + sent))
    fi
    ;;
  inactive) echo "note: the validator has no reason '$v' yet; maker $maker not run" ;;
  esac
done <"$WORK/table.out"
get_mon_estimates_rejected mon_est "$M"
[ "$mon_est" -eq "${est_sum:-0}" ] || fail "monitor: $mon_est estimates rejected, ${est_sum:-0} bad ones sent"
get_counter rejected "$T" rejected
most "twin: states rejected in all" "$rejected" "$bad_sum"
get_counter samples "$T" samples
get_counter estimates "$T" estimates
get_counter model_errors "$T" model_errors
[ "$samples" -eq $((estimates + rejected + model_errors)) ] ||
  fail "twin: $samples samples, but $estimates estimates + $rejected rejected + $model_errors model errors"

# ---- the flood
set -- $(grep '^flood ' "$WORK/flood.out")
[ "$#" -eq 6 ] || fail "sys_garbage flood printed no flood line"
SENT=$3 GOT_RATE=$4 W0=$5 W1=$6
# at least half the rate: under the sanitizers, beside other tests on two
# cores, sys_garbage itself reached 6700-8800 of the 10 000/s (still 70 times
# a vehicle's rate, which is what the flood is to be)
within "the flood's rate (bad samples/s; the test is of $RATE/s)" "$GOT_RATE" $((RATE / 2)) $((RATE * 11 / 10))
for k in rejected skipped; do
  get_counter "${k}0" "$T" "$k"
  get_counter "${k}1" "$WORK/twin.err" "$k"
done
accounted=$((rejected1 - rejected0 + skipped1 - skipped0))
# Every flood sample is rejected or, overwritten before the twin took it,
# counted as skipped (its seq gap closes with the next sample seen); the
# vehicles 1-3 may add a few skipped of their own.
within "twin: flood samples rejected or skipped (of $SENT sent)" "$accounted" "$SENT" $((SENT + SENT / 100))
echo "ok: flood: $SENT bad samples at $GOT_RATE/s; the twin rejected $((rejected1 - rejected0)), skipped $((skipped1 - skipped0))"
W_S=$(awk "BEGIN { print ($W1 - $W0) / 1e9 }")
lo=$(awk "BEGIN { printf \"%d\", 0.9 * 100 * $W_S }")
hi=$(awk "BEGIN { printf \"%d\", 1.1 * 100 * $W_S + 2 }")
# estimates: at most one per state sent in the window, the more of the
# states the recorder saw and the plant's 100 Hz: the recorder's best-effort
# states may lose a few under the flood (297 of 300 seen once under ASan),
# its reliable estimates do not
paced=$(awk "BEGIN { printf \"%d\", 100 * $W_S }")
for v in 1 2 3; do
  s=$("$SYS_CHECK" arrivals "$REC" state $v "$W0" "$W1")
  e=$("$SYS_CHECK" arrivals "$REC" estimate $v "$W0" "$W1")
  within "vehicle $v: states during the $W_S s flood (100 Hz)" "$s" "$lo" "$hi"
  within "vehicle $v: estimates during the $W_S s flood (one per state)" "$e" "$(((95 * s) / 100))" \
    $(((s > paced ? s : paced) + 2))
  echo "ok: vehicle $v during the flood: $s states, $e estimates"
done
set -- $(grep '^recover ' "$WORK/flood.out")
echo "ok: vehicle $2 recovered: its first good sample after the flood (seq $3) was estimated"
echo "PASS"
