# loopback_only.sh: with no configuration at all (no CYCLONEDDS_URI, no
# --dds-config), a writer and a reader in separate processes confine DDS to
# loopback. Read from Cyclone's own trace (--dds-trace only adds a Tracing
# fragment): the only selected interface is lo, our own address is 127.0.0.1,
# multicast is off, and every locator used in discovery and data is
# 127.0.0.1 (our own and the peer's).
. "$(dirname "$0")/lib.sh"
unset CYCLONEDDS_URI TILTWIN_DDS_TRACE
proc_start "$PROBE" sub state --domain "$DOM" --seed 51 --count 10 --timeout-ms 20000 --dds-trace "$TW_TMP/sub.log"
sub=$PROC_LAST
proc_start "$PROBE" pub state --domain "$DOM" --seed 51 --count 0 --dds-trace "$TW_TMP/pub.log"
pub=$PROC_LAST
proc_wait "$sub" 30 || { echo "FAIL: no exchange on the default configuration"; exit 1; }
proc_stop "$pub" || { echo "FAIL: publisher failed"; exit 1; }

fail=0
check() { # check LOG DESCRIPTION: fails when the last command failed
  if [ "$3" -ne 0 ]; then echo "FAIL ($1): $2"; fail=1; else echo "ok ($1): $2"; fi
}
for who in sub pub; do
  log="$TW_TMP/$who.log"
  sel=$(grep -h "selected interfaces:" "$log" | sed 's/.*selected interfaces: //')
  echo "$who: selected interfaces: $sel"
  echo "$sel" | grep -Eq '^lo \([^)]*\)$'
  check "$who" "the only selected interface is lo" $?
  grep -q "ownip: udp/127.0.0.1\$" "$log"
  check "$who" "own address 127.0.0.1" $?
  grep -q "General/AllowMulticast/#text: false" "$log"
  check "$who" "multicast off" $?
  locs=$(grep -v ': config: ' "$log" | grep -v ' interfaces: ' | grep -o 'udp/[0-9.]*:[0-9]*' | sed 's/:[0-9]*$//' | sort -u)
  echo "$who: locators used: $(echo $locs)"
  [ "$locs" = "udp/127.0.0.1" ]
  check "$who" "every locator with a port is 127.0.0.1" $?
  peer=$(grep -h "SPDP ST0 .* NEW " "$log" | grep -o '(data .* meta [^)]*)' | head -1)
  echo "$who: discovered peer at $peer"
  echo "$peer" | grep -Eq '^\(data udp/127\.0\.0\.1:[0-9]+@1 meta udp/127\.0\.0\.1:[0-9]+@1\)$'
  check "$who" "the other process was discovered, at 127.0.0.1 only" $?
done
exit $fail
