#!/bin/sh
# tiltwin-topic on the demo fleet (3 s of it): record beside a live twin and
# monitor while hz and echo watch; then info, sqlite3 and the plant's log
# agree on every vehicle's ChassisState count, hz says 100 Hz within 5 %,
# echo --json holds every IDL field (tw_probe's tables), export holds every
# message, and the recording played into a fresh twin and monitor raises
# the same alerts (vehicle, kind, raise_t_ns) as live (see "play" below).
. "$(dirname "$0")/lib.sh"
REC=$WORK/rec.db

# live_run: recorder, monitor, twin, hz and two echos beside the fleet.
live_run() {
  rm -f "$REC" "$WORK/live.alerts.jsonl"
  start rec "$TOPIC" record --out "$REC" $DDS
  REC_PID=$PROC_LAST
  start mon "$TP_MON" $DDS --json --no-view --log "$WORK/live.alerts.jsonl"
  MON_PID=$PROC_LAST
  start twin "$TP_TWIN" $DDS
  TWIN_PID=$PROC_LAST
  start hz "$TOPIC" hz ChassisState $DDS
  HZ_PID=$PROC_LAST
  start echo_state "$TOPIC" echo tiltwin/ChassisState --json --count 50 $DDS
  ECHO1_PID=$PROC_LAST
  start echo_est "$TOPIC" echo TwinEstimate --json --count 50 --vehicle 2 $DDS
  ECHO2_PID=$PROC_LAST
  wait_until 5 grep -q "alert ids continue" "$WORK/mon.err" || fail "the monitor did not start"
  sleep 0.5
  fleet live 3
  sleep 0.5
  # hz until the fleet is over (SIGTERM: its final block), so that its window
  # holds the whole run: on a loaded machine the plant falls behind and
  # catches up within it, and only the whole run is at 100 Hz.
  proc_stop "$HZ_PID" || fail "hz exit status $?"
  for p in $ECHO1_PID $ECHO2_PID; do proc_wait "$p" 10 || fail "echo exit status $?"; done
  proc_stop "$MON_PID" || fail "monitor exit status $?"
  proc_stop "$TWIN_PID" || fail "twin exit status $?"
  proc_stop "$REC_PID" || fail "recorder exit status $?"
}

# orphans: live estimates made from a state the recorder does not hold.
orphans() {
  sql "$REC" "SELECT count(*) FROM messages e WHERE e.topic = 'tiltwin/TwinEstimate' AND e.kind = 0 AND NOT EXISTS
    (SELECT 1 FROM messages s WHERE s.topic = 'tiltwin/ChassisState' AND s.kind = 0 AND s.vehicle_id = e.vehicle_id
     AND s.t_ns = e.t_ns)"
}

# The plant's first states go out while its writer is being discovered (best
# effort): when the live twin matched it sooner than the recorder did, the
# recording lacks states the twin used and no replay can repeat the run, so
# the live run is made again; after three such runs the machine is too
# loaded to judge (exit 77: skipped).
live_run
for again in 2 3; do
  [ "$(orphans)" -eq 0 ] && break
  echo "note: the live twin matched the plant before the recorder did; live run $again"
  DDS="--domain $TP_DOMAIN --dds-tag tiltwin-topic-again$again-$$-$(date +%s%N)"
  live_run
done
if [ "$(orphans)" -ne 0 ]; then
  echo "SKIP: in three live runs the twin matched the plant before the recorder: nothing to replay"
  exit 77
fi

