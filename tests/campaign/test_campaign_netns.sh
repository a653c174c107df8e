#!/bin/sh
# test_campaign_netns.sh: tiltwin-campaign --mode dds on simulated hosts
# (network namespaces on one bridge; needs root, skips 77 otherwise): two
# plant hosts (vehicles 1-2 and 3-4), a twin host, a monitor host; a 100 %
# loss partition of plant host 1 from t = 4 s for 3 s (nftables inside its
# namespace; the campaign's clock starts with the plant's, at its READY=1).
# The partition is in force once its nft table is committed (4.0 .. 4.5 s:
# ip netns exec and nft take 30-210 ms here, more under load) and healed once
# it is deleted (7.0 .. 7.5 s). It raises STALE_PLANT for vehicles 1 and 2
# only, from their last state before the partition (raise_t 100 ms before to
# 15 ms after it is in force: the plant computes a sample up to a step early;
# the commit's moment is known once the command has exited and the
# campaign's 5 ms poll has seen it, measured 4-28 ms late), and STALE_TWIN
# for the same two (the twin gets no states for them either), all cleared
# by the first state after it heals (0 .. 0.3 s after, measured 0.01);
# vehicles 3 and 4 raise nothing from
# the partition on; no
# alert is lost or doubled (the alert log and a late-joining Alert reader
# hold the same events). Then Ctrl-C twice in a run: no namespace and no
# process of the campaign's is left.
# usage: test_campaign_netns.sh TILTWIN-CAMPAIGN SOURCE_DIR   (TILTWIN_DOMAIN: the test's domain)
set -uf
prog=$1 src=$2
[ "$(id -u)" = 0 ] || { echo "SKIP: needs root for ip netns (running as uid $(id -u))"; exit 77; }
for c in ip nft; do
  command -v $c >/dev/null 2>&1 || { echo "FAIL: running as root, but '$c' is not installed (iproute2, nftables)"; exit 1; }
done
. "$src/tests/lib/proc.sh"
tmp=$(mktemp -d)
CAMPAIGNS=""
# namespaces of a campaign are named twc<its pid>r<run>...: what a killed one left goes too
netns_cleanup() {
  proc_cleanup
  for p in $CAMPAIGNS; do
    for ns in $(ip netns list | sed -n "s/^\(twc${p}r[^ ]*\).*/\1/p"); do ip netns del "$ns"; done
  done
  rm -rf "$tmp"
}
trap 'netns_cleanup' EXIT
. "$src/tests/campaign/lib.sh"

cat >"$tmp/part.json" <<EOS
{"name": "partition", "duration": [10, "s"], "scenarios": [{"file": "$src/config/scenarios/idle_flat.json"}],
 "faults": [{"kind": "none"}],
 "hosts": [{"name": "plant1", "role": "plant", "vehicles": 2}, {"name": "plant2", "role": "plant", "vehicles": 2},
           {"name": "twin", "role": "twin"}, {"name": "monitor", "role": "monitor"}],
 "network": [{"host": "plant1", "loss_percent": 100, "at": [4, "s"], "duration": [3, "s"]}]}
EOS
proc_start "$prog" "$tmp/part.json" --out "$tmp/part" --mode dds --no-plots 2>"$tmp/part.err"
pid=$PROC_LAST
CAMPAIGNS="$CAMPAIGNS $pid"
proc_wait "$pid" 40 || fail "partition: status $?: $(tail -c 300 "$tmp/part.err")"
csv=$tmp/part/runs.csv
is "status" "$(get "$csv" 0 status)" ok
is "disturbance" "$(get "$csv" 0 disturbance)" "partition plant1"
is "vehicles" "$(get "$csv" 0 vehicles)" 4
is "STALE_PLANT raised for" "$(get "$csv" 0 stale_plant_vehicles)" "1|2"
is "STALE_TWIN raised for" "$(get "$csv" 0 stale_twin_vehicles)" "1|2"
is "stray vehicles" "$(get "$csv" 0 dist_stray)" ""
is "detected" "$(get "$csv" 0 dist_detected)" 1
is "cleared" "$(get "$csv" 0 dist_cleared)" 1
on=$(get "$csv" 0 dist_start_s) off=$(get "$csv" 0 dist_end_s)
check "partition in force at (s)" "$on" 4.0 4.5
check "partition healed at (s)" "$off" 7.0 7.5
check "STALE_PLANT raise_t - in force (s)" "$(echo "$(get "$csv" 0 stale_plant_raise_s) - $on" | bc)" -0.1 0.015
# A clear's time is its state's data time, and "healed" is read once nft and
# ip netns exec have exited and been reaped, which on a loaded machine is
# some ms after the commit took effect; the first state through may also
# have been stamped up to a 10 ms period before it went out (seen: -1.8 ms
# under ASan, -11.8 ms in a CI run). A state let through the partition
# before its last 40 ms would show here.
check "STALE_PLANT cleared - healed (s)" "$(echo "$(get "$csv" 0 stale_plant_clear_s) - $off" | bc)" -0.04 0.3
check "STALE_TWIN cleared - healed (s)" "$(echo "$(get "$csv" 0 stale_twin_clear_s) - $off" | bc)" -0.04 0.3
is "STALE alerts never cleared" "$(get "$csv" 0 stale_plant_open) $(get "$csv" 0 stale_twin_open)" "0 0"
# The alerts before the partition are not this test's: on a loaded 2-core
# machine a plant's states can pause past stale_plant (0.1 s) now and then,
# and the monitor says so (counted in false_STALE_PLANT, shown here).
echo "info: STALE_PLANT before the partition: $(get "$csv" 0 false_STALE_PLANT)"
logged=$(get "$csv" 0 alerts_logged)
check "alert events: at least 2 per STALE kind and vehicle 1, 2" "$logged" 8 1000
is "... the late reader's" "$(get "$csv" 0 alerts_late)" "$logged"
is "lost" "$(get "$csv" 0 alerts_lost)" 0
is "extra" "$(get "$csv" 0 alerts_extra)" 0
is "doubled" "$(get "$csv" 0 alerts_doubled)" 0
is "namespaces left after the run" "$(ip netns list | grep -c "^twc${pid}r")" 0

# ---------------------------------------------------------------- Ctrl-C twice mid-run
sed 's/"name": "partition"/"name": "partition", "repeat": 2/' "$tmp/part.json" >"$tmp/stop.json"
proc_start "$prog" "$tmp/stop.json" --out "$tmp/stop" --mode dds --no-plots 2>"$tmp/stop.err"
pid=$PROC_LAST
CAMPAIGNS="$CAMPAIGNS $pid"
wait_until 15 grep -q "alert ids continue" "$tmp/stop/worlds/run-000000/monitor.err" 2>/dev/null ||
  fail "Ctrl-C: the run's monitor did not start"
is "namespaces while it runs" "$(ip netns list | grep -c "^twc${pid}r")" 5
kill -INT "$pid"
sleep 0.3
kill -INT "$pid"
proc_wait "$pid" 20
is "Ctrl-C twice: exit status" "$?" 130
sleep 0.2 # the children die with their worker (PR_SET_PDEATHSIG)
is "Ctrl-C twice: namespaces left" "$(ip netns list | grep -c "^twc${pid}r")" 0
is "Ctrl-C twice: processes of the run left" "$(grep -las "$tmp/stop/world[s]" /proc/[0-9]*/cmdline)" ""
finish
