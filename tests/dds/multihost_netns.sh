# multihost_netns.sh: two "machines" simulated by two network namespaces joined
# by a veth pair, one process per topic on each side, configured the
# documented multi-host way (config/dds/multihost.xml with TILTWIN_IFACE and
# TILTWIN_PEER_1 in the environment, docs/multihost.md). Every topic goes from
# host B to host A; the namespaces share no loopback, so it can only cross the
# veth link. Everything made is removed on every exit path. Skips (77) only
# when not root; as root, a missing `ip` or a namespace or link it cannot make
# (no CAP_SYS_ADMIN / CAP_NET_ADMIN, as in a container started without them)
# fails, saying what is missing.
. "$(dirname "$0")/lib.sh"
[ "$(id -u)" = 0 ] || { echo "SKIP: needs root for ip netns (running as uid $(id -u))"; exit 77; }
CAPS="root, but this test needs CAP_SYS_ADMIN and CAP_NET_ADMIN to make namespaces and veth links (a container: --cap-add SYS_ADMIN --cap-add NET_ADMIN, or --privileged)"
command -v ip >/dev/null 2>&1 || { echo "FAIL: running as root, but 'ip' is not installed (Debian package iproute2)"; exit 1; }
ip netns list >/dev/null 2>"$TW_TMP/ip.err" || { echo "FAIL: 'ip netns list' failed: $(cat "$TW_TMP/ip.err"); $CAPS"; exit 1; }

id=$$
NSA=twA$id
NSB=twB$id
VA=twva$id
VB=twvb$id
NET=10.77.$((id % 250 + 1))
ADDR_A=$NET.1
ADDR_B=$NET.2
netns_cleanup() {
  ip netns del "$NSA" 2>/dev/null
  ip netns del "$NSB" 2>/dev/null
  ip link del "$VA" 2>/dev/null
  return 0
}
TW_EXTRA_CLEANUP=netns_cleanup

setup() { # its errors into $TW_TMP/setup.err
  exec 3>&2 2>"$TW_TMP/setup.err"
  ip netns add "$NSA" && ip netns add "$NSB" &&
    ip link add "$VA" type veth peer name "$VB" &&
    ip link set "$VA" netns "$NSA" && ip link set "$VB" netns "$NSB" &&
    ip -n "$NSA" link set lo up && ip -n "$NSB" link set lo up &&
    ip -n "$NSA" addr add "$ADDR_A/24" dev "$VA" && ip -n "$NSB" addr add "$ADDR_B/24" dev "$VB" &&
    ip -n "$NSA" link set "$VA" up && ip -n "$NSB" link set "$VB" up
  _rc=$?
  exec 2>&3 3>&-
  return $_rc
}
setup || { echo "FAIL: cannot set up the namespaces: $(tr '\n' ' ' <"$TW_TMP/setup.err"); $CAPS"; exit 1; }
echo "host A: $NSA $VA $ADDR_A; host B: $NSB $VB $ADDR_B"

CFG=$SRC/config/dds/multihost.xml
on() { # on NS IFACE PEER CMD...: CMD on that host, configured the documented way.
  # exec (here, in env and in ip netns exec) keeps the pid proc_start recorded the probe's own.
  ns=$1 ifc=$2 peer=$3
  shift 3
  exec env TILTWIN_IFACE="$ifc" TILTWIN_PEER_1="$peer" ip netns exec "$ns" "$@"
}
for t in $TW_TOPICS; do
  proc_start on "$NSA" "$VA" "$ADDR_B" "$PROBE" sub "$t" --domain "$DOM" --seed 61 --count 70 --timeout-ms 30000 \
    --dds-config "$CFG" --dds-trace "$TW_TMP/a_$t.log"
  eval "sub_$t=\$PROC_LAST"
  proc_start on "$NSB" "$VB" "$ADDR_A" "$PROBE" pub "$t" --domain "$DOM" --seed 61 --count 0 --period-ms 5 \
    --wait-match 30000 --dds-config "$CFG" --dds-trace "$TW_TMP/b_$t.log"
  eval "pub_$t=\$PROC_LAST"
done
# Two processes on the same host find each other through the TILTWIN_PEER_2
# default (127.0.0.1); their own discovery tag keeps them apart from the rest.
proc_start on "$NSA" "$VA" "$ADDR_B" "$PROBE" sub state --domain "$DOM" --dds-tag local --seed 62 --count 20 \
  --timeout-ms 30000 --dds-config "$CFG"
sub_local=$PROC_LAST
proc_start on "$NSA" "$VA" "$ADDR_B" "$PROBE" pub state --domain "$DOM" --dds-tag local --seed 62 --count 0 \
  --wait-match 30000 --dds-config "$CFG"
pub_local=$PROC_LAST
fail=0
for t in $TW_TOPICS local; do
  eval "s=\$sub_$t p=\$pub_$t"
  proc_wait "$s" 40 || { echo "FAIL: $t did not cross from host B to host A intact"; fail=1; }
  proc_stop "$p" || { echo "FAIL: $t publisher on host B failed"; fail=1; }
done
# The trace shows each side chose the veth, not lo, and found the other host.
for t in $TW_TOPICS; do
  grep -q "selected interfaces: $VA (" "$TW_TMP/a_$t.log" || { echo "FAIL: host A ($t) did not select $VA"; fail=1; }
  grep -q "selected interfaces: $VB (" "$TW_TMP/b_$t.log" || { echo "FAIL: host B ($t) did not select $VB"; fail=1; }
  grep -q "SPDP ST0 .* NEW .*(data udp/$ADDR_B:" "$TW_TMP/a_$t.log" ||
    { echo "FAIL: host A ($t) did not discover a participant at $ADDR_B"; fail=1; }
done
# Without TILTWIN_IFACE the file makes the process refuse to start (status 2).
TILTWIN_PEER_1=$ADDR_B ip netns exec "$NSA" "$PROBE" pub state --domain "$DOM" --count 1 --wait-match 0 \
  --hold-ms 0 --dds-config "$CFG" >/dev/null 2>"$TW_TMP/noiface.err"
rc=$?
if [ "$rc" = 2 ] && grep -q "TILTWIN_IFACE" "$TW_TMP/noiface.err"; then
  echo "ok: without TILTWIN_IFACE the process refuses to start: $(grep -o 'TILTWIN_IFACE: [^)]*)' "$TW_TMP/noiface.err")"
else
  echo "FAIL: without TILTWIN_IFACE: status $rc"
  fail=1
fi
[ "$fail" = 0 ] && echo "ok: every topic crossed $VB -> $VA intact; both sides on the veth"
exit $fail
