# config_same.sh: config/dds/loopback.xml (the documented copy) and
# tw_dds_default_xml() (the built-in default, idl/tw_dds.c) say the same.
# Both are parsed by Cyclone itself, which dumps every effective setting and
# whether a source set it ({N}) or it is Cyclone's default ({}); the dumps
# must be identical line for line (source numbers normalised to {set}, the
# random EntityAutoNaming seed left out), and the settings that confine DDS to
# loopback must have been set explicitly in both.
. "$(dirname "$0")/lib.sh"
unset CYCLONEDDS_URI
dump() { # dump TRACE OUT [ARGS]: the effective configuration, without time stamps
  t=$1
  o=$2
  shift 2
  "$PROBE" pub state --domain "$DOM" --count 1 --wait-match 0 --hold-ms 0 --dds-trace "$t" "$@" >/dev/null || return 1
  grep ': config: Domain/' "$t" | grep -v -e '/Tracing/' -e 'EntityAutoNaming\[@seed\]' |
    sed -e 's/^.*: config: //' -e 's/ {[0-9][0-9,]*}$/ {set}/' >"$o"
}
dump "$TW_TMP/d.log" "$TW_TMP/default.txt" || { echo "FAIL: process with the built-in default"; exit 1; }
dump "$TW_TMP/f.log" "$TW_TMP/file.txt" --dds-config "$SRC/config/dds/loopback.xml" ||
  { echo "FAIL: process with config/dds/loopback.xml"; exit 1; }
fail=0
echo "$(wc -l <"$TW_TMP/default.txt") settings compared"
if ! diff "$TW_TMP/default.txt" "$TW_TMP/file.txt"; then
  echo "FAIL: config/dds/loopback.xml and tw_dds_default_xml() differ (< default, > file)"
  fail=1
fi
for s in 'General/Interfaces/NetworkInterface\[@name\]: lo {set}' 'General/AllowMulticast/#text: false {set}' \
  'Discovery/ParticipantIndex/#text: auto {set}' 'Discovery/MaxAutoParticipantIndex/#text: 100 {set}' \
  'Discovery/Peers/Peer\[@Address\]: 127.0.0.1 {set}'; do
  for f in default file; do
    grep -q "$s" "$TW_TMP/$f.txt" || { echo "FAIL: $f does not set $s"; fail=1; }
  done
done
[ "$fail" = 0 ] && echo "ok: identical, loopback settings set explicitly in both"
exit $fail
