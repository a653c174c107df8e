#!/bin/sh
# System test: one worker thread of a twin hangs while its process, and
# Cyclone's threads in it, run on (issue 17, docs/twin.md "Fleets"). On
# loopback: a plant with a fleet of 4 (vehicles 1..4), the primary twin with
# --threads 2 (worker 0 serves vehicles 2 and 4, worker 1 serves 1 and 3),
# its hot standby, a monitor and a recorder. tw_threadstop (ptrace, no hook
# in the twin) stops the primary's worker 0 for HANG s where it waits.
# Vehicles 2 and 4 get their estimates from worker 0, from the standby
# within one estimate deadline of the stop (the gap bounded on both sides),
# and from worker 0 again after it resumes; 1 and 3 from worker 1 alone all
# along. Every STALE_TWIN raised (the monitor's, at the lease that hands 2
# and 4 over) clears; none for 1 and 3; estimates delivered twice for one
# state at most one per vehicle and take-back; the monitor's /metrics counts
# the 4 handovers (2 and 4, away and back). The primary says once that
# worker 0 hangs and once that it runs again, and systemd's watchdog (a
# notify_listen socket) gets no ping while the worker hangs and gets them
# again after. No twin takes its own writers for another's; a second primary
# started at the end is reported once by each of the two, and by their
# /metrics (tiltwin_twin_shard_conflicts 1 while both run, 0 after; the
# second one's workers warming up).
# Skips (77) where ptrace is not permitted.
# usage (ctest): test_fleet_hang.sh TW_THREADSTOP NOTIFY_LISTEN
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/fleet_lib.sh"
. "$(dirname "$0")/http_lib.sh"
THREADSTOP=${1:?tw_threadstop} LISTEN=${2:?notify_listen}
HANG=2.5           # s the worker is stopped
HUNG_MAX=2.8       # s the twin may say it hung: HANG, its main thread's look every 20 ms, a loaded machine
WATCHDOG_US=400000 # the primary's WATCHDOG_USEC: a ping every 0.2 s while every worker runs
REC=$WORK/rec.jsonl

# tw_threadstop's own contract: a bad argument or a thread not in the process
# is one line on stderr and status 2
for bad in "1 1" "1 1 forever" "$$ 0 1" "$$ 1 1"; do
  "$THREADSTOP" $bad 2>"$WORK/bad.err"
  rc=$?
  [ "$rc" = 2 ] && [ "$(wc -l <"$WORK/bad.err")" = 1 ] ||
    fail "tw_threadstop $bad: status $rc, $(wc -l <"$WORK/bad.err") lines on stderr (2 and 1 expected)"
done

sys_start rec "$SYS_REC" $DDS --out "$REC"
sys_start mon "$SYS_MON" $DDS --json --no-view --log "$WORK/alerts.jsonl" --http 127.0.0.1:0
MON_PID=$PROC_LAST
sys_start notify "$LISTEN" "$WORK/notify.sock" 60
wait_until 5 grep -q listening "$WORK/notify.out" || fail "notify_listen did not start"
sys_start p env NOTIFY_SOCKET="$WORK/notify.sock" WATCHDOG_USEC=$WATCHDOG_US "$SYS_TWIN" $DDS --threads 2 --stats-every 1 \
  --http 127.0.0.1:0
P=$PROC_LAST
sys_start s "$SYS_TWIN" $DDS --standby --stats-every 1
S=$PROC_LAST
wait_until 5 grep -q "alert ids continue" "$WORK/mon.err" || fail "monitor did not start"
wait_until 5 grep -q "worker 1's estimate writer" "$WORK/p.err" || fail "the primary did not start"
wait_until 5 grep -q "worker 0's estimate writer" "$WORK/s.err" || fail "the standby did not start"
sleep 1 # discovery; the twins' watches see each other
sys_start plant "$SYS_PLANT" run "$SCEN/idle_flat.json" $DDS --realtime --fleet 4 --duration 8 --log "$WORK/plant.jsonl"
PLANT=$PROC_LAST
got_est() { [ "$("$SYS_CHECK" estimates "$REC" "$1" | cut -d' ' -f1)" -ge 10 ]; }
wait_until 8 got_est 2 || fail "no estimates for vehicle 2"
sleep 1

