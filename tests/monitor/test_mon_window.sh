#!/bin/sh
# DDS test of the window of kept alerts (--alert-keep 10), on its own domain:
#  - the monitor starts on a log of 2000 raised-and-cleared alerts and 3
#    active ones: it compacts the log to the 3 active and the last 10
#    cleared, and a late-joining Alert reader gets exactly those;
#  - then 40 more alerts are raised and cleared live (the twin killed and
#    restarted twice under 20 vehicles): the cleared ones beyond the window
#    are unregistered while it runs, and a second late joiner again gets
#    exactly the active alerts and the last 10 cleared, each raise and clear
#    once, the same set the log says is kept.
# usage: test_mon_window.sh MONITOR TESTPUB ALERTDUMP DOMAIN WORKDIR
set -u
MON=$1 PUB=$2 DUMP=$3 DOM=$4 WORK=$5
LOG=$WORK/alerts.jsonl
KEEP=10
. "$(dirname "$0")/lib.sh"

pairs() { # "alert_id state" per line of a JSON-lines file, sorted
  sed -n 's/.*"alert_id":\([0-9]*\),.*"state":"\([A-Z]*\)".*/\1 \2/p' "$1" | sort
}

# kept LOG: the pairs a late joiner must get, from the log in file order:
# every active alert's raise, and raise and clear of the last $KEEP cleared.
kept() {
  sed -n 's/.*"alert_id":\([0-9]*\),.*"state":"\([A-Z]*\)".*/\1 \2/p' "$1" | awk -v keep="$KEEP" '
    $2 == "RAISED" { raised[$1] = 1 }
    $2 == "CLEARED" { order[n++] = $1; cleared[$1] = 1 }
    END {
      for (id in raised) if (!(id in cleared)) print id, "RAISED"
      for (i = (n > keep ? n - keep : 0); i < n; i++) {
        if (order[i] in raised) print order[i], "RAISED"
        print order[i], "CLEARED"
      }
    }' | sort
}

# same_set WHAT EXPECTED GOT: fails unless the two pair files are equal.
same_set() {
  cmp -s "$2" "$3" || fail "$1: late reader and kept set differ: $(diff "$2" "$3" | head -20)"
}

rec() { # rec ID VEHICLE KIND STATE: one record of the log's format
  printf '{"alert_id":%d,"vehicle_id":%d,"monitor_id":7,"kind":"%s","severity":"WARNING","state":"%s",' "$1" "$2" "$3" "$4"
  printf '"raise_t_ns":%d000,"clear_t_ns":%s,"value":0.1,"threshold":0.035,"reason":"earlier run"}\n' "$1" \
    "$([ "$4" = CLEARED ] && echo "$1"001 || echo 0)"
}
i=1
while [ "$i" -le 2000 ]; do
  rec "$i" 900 DIVERGENCE RAISED
  rec "$i" 900 DIVERGENCE CLEARED
  i=$((i + 1))
done >"$LOG"
for v in 1 2 3; do rec $((2000 + v)) $((900 + v)) TIP_WARNING RAISED; done >>"$LOG"

MONARGS="--domain $DOM --log $LOG --monitor-id 7 --json --no-view --stale-plant 0.5 --stale-twin 0.5"
proc_start "$MON" $MONARGS --alert-keep $KEEP --log-slack 100 >"$WORK/mon.out" 2>"$WORK/mon.err"
M=$PROC_LAST
wait_n 5 1 "$WORK/mon.err" "keeps 3 active and $KEEP cleared alerts; log compacted to them" ||
  fail "the monitor did not compact the log of 4003 records to the window"
[ "$(grep -c . "$LOG")" -eq $((3 + 2 * KEEP)) ] || fail "compacted log holds $(grep -c . "$LOG") records"
kept "$LOG" >"$WORK/kept1.pairs"
"$DUMP" --domain "$DOM" --duration 1.5 >"$WORK/dump1.out" 2>"$WORK/dump1.err" || fail "first alert reader failed"
pairs "$WORK/dump1.out" >"$WORK/dump1.pairs"
same_set "after the restart" "$WORK/kept1.pairs" "$WORK/dump1.pairs"
echo "restart on 4003 records: log compacted to $(grep -c . "$LOG"), late reader got $(grep -c . "$WORK/dump1.out") samples"

PUBARGS="--domain $DOM --vehicles 20 --tip-vehicle 0 --pause-vehicle 0"
proc_start "$PUB" $PUBARGS --duration 30 --topics state >"$WORK/plant.out" 2>&1
P=$PROC_LAST
for round in 1 2; do
  proc_start "$PUB" $PUBARGS --duration 30 --topics estimate >"$WORK/twin$round.out" 2>&1
  T=$PROC_LAST
  wait_n 5 $((20 * (round - 1))) "$WORK/mon.out" '"kind":"STALE_TWIN"' '"state":"CLEARED"' ||
    fail "round $round: STALE_TWIN not cleared after the twin came back"
  sleep 1
  proc_kill "$T"
  wait_n 5 $((20 * round)) "$WORK/mon.out" '"kind":"STALE_TWIN"' '"state":"RAISED"' ||
    fail "round $round: not every vehicle went STALE_TWIN"
done
proc_start "$PUB" $PUBARGS --duration 30 --topics estimate >"$WORK/twin3.out" 2>&1
wait_n 5 40 "$WORK/mon.out" '"kind":"STALE_TWIN"' '"state":"CLEARED"' || fail "STALE_TWIN not cleared the second time"
sleep 0.5
"$DUMP" --domain "$DOM" --duration 1.5 >"$WORK/dump2.out" 2>"$WORK/dump2.err" || fail "second alert reader failed"
proc_stop "$M" || fail "monitor exit status $? after SIGTERM"

kept "$LOG" >"$WORK/kept2.pairs"
pairs "$WORK/dump2.out" >"$WORK/dump2.pairs"
[ -z "$(uniq -d "$WORK/dump2.pairs")" ] || fail "duplicate samples on the Alert topic: $(uniq -d "$WORK/dump2.pairs")"
same_set "after 40 live alerts" "$WORK/kept2.pairs" "$WORK/dump2.pairs"
[ "$(grep -c ' CLEARED' "$WORK/dump2.pairs")" -eq "$KEEP" ] || fail "late reader did not get exactly $KEEP cleared alerts"
NEWEST=$(sed -n 's/.*"alert_id":\([0-9]*\),.*"state":"CLEARED".*/\1/p' "$WORK/mon.out" | tail -n "$KEEP" | sort)
[ "$(grep ' CLEARED' "$WORK/dump2.pairs" | cut -d' ' -f1 | sort)" = "$NEWEST" ] ||
  fail "the window is not the $KEEP alerts cleared last"
LEFT=$(sed -n 's/.*cleared alerts (\([0-9]*\) left the window).*/\1/p' "$WORK/mon.err")
[ -n "$LEFT" ] && [ "$LEFT" -ge $((2000 - KEEP + 40)) ] || fail "summary: '$LEFT' alerts left the window"
echo "after 40 live alerts: $LEFT left the window, late reader got $(grep -c . "$WORK/dump2.out") samples: the kept set"
echo "PASS"
