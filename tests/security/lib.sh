# lib.sh: shared helpers of the DDS Security tests: the programs (from the
# environment ctest sets, tests/security/CMakeLists.txt), a scratch dir, a
# fresh PKI made by scripts/pki.sh, simulated hosts (network namespaces on a
# bridge inside a namespace of its own, so nothing touches this host's
# network), processes started on a host the documented way, and a cleanup of
# every process (by pid, tests/lib/proc.sh) and every namespace on every exit
# path. Drivers source it; skip (77) only when not root.
set -u
. "$(dirname "$0")/../lib/proc.sh"
for v in SEC_DOMAIN SEC_SRC SEC_PLANT SEC_TWIN SEC_MON SEC_PROBE SEC_CMDR SEC_CHECK SEC_DUMP; do
  eval "[ -n \"\${$v:-}\" ]" || { echo "lib.sh: $v is not set (run through ctest)" >&2; exit 2; }
done
[ "$(id -u)" = 0 ] || { echo "SKIP: needs root for ip netns (running as uid $(id -u))"; exit 77; }
for p in ip openssl tcpdump; do
  command -v $p >/dev/null 2>&1 ||
    { echo "FAIL: '$p' is not installed (Debian packages iproute2, openssl, tcpdump; make deps)"; exit 1; }
done
SRC=$SEC_SRC
DOM=$SEC_DOMAIN
CFG=$SRC/config/dds/multihost.xml
TW_TMP=$(mktemp -d "${TMPDIR:-/tmp}/twsec.XXXXXX") || exit 2
# A discovery tag unique to this run: other build trees number their domains alike.
TILTWIN_DDS_TAG=twsec-$$
export TILTWIN_DDS_TAG
ID=$$
NET=10.79.$((ID % 250 + 1))
SWITCH=twS$ID
HOSTS="" # the namespaces made so far

sec_cleanup() {
  # SEC_KEEP=DIR keeps a copy of the scratch dir (outputs, captures) for a post-mortem.
  [ -n "${SEC_KEEP:-}" ] && cp -r "$TW_TMP" "$SEC_KEEP"
  proc_cleanup
  for h in $HOSTS; do ip netns del "$h" 2>/dev/null; done
  ip netns del "$SWITCH" 2>/dev/null
  rm -rf "$TW_TMP"
  return 0
}
trap 'sec_cleanup' EXIT
trap 'exit 1' INT TERM HUP

fail() {
  echo "FAIL: $*"
  for f in "$TW_TMP"/*.err "$TW_TMP"/*.out; do
    [ -s "$f" ] && { echo "--- $f (last 8 lines)"; tail -n 8 "$f"; }
  done
  exit 1
}

# net_up N: a switch namespace with bridge br0 and hosts 1..N, host k a
# namespace twH<k>$ID whose interface eth0 is $NET.k/24, its veth peer on br0.
# Links named inside the namespaces only, so parallel runs never clash.
net_up() {
  exec 3>&2 2>"$TW_TMP/setup.err"
  ip netns add "$SWITCH" && ip -n "$SWITCH" link add br0 type bridge && ip -n "$SWITCH" link set br0 up &&
    ip -n "$SWITCH" link set lo up || { exec 2>&3 3>&-; fail "cannot make the switch: $(cat "$TW_TMP/setup.err")"; }
  k=1
  while [ "$k" -le "$1" ]; do
    h=twH$k$ID
    HOSTS="$HOSTS $h"
    ip netns add "$h" && ip -n "$h" link add eth0 type veth peer name p$k netns "$SWITCH" &&
      ip -n "$SWITCH" link set p$k master br0 && ip -n "$SWITCH" link set p$k up &&
      ip -n "$h" addr add "$NET.$k/24" dev eth0 && ip -n "$h" link set eth0 up && ip -n "$h" link set lo up ||
      { exec 2>&3 3>&-; fail "cannot make host $k: $(cat "$TW_TMP/setup.err") (needs CAP_SYS_ADMIN, CAP_NET_ADMIN)"; }
    k=$((k + 1))
  done
  exec 2>&3 3>&-
}

# peers_of K N: the environment of host K among hosts 1..N (docs/multihost.md):
# its interface and the other hosts as TILTWIN_PEER_1.. (loopback for the rest).
peers_of() {
  _p="TILTWIN_IFACE=eth0"
  _i=1
  _j=1
  while [ "$_j" -le "$2" ]; do
    [ "$_j" != "$1" ] && { _p="$_p TILTWIN_PEER_$_i=$NET.$_j"; _i=$((_i + 1)); }
    _j=$((_j + 1))
  done
  echo "$_p"
}

NHOSTS=4
# on K CMD...: CMD on host K, configured the documented way (exec keeps the
# pid proc_start recorded that of the program itself).
on() {
  _k=$1
  shift
  # shellcheck disable=SC2046 # the peers' words are meant to split
  exec env $(peers_of "$_k" "$NHOSTS") ip netns exec "twH$_k$ID" "$@"
}

# start NAME K CMD...: CMD on host K in the background, output in $TW_TMP/NAME.out/.err; pid in PROC_LAST.
start() {
  _n=$1
  shift
  proc_start on "$@" >"$TW_TMP/$_n.out" 2>"$TW_TMP/$_n.err"
}

# run NAME K CMD...: as start, and waits (at most 30 s); returns CMD's status.
run() {
  start "$@"
  proc_wait "$PROC_LAST" 30
}

# pki: a fresh CA and the five roles in $PKI (scripts/pki.sh, the documented way).
PKI=$TW_TMP/pki
pki() {
  sh "$SRC/scripts/pki.sh" "$PKI" "$@" >>"$TW_TMP/pki.log" 2>&1 || fail "scripts/pki.sh $PKI $*: $(tail -n 3 "$TW_TMP/pki.log")"
}
