# uri_replaces.sh: CYCLONEDDS_URI, when set, replaces the built-in loopback
# default (nothing of the default is merged in), and --dds-config in turn wins
# over CYCLONEDDS_URI. Read from Cyclone's configuration trace. The
# replacement configuration stays on lo, so nothing leaves the host.
. "$(dirname "$0")/lib.sh"
cat >"$TW_TMP/env.xml" <<'XML'
<CycloneDDS><Domain Id="any">
  <General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>37</MaxAutoParticipantIndex></Discovery>
</Domain></CycloneDDS>
XML
one() { # one TRACE [ARGS]: a short-lived writer process with a trace
  t=$1
  shift
  "$PROBE" pub state --domain "$DOM" --count 1 --wait-match 0 --hold-ms 0 --dds-trace "$t" "$@" >/dev/null
}
fail=0
expect() { # expect TRACE PATTERN PRESENT(1/0) WHAT
  if grep -q "$2" "$1"; then got=1; else got=0; fi
  if [ "$got" = "$3" ]; then echo "ok: $4"; else echo "FAIL: $4"; fail=1; fi
}
CYCLONEDDS_URI="file://$TW_TMP/env.xml" one "$TW_TMP/env.log" || { echo "FAIL: process with CYCLONEDDS_URI"; exit 1; }
expect "$TW_TMP/env.log" "MaxAutoParticipantIndex/#text: 37 " 1 "CYCLONEDDS_URI's MaxAutoParticipantIndex 37 is used"
expect "$TW_TMP/env.log" "Peer\[@Address\]: 127.0.0.1" 0 "the default's Peer 127.0.0.1 is not merged in"
expect "$TW_TMP/env.log" "selected interfaces: lo (" 1 "interface lo (from CYCLONEDDS_URI)"

CYCLONEDDS_URI="file://$TW_TMP/env.xml" one "$TW_TMP/both.log" --dds-config "$SRC/config/dds/loopback.xml" ||
  { echo "FAIL: process with --dds-config"; exit 1; }
expect "$TW_TMP/both.log" "MaxAutoParticipantIndex/#text: 100 " 1 "--dds-config wins over CYCLONEDDS_URI"
expect "$TW_TMP/both.log" "Peer\[@Address\]: 127.0.0.1" 1 "--dds-config's Peer 127.0.0.1 is used"

unset CYCLONEDDS_URI
one "$TW_TMP/none.log" || { echo "FAIL: process without configuration"; exit 1; }
expect "$TW_TMP/none.log" "MaxAutoParticipantIndex/#text: 100 " 1 "without CYCLONEDDS_URI the default applies"
exit $fail
