# fields_idl.sh: the wire tests compare every member of every type: the
# members tw_probe fills and compares (tw_probe fields: one line per type,
# its name and members in order) are exactly the members of idl/tiltwin.idl,
# type by type, in the IDL's order, and every struct of the IDL is there.
. "$(dirname "$0")/lib.sh"
IDL=$SRC/idl/tiltwin.idl
# One line per struct of the IDL: its name and its members' names in order
# (comments, annotations, types and array bounds dropped).
awk '
  { sub(/\/\/.*/, "") }
  name == "" && /^[[:space:]]*struct[[:space:]]/ { name = $2; sub(/\{.*/, "", name); line = name; next }
  name != "" && /^[[:space:]]*\};/ { print line; name = ""; next }
  name != "" && /;/ { sub(/;.*/, ""); sub(/\[.*/, ""); sub(/[[:space:]]+$/, ""); n = split($0, w, /[[:space:]]+/); line = line " " w[n] }
' "$IDL" | sort >"$TW_TMP/idl.txt"
"$PROBE" fields | sort >"$TW_TMP/probe.txt" || { echo "FAIL: tw_probe fields"; exit 1; }
echo "$(wc -l <"$TW_TMP/idl.txt") structs in $IDL, $(awk '{ n += NF - 1 } END { print n }' "$TW_TMP/idl.txt") members"
[ "$(wc -l <"$TW_TMP/idl.txt")" -ge 6 ] || { echo "FAIL: fewer than the six structs of the contract read from $IDL"; exit 1; }
if ! diff "$TW_TMP/idl.txt" "$TW_TMP/probe.txt"; then
  echo "FAIL: tw_probe's field tables and $IDL differ (< IDL, > tw_probe)"
  exit 1
fi
echo "ok: tw_probe fills and compares every member of every type, in the IDL's order"
