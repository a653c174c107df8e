#!/bin/sh
# System test: the wire contract across versions. sys_v1 stands for a
# program built before the trajectory moved to traj_t, traj_angle and
# traj_rate (docs/topics.md): the TwinEstimate type of then
# (tests/system/v1), the QoS of the endpoint it meets.
# 1. Today's twin, a plant's vehicle, a reader of then: they match and 100
#    estimates arrive, of the plant's vehicle, with the twin's 3 s horizon,
#    none with points in the old trajectory member (today's twin sends them
#    in traj_*, which that reader does not know: docs/multihost.md says to
#    upgrade readers first).
# 2. A writer of then, today's monitor and tiltwin-topic record: the monitor
#    takes 100 estimates of vehicle 7 in the old form and refuses exactly
#    the 10 whose points' times go back (trajectory-order): it reads the old
#    member's points; the recording (their bytes as they came) exports all
#    100 with their points (a recording made before today plays and exports).
# 3. sys_v1's bad arguments: one line on stderr, exit 2.
# usage: test_versions.sh SYS_V1 TILTWIN_TOPIC
. "$(dirname "$0")/lib.sh"
V1=$1 TOPIC=$2
TAG=${DDS##*--dds-tag }
V1_URI="file://$SYS_SRC/config/dds/loopback.xml,<Discovery><Tag>$TAG</Tag></Discovery>"

for bad in "" "sub" "sub 0" "sub x" "pub 10" "pub 10 0" "sub 10 --domain 999" "sub 10 --what"; do
  # shellcheck disable=SC2086 # the case's words as separate arguments
  "$V1" $bad >"$WORK/bad.out" 2>"$WORK/bad.err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "sys_v1 $bad: exit $rc, not 2"
  [ "$(wc -l <"$WORK/bad.err")" -eq 1 ] || fail "sys_v1 $bad: not one line on stderr"
done

# 1. today's twin -> a reader of then
sys_start twin "$SYS_TWIN" $DDS
TWIN_PID=$PROC_LAST
sys_start v1sub env CYCLONEDDS_URI="$V1_URI" "$V1" sub 100 --domain "$SYS_DOMAIN"
SUB_PID=$PROC_LAST
sleep 0.5
run_plant idle "$SCEN/idle_flat.json"
proc_wait "$SUB_PID" 15 || fail "sys_v1 sub: exit status $?"
proc_stop "$TWIN_PID" || fail "twin exit status $?"
echo "reader of then: $(cat "$WORK/v1sub.out")"
vid=$(head -n 1 "$WORK/idle.plant.jsonl" | sed -n 's/.*"vehicle":\([0-9]*\).*/\1/p')
[ -n "$vid" ] || fail "no vehicle id in the plant's log"
grep -qx "read 100 estimates of vehicles $vid..$vid, 0 with trajectory points, horizons 3..3 s" "$WORK/v1sub.out" ||
  fail "the reader of then did not read 100 estimates of vehicle $vid, without points, with the 3 s horizon"

# 2. a writer of then -> today's monitor and recorder
sys_start rec "$TOPIC" record --out "$WORK/v1.db" TwinEstimate $DDS
TREC_PID=$PROC_LAST
sys_start mon "$SYS_MON" $DDS --json --no-view --log "$WORK/alerts.jsonl"
MON_PID=$PROC_LAST
wait_until 5 grep -q "alert ids continue" "$WORK/mon.err" || fail "monitor did not start"
CYCLONEDDS_URI=$V1_URI "$V1" pub 100 7 --domain "$SYS_DOMAIN" >"$WORK/v1pub.out" 2>"$WORK/v1pub.err" ||
  fail "sys_v1 pub: exit status $?"
proc_stop "$MON_PID" || fail "monitor exit status $?"
proc_stop "$TREC_PID" || fail "tiltwin-topic record exit status $?"
"$TOPIC" export "$WORK/v1.db" --jsonl >"$WORK/v1.jsonl" 2>"$WORK/export.err" || fail "tiltwin-topic export: exit status $?"
n=$(grep -c '"trajectory": \[{"t": ' "$WORK/v1.jsonl")
echo "recording of then: $n of the $(wc -l <"$WORK/v1.jsonl") messages exported are estimates with their points in trajectory"
[ "$n" -eq 100 ] || fail "tiltwin-topic exported $n, not 100, of the estimates of then with their points"
echo "writer of then: $(cat "$WORK/v1pub.out")"
grep -qx "wrote 100 estimates, 10 with times going back" "$WORK/v1pub.out" || fail "sys_v1 pub did not write them"
echo "monitor: $(grep '^  estimates: ' "$WORK/mon.err" | tail -n 1)"
accepted=$(grep '^  estimates: ' "$WORK/mon.err" | tail -n 1 | sed -n 's/^  estimates: \([0-9]*\) accepted.*/\1/p')
[ "${accepted:-0}" -eq 90 ] || fail "the monitor accepted ${accepted:-no} of the 90 good estimates of then"
get_mon_est_rejected order "$WORK/mon.err" trajectory-order
[ "$order" -eq 10 ] || fail "the monitor refused $order, not 10, as trajectory-order"
get_mon_estimates_rejected rejected "$WORK/mon.err"
[ "$rejected" -eq 10 ] || fail "the monitor rejected $rejected estimates, not the 10 with times going back"
echo "PASS"
