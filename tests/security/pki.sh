# pki.sh (test): scripts/pki.sh makes what docs/security.md says, refuses bad
# arguments with one line and status 2, revokes and rotates; a program given a
# --security folder that lacks a file refuses to start, naming the file. No
# root and no DDS traffic needed (the netns tests run the credentials).
set -u
SRC=$SEC_SRC
PKI_SH=$SRC/scripts/pki.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/twpki.XXXXXX") || exit 2
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
D=$T/pki
sh "$PKI_SH" "$D" >"$T/out" 2>&1 || fail "pki.sh $D: $(cat "$T/out")"
CA=$D/ca/ca.pem
for r in plant twin monitor commander viewer; do
  for f in identity_ca.pem identity.pem identity.key permissions_ca.pem governance.p7s permissions.p7s crl.pem; do
    [ -s "$D/$r/$f" ] || fail "$D/$r/$f is missing"
  done
  [ "$(stat -c %a "$D/$r/identity.key")" = 600 ] || fail "$r's key is not private (mode $(stat -c %a "$D/$r/identity.key"))"
  openssl verify -CAfile "$CA" "$D/$r/identity.pem" >/dev/null 2>&1 || fail "$r's certificate does not verify against the CA"
  for doc in governance permissions; do
    openssl smime -verify -in "$D/$r/$doc.p7s" -CAfile "$CA" -out "$T/$r.$doc.xml" >/dev/null 2>&1 ||
      fail "$r's $doc.p7s is not signed by the CA"
  done
  grep -q "<subject_name>CN=$r,O=tiltwin</subject_name>" "$T/$r.permissions.xml" || fail "$r's permissions name another subject"
done
[ "$(stat -c %a "$D/ca")" = 700 ] || fail "the CA folder is readable by others"
for k in discovery liveliness rtps; do
  grep -q "<${k}_protection_kind>ENCRYPT<" "$T/plant.governance.xml" || fail "governance: $k is not encrypted"
done
grep -q "<allow_unauthenticated_participants>false<" "$T/plant.governance.xml" || fail "governance admits unauthenticated participants"
# Who may publish what (issue 16): the topics in each role's publish block.
pubs() { sed -n '/<publish>/,/<\/publish>/s/.*<topic>\(.*\)<\/topic>.*/\1/p' "$T/$1.permissions.xml" | tr '\n' ' '; }
[ "$(pubs plant)" = "tiltwin/ChassisState tiltwin/PlantTruth " ] || fail "plant publishes '$(pubs plant)'"
[ "$(pubs twin)" = "tiltwin/TwinEstimate " ] || fail "twin publishes '$(pubs twin)'"
[ "$(pubs monitor)" = "tiltwin/Alert " ] || fail "monitor publishes '$(pubs monitor)'"
[ "$(pubs commander)" = "tiltwin/ActuatorCommand " ] || fail "commander publishes '$(pubs commander)'"
[ -z "$(pubs viewer)" ] || fail "viewer publishes '$(pubs viewer)'"
echo "ok: CA, governance (all encrypted), five identities, each role's grants"

# Bad arguments: one line, status 2.
bad() { # TEXT ARGS...
  _t=$1
  shift
  sh "$PKI_SH" "$@" >"$T/bad.out" 2>"$T/bad.err"
  _rc=$?
  [ "$_rc" = 2 ] && [ "$(wc -l <"$T/bad.err")" -ge 1 ] && grep -q -F "$_t" "$T/bad.err" ||
    fail "pki.sh $*: status $_rc, stderr '$(cat "$T/bad.err")', wanted '$_t'"
}
bad "exists already" "$D"
bad "unknown role 'driver'" "$D" issue x driver
bad "exists already" "$D" issue plant plant
bad "run 'pki.sh $T/none' first" "$T/none" issue x plant
bad "no identity" "$D" revoke nobody
bad "letters, digits" "$D" issue "a/b" plant
echo "ok: bad arguments refused with status 2"

# A second vehicle, a revocation, a rotation.
sh "$PKI_SH" "$D" issue plant2 plant >/dev/null 2>&1 || fail "cannot issue plant2"
openssl verify -CAfile "$CA" "$D/plant2/identity.pem" >/dev/null 2>&1 || fail "plant2 does not verify"
serial=$(openssl x509 -in "$D/plant2/identity.pem" -noout -serial | cut -d= -f2)
sh "$PKI_SH" "$D" revoke plant2 >/dev/null 2>&1 || fail "cannot revoke plant2"
for r in plant twin viewer plant2; do
  openssl crl -in "$D/$r/crl.pem" -noout -text | grep -q "Serial Number: $serial" || fail "$r's CRL lacks plant2 ($serial)"
done
openssl verify -crl_check -CRLfile "$D/twin/crl.pem" -CAfile "$CA" "$D/plant2/identity.pem" >/dev/null 2>&1 &&
  fail "plant2 still verifies against the CRL"
old=$(openssl x509 -in "$D/monitor/identity.pem" -noout -serial | cut -d= -f2)
sh "$PKI_SH" "$D" rotate monitor >/dev/null 2>&1 || fail "cannot rotate monitor"
new=$(openssl x509 -in "$D/monitor/identity.pem" -noout -serial | cut -d= -f2)
[ "$old" != "$new" ] || fail "rotate kept serial $old"
openssl verify -crl_check -CRLfile "$D/plant/crl.pem" -CAfile "$CA" "$D/monitor/identity.pem" >/dev/null 2>&1 ||
  fail "the rotated monitor certificate does not verify"
openssl crl -in "$D/plant/crl.pem" -noout -text | grep -q "Serial Number: $old" || fail "the old monitor certificate is not revoked"
echo "ok: issue plant2, revoke it (CRL in every folder), rotate monitor ($old -> $new, old revoked)"

# A program with an incomplete --security folder: status 2, the file named.
rm "$D/viewer/permissions.p7s"
"$SEC_PROBE" sub alert --security "$D/viewer" --count 1 >"$T/p.out" 2>"$T/p.err"
rc=$?
[ "$rc" = 2 ] && grep -q "cannot read '$D/viewer/permissions.p7s'" "$T/p.err" ||
  fail "tw_probe with an incomplete --security folder: status $rc, '$(cat "$T/p.err")'"
TILTWIN_SECURITY=$D/viewer "$SEC_PROBE" sub alert --count 1 >"$T/p.out" 2>"$T/p.err"
rc=$?
[ "$rc" = 2 ] && grep -q "cannot read '$D/viewer/permissions.p7s'" "$T/p.err" ||
  fail "tw_probe with TILTWIN_SECURITY incomplete: status $rc, '$(cat "$T/p.err")'"
echo "ok: an incomplete identity folder is refused: $(cat "$T/p.err")"
echo PASS