# ---- counts: info, sqlite3 and the plant's log, per vehicle
"$TOPIC" info "$REC" >"$WORK/info.out" || fail "info exit status $?"
for v in 1 2 3; do
  n_info=$(awk -v v="$v" '$1 == "tiltwin/ChassisState" && $2 == "vehicle" && $3 == v { print $4 }' "$WORK/info.out")
  n_sql=$(sql "$REC" "SELECT count(*) FROM messages WHERE topic = 'tiltwin/ChassisState' AND kind = 0 AND vehicle_id = $v")
  range=$(sql "$REC" "SELECT min(t_ns) || ' ' || max(t_ns) FROM messages WHERE topic = 'tiltwin/ChassisState' AND kind = 0 AND vehicle_id = $v")
  first=${range% *}
  n_log=$(plant_states "$WORK/live.plant.jsonl" "$v" "$first")
  echo "vehicle $v: info $n_info, sqlite3 $n_sql, plant log $n_log (from t_ns $first on)"
  [ -n "$n_info" ] && [ "$n_info" = "$n_sql" ] && [ "$n_sql" = "$n_log" ] || fail "vehicle $v: counts differ"
  # Best effort: what the plant wrote before the recorder matched its writer is lost: discovery, well
  # under 0.5 s even on a loaded machine (0.01 to 0.12 s seen).
  [ "$first" -le 500000000 ] || fail "vehicle $v: the recording starts only at t_ns $first"
  [ "$n_sql" -ge 200 ] || fail "vehicle $v: only $n_sql states recorded"
done

# ---- hz: the plant's 100 Hz within 5 %, every vehicle
grep -A3 '^final:' "$WORK/hz.out" >"$WORK/hz.final"
[ "$(grep -c '^vehicle' "$WORK/hz.final")" -eq 3 ] || fail "hz reported $(grep -c '^vehicle' "$WORK/hz.final") vehicles, not 3"
awk '/^vehicle/ { print } /^vehicle/ && ($4 < 95 || $4 > 105) { bad = 1 } END { exit bad }' "$WORK/hz.final" ||
  fail "hz is not within 5 % of 100 Hz"

