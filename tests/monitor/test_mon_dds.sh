#!/bin/sh
# DDS test of tiltwin-monitor against mon_testpub on its own domain:
#  - TIP_IMMINENT raised for the tipping vehicle, STALE only for the paused one,
#    garbage states rejected and reported;
#  - SIGKILL the monitor, restart it on the same log: ids continue, the open
#    TIP_IMMINENT is cleared with its old id, and the log plus a late-joining
#    Alert reader hold every alert event exactly once;
#  - the restarted monitor runs with --validate and reports the known axis and
#    margin errors of the synthetic truth.
# usage: test_mon_dds.sh MONITOR TESTPUB ALERTDUMP DOMAIN WORKDIR
set -u
MON=$1 PUB=$2 DUMP=$3 DOM=$4 WORK=$5
LOG=$WORK/alerts.jsonl
. "$(dirname "$0")/lib.sh"

pairs() { # "alert_id state" per line of a JSON-lines file, sorted
  sed -n 's/.*"alert_id":\([0-9]*\),.*"state":"\([A-Z]*\)".*/\1 \2/p' "$1" | sort
}

# Stale limits of 0.5 s (the contract's deadlines still drive the statuses):
# a loaded CI machine can stall a publisher for more than 0.1 s, and the
# test must not depend on that; the paused vehicle is silent for 1.5 s.
MONARGS="--domain $DOM --log $LOG --monitor-id 7 --json --no-view --stale-plant 0.5 --stale-twin 0.5"
proc_start "$MON" $MONARGS >"$WORK/a.out" 2>"$WORK/a.err"
A=$PROC_LAST
sleep 0.5
proc_start "$PUB" --domain "$DOM" --duration 10 >"$WORK/pub.out" 2>&1
P=$PROC_LAST

wait_n 9 1 "$WORK/a.out" '"vehicle_id":2,' '"kind":"STALE_PLANT"' '"state":"CLEARED"' ||
  fail "no STALE_PLANT raise and clear for the paused vehicle 2"
[ "$(matching "$WORK/a.out" '"vehicle_id":1,' '"kind":"TIP_IMMINENT"' '"state":"RAISED"')" -eq 1 ] ||
  fail "TIP_IMMINENT not raised exactly once for vehicle 1"
[ "$(matching "$WORK/a.out" '"vehicle_id":1,' '"kind":"STALE_')" -eq 0 ] ||
  fail "vehicle 1 went stale although it kept publishing"
[ "$(matching "$WORK/a.out" '"vehicle_id":2,' '"kind":"STALE_PLANT"' '"state":"RAISED"')" -eq 1 ] ||
  fail "STALE_PLANT for vehicle 2 not raised exactly once"
grep -q 'rejected: nonfinite' "$WORK/a.err" || fail "NaN state not reported"
grep -q 'rejected: time-backwards' "$WORK/a.err" || fail "time-backwards state not reported"
kill -USR1 "$A" # summary on demand: the garbage is counted by kind
wait_n 3 1 "$WORK/a.err" 'states: [0-9]* accepted, 2 rejected nonfinite=1 time-backwards=1,' ||
  fail "SIGUSR1 summary does not count one NaN and one time-backwards state"
echo "monitor A: $(grep -c . "$WORK/a.out") alert events before SIGKILL; $(grep 'states:' "$WORK/a.err")"

proc_kill "$A"
LAST_A=$(pairs "$LOG" | cut -d' ' -f1 | sort -n | tail -1)
proc_start "$MON" $MONARGS --validate >"$WORK/b.out" 2>"$WORK/b.err"
B=$PROC_LAST

wait_n 9 1 "$WORK/b.out" '"vehicle_id":1,' '"kind":"TIP_IMMINENT"' '"state":"CLEARED"' ||
  fail "restarted monitor did not clear TIP_IMMINENT"
proc_kill "$P" # a crashed plant: no dispose, its writers lose liveliness
for v in 1 2; do
  wait_n 3 1 "$WORK/b.out" "\"vehicle_id\":$v," '"kind":"STALE_PLANT"' '"state":"RAISED"' ||
    fail "no STALE_PLANT for vehicle $v after the plant was killed"
done
sleep 0.5
"$DUMP" --domain "$DOM" --duration 2 >"$WORK/dump.out" 2>"$WORK/dump.err" || fail "alert reader failed"
proc_stop "$B"; RC=$?
[ "$RC" -eq 0 ] || fail "monitor B exit status $RC after SIGTERM"

grep -q "ids continue after $LAST_A" "$WORK/b.err" || fail "monitor B did not continue after id $LAST_A"
[ "$(matching "$WORK/b.out" '"kind":"TIP_IMMINENT"' '"state":"RAISED"')" -eq 0 ] ||
  fail "restarted monitor raised TIP_IMMINENT again"
TIP_R=$(grep '"kind":"TIP_IMMINENT"' "$LOG" | grep '"state":"RAISED"' | sed 's/.*"alert_id":\([0-9]*\),.*/\1/')
TIP_C=$(grep '"kind":"TIP_IMMINENT"' "$LOG" | grep '"state":"CLEARED"' | sed 's/.*"alert_id":\([0-9]*\),.*/\1/')
[ -n "$TIP_R" ] && [ "$TIP_R" = "$TIP_C" ] || fail "TIP_IMMINENT raise ($TIP_R) and clear ($TIP_C) ids differ"
NEW_MIN=$(sed -n 's/.*"alert_id":\([0-9]*\),.*"state":"RAISED".*/\1/p' "$WORK/b.out" | sort -n | head -1)
[ -n "$NEW_MIN" ] && [ "$NEW_MIN" -gt "$LAST_A" ] || fail "new ids ($NEW_MIN) do not continue after $LAST_A"
[ -z "$(pairs "$LOG" | uniq -d)" ] || fail "duplicate events in the log: $(pairs "$LOG" | uniq -d)"
[ -z "$(pairs "$WORK/dump.out" | uniq -d)" ] || fail "duplicate events on the Alert topic"
pairs "$LOG" >"$WORK/log.pairs"
pairs "$WORK/dump.out" >"$WORK/dump.pairs"
cmp -s "$WORK/log.pairs" "$WORK/dump.pairs" || fail "log and Alert topic differ: $(diff "$WORK/log.pairs" "$WORK/dump.pairs")"
grep -q "validation axis angle (same wheels): n=[1-9][0-9]* mean=0.05 rms=0.05 max|.|=0.05 rad" "$WORK/b.err" ||
  fail "validation did not report the 0.05 rad axis error"
DIST=$(sed -n 's/.*validation axis distance (same wheels): n=[1-9][0-9]* .*max|.|=\([^ ]*\) m/\1/p' "$WORK/b.err")
[ -n "$DIST" ] && awk -v d="$DIST" 'BEGIN { exit !(d < 1e-9) }' || fail "validation axis distance '$DIST' not 0"
grep -q "validation static margin error: n=[1-9][0-9]* mean=0.04 " "$WORK/b.err" ||
  fail "validation did not report the 0.04 m margin error"
echo "log: $(grep -c . "$LOG") events, ids 1..$(cut -d' ' -f1 "$WORK/log.pairs" | sort -n | tail -1); late reader: $(grep -c . "$WORK/dump.out") events, identical set"
echo "PASS"
