#!/bin/sh
# SIGKILL the recorder 2.5 s into a 4 s fleet run: the file opens, info
# works, and it holds every state the plant sent from the recording's first
# up to at most one second before the kill (commits every 0.2 s, WAL).
. "$(dirname "$0")/lib.sh"
REC=$WORK/kill.db
start rec "$TOPIC" record --out "$REC" tiltwin/ChassisState $DDS
REC_PID=$PROC_LAST
sleep 0.5
start plant "$TP_PLANT" run "$DEMO/obstacle.json" "$DEMO/slope.json" "$DEMO/idle.json" --realtime --duration 4 \
  --log "$WORK/kill.plant.jsonl" $DDS
PLANT_PID=$PROC_LAST
sleep 2.5
kill_ns=$(date +%s%N)
proc_kill "$REC_PID"
proc_wait "$PLANT_PID" 30 || fail "the plant failed (status $?)"
"$TOPIC" info "$REC" >"$WORK/info.out" || fail "info of the killed recording: exit status $?"
# Data time at the kill: the plant runs in real time, so a state's t_ns and
# its arrival differ by a constant (the first recorded state gives it).
off=$(sql "$REC" "SELECT recv_ns - t_ns FROM messages WHERE kind = 0 ORDER BY id LIMIT 1")
kill_t=$((kill_ns - off))
for v in 1 3; do
  range=$(sql "$REC" "SELECT min(t_ns) || ' ' || max(t_ns) || ' ' || count(*) FROM messages WHERE kind = 0 AND vehicle_id = $v")
  set -- $range
  n_info=$(awk -v v="$v" '$1 == "tiltwin/ChassisState" && $3 == v { print $4 }' "$WORK/info.out")
  n_log=$(plant_states "$WORK/kill.plant.jsonl" "$v" "$1" "$2")
  lost_ms=$(((kill_t - $2) / 1000000))
  echo "vehicle $v: $3 states (info $n_info, plant log $n_log between them), the last $lost_ms ms before the kill"
  [ "$3" = "$n_log" ] && [ "$3" = "$n_info" ] || fail "vehicle $v: states missing before the last recorded one"
  [ "$lost_ms" -le 1000 ] || fail "vehicle $v: the recording ends $lost_ms ms before the kill (at most 1000)"
  [ "$lost_ms" -ge 0 ] || fail "vehicle $v: a state recorded $lost_ms ms after the kill"
done
echo "PASS"
