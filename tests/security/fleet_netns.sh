# fleet_netns.sh: plant, twin and monitor on three simulated hosts (network
# namespaces on a bridge), each secured with its role's identity from
# scripts/pki.sh and started the documented way (docs/multihost.md,
# docs/security.md: config/dds/multihost.xml, TILTWIN_IFACE and
# TILTWIN_PEER_*, --security DIR/ROLE). The slope tip-over's TIP_IMMINENT
# must reach the monitor in time (lead 0.2..2 s, as tests/system/test_tipover.sh);
# every topic's fields cross hosts intact, each written by its role and read
# by a viewer on a fourth host; a capture on the bridge during the secured
# run holds none of the strings a plain run of the same topics shows.
. "$(dirname "$0")/lib.sh"

net_up 4
pki
SCEN=$SRC/config/scenarios/slope_tipover.json
SECURE="--domain $DOM --dds-config $CFG"

# capture NAME: tcpdump on the bridge into $TW_TMP/NAME.pcap; pid in CAP_PID.
capture() {
  proc_start ip netns exec "$SWITCH" tcpdump -i br0 -U -w "$TW_TMP/$1.pcap" udp >"$TW_TMP/$1.tcpdump.out" 2>&1
  CAP_PID=$PROC_LAST
  wait_until 5 grep -q "listening on" "$TW_TMP/$1.tcpdump.out" || fail "tcpdump did not start"
}

# fleet NAME (secure or plain): monitor on host 3, twin on host 2, then the
# plant on host 1 runs slope_tipover in real time, all captured on the
# bridge into NAME.pcap; the TIP_IMMINENT must reach the monitor in time.
fleet() {
  fl=$1
  capture "$fl"
  _sec() { [ "$fl" = secure ] && echo "--security $PKI/$1"; }
  start "$fl.mon" 3 "$SEC_MON" $SECURE $(_sec monitor) --json --no-view --log "$TW_TMP/$fl.alerts.jsonl"
  _mon=$PROC_LAST
  start "$fl.twin" 2 "$SEC_TWIN" $SECURE $(_sec twin)
  _twin=$PROC_LAST
  # An operator's alert console on host 4: alerts cross the wire.
  start "$fl.console" 4 "$SEC_DUMP" $SECURE $(_sec viewer) --duration 8
  _console=$PROC_LAST
  wait_until 10 grep -q "alert ids continue" "$TW_TMP/$fl.mon.err" || fail "the $fl monitor did not start"
  sleep 1
  _t0=$(date +%s%N)
  run "$fl.plant" 1 "$SEC_PLANT" run "$SCEN" $SECURE $(_sec plant) --realtime --log "$TW_TMP/$fl.plant.jsonl" ||
    fail "the $fl plant failed (status $?)"
  _ms=$((($(date +%s%N) - _t0) / 1000000))
  sleep 0.5
  proc_stop "$_mon" || fail "the $fl monitor's exit status $?"
  proc_stop "$_twin" || fail "the $fl twin's exit status $?"
  proc_wait "$_console" 12 || fail "the $fl alert console on host 4 failed (status $?)"
  proc_stop "$CAP_PID"
  grep -q '"kind":"TIP_IMMINENT","severity":"CRITICAL","state":"RAISED"' "$TW_TMP/$fl.console.out" ||
    fail "$fl: the TIP_IMMINENT did not reach the alert console on host 4"
  echo "$fl fleet run: the plant ran $_ms ms (start, discovery, 2.8 s in real time)"
  grep -q "1 tipped over" "$TW_TMP/$fl.plant.err" || fail "the $fl plant did not tip over"
  "$SEC_CHECK" lead "$TW_TMP/$fl.plant.jsonl" "$TW_TMP/$fl.mon.out" 1 0.2 2.0 ||
    fail "$fl: no TIP_IMMINENT at the monitor's host with a lead time of 0.2..2 s"
}

fleet secure
reason=$(grep '"TIP_IMMINENT"' "$TW_TMP/secure.mon.out" | head -n 1 | sed -n 's/.*"reason":"\([^"]*\)".*/\1/p')
[ -n "$reason" ] || fail "no TIP_IMMINENT reason text in the monitor's output"
echo "ok: secured, TIP_IMMINENT reached the monitor: \"$reason\""

# Every topic, written by its role on its host, read intact by a viewer on host 4.
i=0
for tr in state:plant:1 truth:plant:1 command:commander:3 estimate:twin:2 alert:monitor:3; do
  t=${tr%%:*} rest=${tr#*:}
  role=${rest%%:*} host=${rest#*:}
  start "sub_$t" 4 "$SEC_PROBE" sub "$t" $SECURE --security "$PKI/viewer" --seed 81 --count 40 --timeout-ms 20000
  eval "sub_$t=\$PROC_LAST"
  start "pub_$t" "$host" "$SEC_PROBE" pub "$t" $SECURE --security "$PKI/$role" --seed 81 --count 0 --period-ms 10 \
    --wait-match 20000
  eval "pub_$t=\$PROC_LAST"
done
for t in state truth command estimate alert; do
  eval "s=\$sub_$t p=\$pub_$t"
  proc_wait "$s" 25 || fail "$t did not reach the viewer on host 4 intact: $(cat "$TW_TMP/sub_$t.out")"
  proc_stop "$p" || fail "the $t writer failed (status $?)"
done
echo "ok: secured, every topic crossed hosts intact"

# The same run in the clear: the capture shows what an eavesdropper would read.
fleet plain
# Strings of the data and of discovery: the alert's reason (without its
# numbers), the type names. Topic names are no such string: they travel in
# the permissions documents, which the authentication handshake sends in the
# clear by design (DDS Security 1.1, 9.3.2.3; docs/security.md); nor is the
# discovery tag, in the participant announcements (SPDP), never encrypted.
known="twin predicts tip-over|tiltwin::Alert|tiltwin::ChassisState|tiltwin::TwinEstimate|tiltwin::PlantTruth"
echo "$known" | tr '|' '\n' >"$TW_TMP/known.txt"
while read -r pat; do
  grep -a -q -F "$pat" "$TW_TMP/plain.pcap" || fail "the plain capture lacks '$pat': the comparison proves nothing"
  ! grep -a -q -F "$pat" "$TW_TMP/secure.pcap" || fail "the secured capture shows '$pat' in the clear"
done <"$TW_TMP/known.txt"
n_secure=$(tcpdump -r "$TW_TMP/secure.pcap" 2>/dev/null | wc -l)
[ "$n_secure" -gt 1000 ] || fail "the secured capture holds only $n_secure packets"
echo "ok: the plain run shows '$(tr '\n' ',' <"$TW_TMP/known.txt")' on the wire; none of it is in the $n_secure secured packets"
echo PASS
