#!/bin/sh
# System test: a sharded twin with a hot standby across three "hosts"
# (network namespaces on one bridge, docs/twin.md "Fleets"):
#   host P: the plant, a fleet of 4 (vehicles 1..4: buckets 1..4);
#   host T: twin shard 0/2 (vehicles 2, 4), twin shard 1/2 (1, 3) and the
#           standby of shard 0/2, all with --warmup 0.5;
#   host M: the monitor and a recorder.
# Every vehicle gets its estimates from exactly one twin: 1 and 3 only from
# shard 1; 2 and 4 from shard 0's primary, from the standby after a SIGKILL
# of the primary (within one estimate deadline: the gap is bounded on both
# sides), from the restarted primary after its warm-up, from the standby
# during a SIGSTOP of it, from it again after SIGCONT, and from the standby
# once more when it is stopped for good (SIGTERM: it unregisters, the
# standby follows at once), which the monitor counts as 10 handovers. The
# monitor's STALE_TWIN for 2 and 4 (raised at the lease that hands them
# over) clears with the standby's first estimate; none for 1 and 3. A second primary for shard 0 is reported by the twins,
# and the standby reports the vehicles left without a primary when shard 0's
# primary has gone, on stderr and on its /metrics (tiltwin_twin_buckets_
# without_primary: 0 while both primaries run, 60 after). Needs root (skips 77 otherwise);
# every namespace is deleted and every process stopped on every exit path.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/fleet_lib.sh"
. "$(dirname "$0")/http_lib.sh"
[ "$(id -u)" = 0 ] || { echo "SKIP: needs root for ip netns (running as uid $(id -u))"; exit 77; }
command -v ip >/dev/null 2>&1 || fail "running as root, but 'ip' is not installed (Debian package iproute2)"

id=$$
NP=twfP$id NT=twfT$id NM=twfM$id
VT=twfvt$id VM=twfvm$id
NET=10.78.$((id % 250 + 1))
A_P=$NET.1 A_T=$NET.2 A_M=$NET.3
netns_cleanup() {
  proc_cleanup # the processes first: they run inside the namespaces
  ip netns del "$NP" 2>/dev/null
  ip netns del "$NT" 2>/dev/null
  ip netns del "$NM" 2>/dev/null
  return 0
}
trap 'netns_cleanup' EXIT

setup() { # the bridge lives in P; T and M hang on it by veth pairs
  exec 3>&2 2>"$WORK/setup.err"
  ip netns add "$NP" && ip netns add "$NT" && ip netns add "$NM" &&
    ip -n "$NP" link add br0 type bridge && ip -n "$NP" link set br0 up &&
    ip link add "$VT" netns "$NT" type veth peer name "${VT}p" netns "$NP" &&
    ip link add "$VM" netns "$NM" type veth peer name "${VM}p" netns "$NP" &&
    ip -n "$NP" link set "${VT}p" master br0 up && ip -n "$NP" link set "${VM}p" master br0 up &&
    ip -n "$NP" addr add "$A_P/24" dev br0 && ip -n "$NT" addr add "$A_T/24" dev "$VT" &&
    ip -n "$NM" addr add "$A_M/24" dev "$VM" &&
    ip -n "$NT" link set "$VT" up && ip -n "$NM" link set "$VM" up &&
    ip -n "$NP" link set lo up && ip -n "$NT" link set lo up && ip -n "$NM" link set lo up
  _rc=$?
  exec 2>&3 3>&-
  return $_rc
}
setup || fail "cannot set up the namespaces: $(tr '\n' ' ' <"$WORK/setup.err") (needs CAP_SYS_ADMIN and CAP_NET_ADMIN)"

CFG=$SYS_SRC/config/dds/multihost.xml
# on NS IFACE PEER1 PEER2 CMD...: CMD on that host, configured the documented way (docs/multihost.md)
on() {
  ns=$1 ifc=$2 p1=$3 p2=$4
  shift 4
  exec env TILTWIN_IFACE="$ifc" TILTWIN_PEER_1="$p1" TILTWIN_PEER_2="$p2" ip netns exec "$ns" "$@"
}
onP() { on "$NP" br0 "$A_T" "$A_M" "$@"; }
onT() { on "$NT" "$VT" "$A_P" "$A_M" "$@"; }
onM() { on "$NM" "$VM" "$A_P" "$A_T" "$@"; }
FDDS="$DDS --dds-config $CFG"
TWIN="$SYS_TWIN $FDDS --warmup 0.5 --stats-every 1"
REC=$WORK/rec.jsonl

sys_start rec onM "$SYS_REC" $FDDS --out "$REC"
sys_start mon onM "$SYS_MON" $FDDS --json --no-view --log "$WORK/alerts.jsonl"
MON_PID=$PROC_LAST
sys_start p0 onT $TWIN --shard 0/2
P0=$PROC_LAST
sys_start p1 onT $TWIN --shard 1/2
P1=$PROC_LAST
sys_start s0 onT $TWIN --shard 0/2 --standby --http 127.0.0.1:0
S0=$PROC_LAST
wait_until 5 grep -q "alert ids continue" "$WORK/mon.err" || fail "monitor did not start"
wait_until 5 grep -q "estimate writer" "$WORK/p0.err" "$WORK/p1.err" "$WORK/s0.err" || fail "the twins did not start"
sleep 2.5 # discovery across the bridge; the watch settles (2 liveliness leases)
sys_start plant onP "$SYS_PLANT" run "$SCEN/idle_flat.json" $FDDS --realtime --fleet 4 --duration 14 \
  --log "$WORK/plant.jsonl"