pings() { grep -c " WATCHDOG=1" "$WORK/notify.out"; }
http_url P_URL "$WORK/p.err"
http_url M_URL "$WORK/mon.err"
# gauge NAME [URL]: metric NAME's value on the primary's /metrics (or URL's)
gauge() { curl -s --max-time 2 "${2:-$P_URL}/metrics" | sed -n "s/^$1 \([0-9]*\)\$/\1/p"; }
not_hung() { [ "$(gauge tiltwin_twin_workers_hung)" = 0 ]; }
workers=$(gauge tiltwin_twin_workers) hung_before=$(gauge tiltwin_twin_workers_hung)
tid=$(grep -lx "tw-worker0" /proc/"$P"/task/*/comm | cut -d/ -f5)
[ -n "$tid" ] || fail "the primary has no thread named tw-worker0"
n0=$(pings)
sys_start stop "$THREADSTOP" "$P" "$tid" "$HANG"
STOP=$PROC_LAST
if ! wait_until 3 grep -q "^stopped" "$WORK/stop.out"; then
  proc_wait "$STOP" 5
  rc=$?
  [ "$rc" = 77 ] && { echo "SKIP: $(cat "$WORK/stop.err")"; exit 77; }
  fail "tw_threadstop did not stop worker 0 (status $rc)"
fi
echo "worker 0 (thread $tid) stopped for $HANG s"
# from one lease and a ping interval after the stop to 1 s before the resume
sleep 0.6
n1=$(pings)
hung_during=$(gauge tiltwin_twin_workers_hung)
sleep 1.0
n2=$(pings)
proc_alive "$STOP" || fail "the watchdog window overran the hang (the machine stalled this script for > 0.9 s)"
proc_wait "$STOP" 5 || fail "tw_threadstop failed (status $?)"
echo "worker 0 resumed"
resumed() { [ "$(pings)" -gt "$n2" ]; }
wait_until 2 resumed || fail "no watchdog ping within 2 s after worker 0 resumed"
wait_until 2 not_hung || fail "/metrics still says $(gauge tiltwin_twin_workers_hung) worker(s) hung 2 s after worker 0 resumed"
proc_wait "$PLANT" 20 || fail "plant failed (status $?)"
handovers=$(gauge tiltwin_monitor_twin_handovers_total "$M_URL")
# a configuration error: a second primary, with two workers too (in its
# warm-up all along: it is there to be reported, not to win vehicles by GUID);
# each of the two reports the other once, whatever its number of writers
# /metrics says the same: the shard conflict while the second primary is
# there (the primary's gauge back to 0 when it has gone, its counter kept),
# the second primary's two workers in their warm-up
info=$(curl -s --max-time 2 "$P_URL/metrics" | grep '^tiltwin_twin_info{')
conflicts_before=$(gauge tiltwin_twin_shard_conflicts) unserved=$(gauge tiltwin_twin_buckets_without_primary)
sys_start dup "$SYS_TWIN" $DDS --threads 2 --warmup 10 --http 127.0.0.1:0
DUP=$PROC_LAST
wait_until 5 grep -q "shard configuration error" "$WORK/dup.err" || fail "the second primary did not report the first"
wait_until 5 grep -q "shard configuration error" "$WORK/p.err" || fail "the primary did not report the second primary"
http_url DUP_URL "$WORK/dup.err"
sleep 0.5
conflicts_during=$(gauge tiltwin_twin_shard_conflicts) dup_conflicts=$(gauge tiltwin_twin_shard_conflicts "$DUP_URL")
dup_warming=$(gauge tiltwin_twin_workers_warming_up "$DUP_URL") p_warming=$(gauge tiltwin_twin_workers_warming_up)
proc_stop "$DUP" || fail "the second primary's exit status $?"
no_conflict() { [ "$(gauge tiltwin_twin_shard_conflicts)" = 0 ]; }
wait_until 3 no_conflict || fail "the primary's /metrics still says $(gauge tiltwin_twin_shard_conflicts) conflicts 3 s after the second primary stopped"
conflicts_seen=$(gauge tiltwin_twin_shard_conflicts_total)
sleep 0.5
proc_stop "$MON_PID" || fail "monitor exit status $?"
proc_stop "$P" || fail "primary exit status $?"
proc_stop "$S" || fail "standby exit status $?"

fail=0
echo "watchdog pings before the hang: $n0; while worker 0 hung: $((n2 - n1)) in 1 s"
[ "$n0" -ge 5 ] || { echo "FAIL: only $n0 watchdog pings in the 2.5 s before the hang (every 0.2 s)"; fail=1; }
[ "$n2" = "$n1" ] || { echo "FAIL: $((n2 - n1)) watchdog pings while worker 0 hung"; fail=1; }
echo "/metrics: $workers workers, $hung_before hung before the stop, $hung_during while worker 0 was stopped"
[ "$workers" = 2 ] && [ "$hung_before" = 0 ] && [ "$hung_during" = 1 ] ||
  { echo "FAIL: /metrics said $workers workers, $hung_before then $hung_during hung (2, 0 then 1 expected)"; fail=1; }
! grep -q "shard configuration error" "$WORK/s.err" || { echo "FAIL: the standby reported a configuration error"; fail=1; }
# vehicles 2 and 4 to the standby and back (P0 S0 P0 below), 1 and 3 never
echo "the monitor's /metrics: $handovers handovers from one twin writer to another"
[ "$handovers" = 4 ] || { echo "FAIL: the monitor counted '$handovers' handovers, not 4"; fail=1; }
echo "the primary's /metrics: $info; $unserved buckets without a primary; shard conflicts $conflicts_before," \
  "$conflicts_during with the second primary (it said $dup_conflicts), $conflicts_seen seen in all;" \
  "workers warming up: $p_warming, the second primary's $dup_warming"
[ "$info" = 'tiltwin_twin_info{shard="all",role="primary"} 1' ] || { echo "FAIL: the primary's info line"; fail=1; }
[ "$unserved" = 0 ] || { echo "FAIL: a lone primary of every vehicle saw buckets without a primary"; fail=1; }
[ "$conflicts_before" = 0 ] && [ "$conflicts_during" = 1 ] && [ "$dup_conflicts" = 1 ] && [ "$conflicts_seen" = 1 ] ||
  { echo "FAIL: shard conflicts not 0, 1 (and 1 on the second primary), then 1 seen"; fail=1; }
[ "$p_warming" = 0 ] && [ "$dup_warming" = 2 ] || { echo "FAIL: workers warming up not 0 and 2"; fail=1; }
for f in p dup; do
  n=$(grep -c "shard configuration error" "$WORK/$f.err")
  echo "$f: $n shard configuration error(s) reported"
  [ "$n" = 1 ] || { echo "FAIL: $f reported $n shard configuration errors, not 1 (one other twin)"; fail=1; }
done
grep "worker . has not run\|worker . runs again" "$WORK/p.err"
[ "$(grep -c "worker 0 has not run for .* s (hung)" "$WORK/p.err")" = 1 ] ||
  { echo "FAIL: the primary did not say once that worker 0 hangs"; fail=1; }
[ "$(grep -c "worker 0 runs again" "$WORK/p.err")" = 1 ] ||
  { echo "FAIL: the primary did not say once that worker 0 runs again"; fail=1; }
! grep -q "worker 1 has not run" "$WORK/p.err" || { echo "FAIL: the primary took worker 1 for hung"; fail=1; }
hung=$(sed -n 's/.*worker 0 runs again (hung for \([0-9.]*\) s)/\1/p' "$WORK/p.err")
ge "${hung:-0}" "$HANG" && ge "$HUNG_MAX" "${hung:-0}" ||
  { echo "FAIL: the primary said worker 0 hung for '${hung}' s, not $HANG..$HUNG_MAX"; fail=1; }

NAMES="P0=$(twin_guid "$WORK/p.err" 0) P1=$(twin_guid "$WORK/p.err" 1) S0=$(twin_guid "$WORK/s.err")"
t_stop=$(sed -n 's/^stopped [0-9]* at //p' "$WORK/stop.out")
t_resume=$(sed -n 's/^resumed [0-9]* at //p' "$WORK/stop.out")
for v in 1 3; do
  w=$(fleet_writers "$REC" $v $NAMES)
  echo "vehicle $v: $w"
  [ "$w" = P1 ] || { echo "FAIL: vehicle $v not served by worker 1 alone"; fail=1; }
  fleet_check_never_stale "$REC" $v || fail=1
done
for v in 2 4; do
  w=$(fleet_writers "$REC" $v $NAMES)
  echo "vehicle $v: $w"
  [ "$(fleet_plain "$w")" = "P0 S0 P0" ] || { echo "FAIL: vehicle $v: writers '$(fleet_plain "$w")', not P0 S0 P0"; fail=1; }
  fleet_check_takeovers $v "$w" S0 1 || fail=1
  fleet_check_stale_cleared "$REC" $v || fail=1
  # the hand-over follows the hang: worker 0 wrote up to the stop (0.1 s:
  # ten of its samples, for a loaded machine that delayed it just before),
  # and took the vehicle back after the resume (its 50 ms of quiet, the next
  # samples and the same margin as a takeover)
  fleet_runs "$REC" $v $NAMES | awk -v ts="$t_stop" -v tr="$t_resume" -v tmax="$TAKEOVER_MAX" -v v=$v '
    NR == 1 { d = ($3 - ts) / 1e9; printf "vehicle %d: worker 0 last wrote %.3f s after the stop\n", v, d
              if (d < -0.1 || d > 0.1) { print "FAIL: vehicle " v ": that is not within 0.1 s"; bad = 1 } }
    NR == 3 { d = ($2 - tr) / 1e9; printf "vehicle %d: worker 0 took it back %.3f s after the resume\n", v, d
              if (d < 0 || d > tmax) { print "FAIL: vehicle " v ": that is not within 0.." tmax " s"; bad = 1 } }
    END { exit bad }' || fail=1
done
dups=$(fleet_doubled "$REC")
# the take-back can deliver one state's estimate from both twins (docs/twin.md): one per vehicle of worker 0
echo "estimates delivered twice for one state: $dups"
[ "$dups" -le 2 ] || { echo "FAIL: $dups estimates delivered twice for one state, more than 2"; fail=1; }
[ "$fail" = 0 ] || fail "see above"
echo "PASS"