# ---- echo --json: every line parses and has exactly the IDL's members (tw_probe's field tables)
for t in ChassisState:echo_state TwinEstimate:echo_est; do
  type=${t%%:*}
  out=$WORK/${t#*:}.out
  [ "$(wc -l <"$out")" -eq 50 ] || fail "echo $type printed $(wc -l <"$out") lines, not 50"
  want=$("$TP_PROBE" fields | awk -v t="$type" '$1 == t { $1 = ""; print substr($0, 2) }')
  jq -e -r 'keys_unsorted | join(" ")' "$out" | sort -u >"$WORK/$type.keys" || fail "echo $type: not JSON"
  [ "$(cat "$WORK/$type.keys")" = "$want" ] || fail "echo $type members '$(cat "$WORK/$type.keys")' are not '$want'"
done
jq -e 'select(.vehicle_id != 2)' "$WORK/echo_est.out" >/dev/null && fail "echo --vehicle 2 printed another vehicle"
jq -e '(.trajectory | length) == 0 and (.traj_t | length) > 0 and (.traj_angle | length) == (.traj_t | length) and
  (.traj_rate | length) == (.traj_t | length)' "$WORK/echo_est.out" >/dev/null ||
  fail "echo: no trajectory points in traj_t, traj_angle and traj_rate (or points in the old trajectory)"
echo "echo: 50 ChassisState and 50 TwinEstimate lines, every field of the IDL"

# ---- export: every message once (JSON lines), every state (CSV)
total=$(sql "$REC" "SELECT count(*) FROM messages")
"$TOPIC" export "$REC" --jsonl >"$WORK/export.jsonl" || fail "export --jsonl exit status $?"
[ "$(jq -c . "$WORK/export.jsonl" | wc -l)" -eq "$total" ] || fail "export --jsonl holds not the $total messages"
"$TOPIC" export "$REC" --csv --topics ChassisState >"$WORK/export.csv" || fail "export --csv exit status $?"
states=$(sql "$REC" "SELECT count(*) FROM messages WHERE topic = 'tiltwin/ChassisState' AND kind = 0")
[ "$(($(wc -l <"$WORK/export.csv") - 1))" -eq "$states" ] || fail "export --csv holds not the $states states"
echo "export: $total messages as JSON lines, $states states as CSV rows"

# ---- play into a fresh twin and monitor
# The twin reads the latest state (KEEP_LAST 1): on a loaded machine it
# skips some, and which it skips is not repeatable. So the replay gives the
# fresh twin exactly the states the live twin estimated from (the recording
# holds the live estimates: same vehicle and t_ns), evenly paced by data time
# (--clock data) at half speed so that it skips none; then its estimates,
# and the monitor's TIP and DIVERGENCE
# alerts made from them, must be the live ones to the nanosecond. STALE
# alerts judge arrival times, which a replay at another speed changes on
# purpose; they are listed, not compared.
est_live=$(sed -n 's/.*"estimates":\([0-9]*\).*/\1/p' "$WORK/twin.err" | tail -n 1)
est_rec=$(sql "$REC" "SELECT count(*) FROM messages WHERE topic = 'tiltwin/TwinEstimate' AND kind = 0")
[ "$est_live" = "$est_rec" ] || fail "the live twin made $est_live estimates, the recording holds $est_rec"
cp "$REC" "$WORK/play.db"
sql "$WORK/play.db" "DELETE FROM messages WHERE topic = 'tiltwin/ChassisState' AND kind = 0 AND NOT EXISTS
  (SELECT 1 FROM messages e WHERE e.topic = 'tiltwin/TwinEstimate' AND e.kind = 0 AND e.vehicle_id = messages.vehicle_id
   AND e.t_ns = messages.t_ns)"
echo "play: the $est_rec states the live twin estimated from, of $states"
# replay_run N RATE: a fresh twin and monitor, the copy played at RATE x
# real time into them; true when the twin estimated from every state played.
replay_run() {
  DDS="--domain $TP_DOMAIN --dds-tag tiltwin-topic-play$1-$$-$(date +%s%N)"
  rm -f "$WORK/play.alerts.jsonl"
  start mon2 "$TP_MON" $DDS --json --no-view --log "$WORK/play.alerts.jsonl"
  MON_PID=$PROC_LAST
  start twin2 "$TP_TWIN" $DDS
  TWIN_PID=$PROC_LAST
  wait_until 5 grep -q "alert ids continue" "$WORK/mon2.err" || fail "the second monitor did not start"
  start play "$TOPIC" play "$WORK/play.db" --topics ChassisState --rate "$2" --readers 2 --clock data $DDS
  proc_wait "$PROC_LAST" 30 || fail "play exit status $?"
  sleep 0.5
  proc_stop "$MON_PID" || fail "monitor exit status $?"
  proc_stop "$TWIN_PID" || fail "twin exit status $?"
  est_play=$(sed -n 's/.*"estimates":\([0-9]*\).*/\1/p' "$WORK/twin2.err" | tail -n 1)
  [ "$est_play" = "$est_rec" ] && return 0
  echo "note: replay $1 at ${2}x: the twin estimated from $est_play of $est_rec states (it stalled)"
  return 1
}

# Even at half speed a stalled twin (2 cores shared; slower under ASan) can
# skip a state; the replay is then no repetition of the live input and is
# made again, slower; after three such replays the machine is too loaded to
# judge (exit 77: skipped).
if ! { replay_run 1 0.5 || replay_run 2 0.25 || replay_run 3 0.25; }; then
  echo "SKIP: three replays lost states to stalls of the loaded machine: nothing to compare"
  exit 77
fi
for run in live play; do
  jq -r '[.vehicle_id, .kind, .raise_t_ns] | @tsv' "$WORK/$run.alerts.jsonl" | sort -u >"$WORK/$run.all"
  grep -v STALE "$WORK/$run.all" >"$WORK/$run.alerts"
done
[ -s "$WORK/live.alerts" ] || fail "no alert live: the demo fleet raises some"
diff "$WORK/live.alerts" "$WORK/play.alerts" || fail "the replay's alerts (>) differ from live (<)"
echo "play: the same $(wc -l <"$WORK/live.alerts") TIP and DIVERGENCE alerts (vehicle, kind, raise_t_ns) as live;" \
  "STALE live: $(grep -c STALE "$WORK/live.all"), replayed: $(grep -c STALE "$WORK/play.all")"
echo "PASS"