PLANT=$PROC_LAST
got_est() { [ "$("$SYS_CHECK" estimates "$REC" "$1" | cut -d' ' -f1)" -ge 10 ]; }
wait_until 8 got_est 2 || fail "no estimates for vehicle 2 on host M"
# the standby's /metrics, on host T's loopback: s0_metrics [NAME]
http_url S0_URL "$WORK/s0.err"
s0_metrics() { ip netns exec "$NT" curl -s --max-time 2 "$S0_URL/metrics" | grep "^${1:-tiltwin_twin_}"; }
s0_unserved() { s0_metrics 'tiltwin_twin_buckets_without_primary ' | cut -d' ' -f2; }
S0_INFO=$(s0_metrics tiltwin_twin_info) S0_UNSERVED=$(s0_unserved)
sleep 1.5
proc_kill "$P0"
echo "SIGKILL shard 0's primary"
sleep 2
sys_start p0b onT $TWIN --shard 0/2
P0B=$PROC_LAST
echo "restarted shard 0's primary"
sleep 2.5
kill -STOP "$P0B"
echo "SIGSTOP shard 0's primary"
sleep 1.5
kill -CONT "$P0B"
echo "SIGCONT shard 0's primary"
sleep 1.5
# a configuration error: a second primary for shard 0, for a moment (in its
# warm-up all along: it is there to be reported, not to win vehicles by GUID)
sys_start dup onT $TWIN --shard 0/2 --warmup 10
DUP=$PROC_LAST
wait_until 5 grep -q "shard configuration error" "$WORK/dup.err" || fail "the second primary did not report the first"
wait_until 5 grep -q "shard configuration error" "$WORK/p0b.err" ||
  fail "shard 0's primary did not report the second primary"
proc_stop "$DUP" || fail "the second primary's exit status $?"
sleep 0.5
proc_stop "$P0B" || fail "shard 0's primary's exit status $?"
echo "SIGTERM shard 0's primary"
wait_until 3 grep -q "no primary twin serves 60 of 120 vehicle buckets" "$WORK/s0.err" ||
  fail "the standby did not report the buckets left without a primary"
unserved_60() { [ "$(s0_unserved)" = 60 ]; }
wait_until 2 unserved_60 || fail "the standby's /metrics says $(s0_unserved) buckets without a primary, not 60"
proc_wait "$PLANT" 30 || fail "plant failed (status $?)"
sleep 0.5
proc_stop "$MON_PID" || fail "monitor exit status $?"
for p in "$P1" "$S0"; do proc_stop "$p" || fail "twin $p exit status $?"; done

NAMES="P0=$(twin_guid "$WORK/p0.err") P1=$(twin_guid "$WORK/p1.err") S0=$(twin_guid "$WORK/s0.err")"
NAMES="$NAMES P0b=$(twin_guid "$WORK/p0b.err")"
fail=0
echo "the standby's /metrics: $S0_INFO; $S0_UNSERVED buckets without a primary while shard 0's primary ran, 60 after"
[ "$S0_INFO" = 'tiltwin_twin_info{shard="0/2",role="standby"} 1' ] || { echo "FAIL: the standby's info line"; fail=1; }
[ "$S0_UNSERVED" = 0 ] || { echo "FAIL: the standby saw buckets without a primary while both primaries ran"; fail=1; }
for v in 1 3; do
  w=$(fleet_writers "$REC" $v $NAMES)
  echo "vehicle $v: $w"
  [ "$w" = P1 ] || { echo "FAIL: vehicle $v not served by shard 1 alone"; fail=1; }
  fleet_check_never_stale "$REC" $v || fail=1
done
for v in 2 4; do
  w=$(fleet_writers "$REC" $v $NAMES)
  echo "vehicle $v: $w"
  plain=$(fleet_plain "$w")
  [ "$plain" = "P0 S0 P0b S0 P0b S0" ] || { echo "FAIL: vehicle $v: writers '$plain', not P0 S0 P0b S0 P0b S0"; fail=1; }
  # the standby's takeovers after the SIGKILL and the SIGSTOP (not the SIGTERM's)
  fleet_check_takeovers $v "$w" S0 2 || fail=1
  fleet_check_stale_cleared "$REC" $v || fail=1
done
# the monitor's summary: 2 and 4 handed from twin to twin 5 times each
handed=$(sed -n 's/.* \([0-9]*\) handed to another twin.*/\1/p' "$WORK/mon.err")
echo "the monitor counted $handed handovers"
[ "$handed" = 10 ] || { echo "FAIL: the monitor counted '$handed' handovers, not 10"; fail=1; }
dups=$(fleet_doubled "$REC")
# A take-back can deliver one state's estimate from both twins (the
# standby's came first, the primary's wins by strength; docs/twin.md): at
# most one per vehicle of shard 0 per take-back (2).
echo "estimates delivered twice for one state: $dups"
[ "$dups" -le 4 ] || { echo "FAIL: $dups estimates delivered twice for one state, more than 4"; fail=1; }
# ... which the monitor ignores as a handover's repeats, rejecting no estimate
rej=$(sed -n 's/.*estimates: [0-9]* accepted, \([0-9]*\) rejected.*/\1/p' "$WORK/mon.err")
reps=$(sed -n 's/.*(\([0-9]*\) repeated at a handover).*/\1/p' "$WORK/mon.err")
echo "the monitor rejected $rej estimates and ignored $reps repeats at a handover"
[ "$rej" = 0 ] && [ -n "$reps" ] && [ "$reps" -le 4 ] ||
  { echo "FAIL: the monitor rejected '$rej' estimates (0 expected), ignored '$reps' repeats (0 to 4)"; fail=1; }
[ "$fail" = 0 ] || fail "see above"
echo "PASS"
