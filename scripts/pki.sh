#!/bin/sh
# pki.sh: the DDS Security credentials of a tiltwin installation (docs/security.md).
#
#   scripts/pki.sh DIR                     a new CA, the governance document and one
#                                          identity per role: DIR/plant, DIR/twin,
#                                          DIR/monitor, DIR/commander, DIR/viewer
#   scripts/pki.sh DIR issue NAME ROLE [--days N | --not-before T --not-after T]
#                                          one more identity DIR/NAME with ROLE's
#                                          permissions (a second vehicle, a spare host);
#                                          T as openssl takes it: YYYYMMDDHHMMSSZ
#   scripts/pki.sh DIR revoke NAME         revokes NAME's certificate; the new CRL goes
#                                          into every identity folder (redeploy them)
#   scripts/pki.sh DIR rotate NAME         a new key and certificate for NAME (same role),
#                                          the old certificate revoked
#
# One CA (DIR/ca, its key never leaves that folder) is both the identity CA
# and the permissions CA. Each identity folder holds what a process needs and
# what `--security DIR/NAME` reads: identity_ca.pem, identity.pem,
# identity.key, permissions_ca.pem, governance.p7s, permissions.p7s, crl.pem.
# Keys are ECDSA P-256 (Cyclone's builtin plugins take P-256 and RSA-2048).
# Exit status: 0 done, 2 bad arguments or an openssl failure (said on stderr).
set -u
PROG=pki.sh
ROLES="plant twin monitor commander viewer"
DAYS=825 # default validity of an identity (about 27 months; rotate before)
CA_DAYS=3650
CRL_DAYS=3650 # an expired CRL fails every handshake: keep it long, reissue on revoke

die() {
  echo "$PROG: $*" >&2
  exit 2
}

usage() {
  sed -n '3,14s/^# \{0,1\}//p' "$0" >&2
  exit 2
}

# The topics each role may publish (names on the wire, idl/tw_qos.c). Every
# role may subscribe to every tiltwin topic; viewers publish nothing.
role_topics() {
  case $1 in
  plant) echo "tiltwin/ChassisState tiltwin/PlantTruth" ;;
  twin) echo "tiltwin/TwinEstimate" ;;
  monitor) echo "tiltwin/Alert" ;;
  commander) echo "tiltwin/ActuatorCommand" ;;
  viewer) echo "" ;;
  *) return 1 ;;
  esac
}

# ossl ARGS...: openssl, its chatter into $DIR/ca/openssl.log; dies on failure.
ossl() {
  openssl "$@" >>"$CA/openssl.log" 2>&1 || die "openssl $1 failed (see $CA/openssl.log)"
}

ca_config() {
  cat >"$CA/openssl.cnf" <<EOF
[ ca ]
default_ca = tiltwin_ca
[ tiltwin_ca ]
dir = $CA
database = \$dir/index.txt
new_certs_dir = \$dir/issued
serial = \$dir/serial
crlnumber = \$dir/crlnumber
certificate = \$dir/ca.pem
private_key = \$dir/ca.key
default_md = sha256
default_days = $DAYS
default_crl_days = $CRL_DAYS
policy = anything
unique_subject = no
copy_extensions = none
[ anything ]
commonName = supplied
organizationName = optional
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
CN = unused
[ v3_ca ]
# digitalSignature: the CA signs the governance and permissions documents (S/MIME)
basicConstraints = critical, CA:true
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[ v3_identity ]
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
authorityKeyIdentifier = keyid
EOF
}

# The governance document: no unauthenticated participant joins; discovery,
# liveliness and every topic's data and metadata are encrypted, RTPS
# messages too; reads and writes are checked against each permissions file.
governance_xml() {
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

# iso TIME: openssl's YYYYMMDDHHMMSSZ as the permissions' YYYY-MM-DDTHH:MM:SS.
iso() {
  echo "$1" | sed 's/^\(....\)\(..\)\(..\)\(..\)\(..\)\(..\)Z$/\1-\2-\3T\4:\5:\6/'
}

# permissions_xml NAME ROLE FROM TO: one grant for the subject CN=NAME, valid
# FROM..TO (the certificate's own validity), ROLE's topics published, every
# tiltwin topic subscribed, everything else denied.
permissions_xml() {
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
  echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
  echo "  <permissions>"
  echo "    <grant name=\"$1\">"
  echo "      <subject_name>$(subject "$1")</subject_name>"
  echo "      <validity><not_before>$(iso "$3")</not_before><not_after>$(iso "$4")</not_after></validity>"
  echo "      <allow_rule>"
  echo "        <domains><id_range><min>0</min><max>230</max></id_range></domains>"
  pub=$(role_topics "$2")
  if [ -n "$pub" ]; then
    echo "        <publish><topics>"
    for t in $pub; do echo "          <topic>$t</topic>"; done
    echo "        </topics><partitions><partition>*</partition></partitions></publish>"
  fi
  # every partition: plants write ChassisState in one per shard bucket (docs/topics.md)
  echo "        <subscribe><topics><topic>tiltwin/*</topic></topics><partitions><partition>*</partition></partitions></subscribe>"
  echo "      </allow_rule>"
  echo "      <default>DENY</default>"
  echo "    </grant>"
  echo "  </permissions>"
  echo "</dds>"
}

# cert_date CERT startdate|enddate: that date as YYYYMMDDHHMMSSZ (UTC).
cert_date() {
  _d=$(openssl x509 -in "$1" -noout -"$2") || return 1
  date -u -d "${_d#*=}" +%Y%m%d%H%M%SZ
}

subject() { echo "CN=$1,O=tiltwin"; }

# sign IN OUT: IN signed by the permissions CA as S/MIME (clear text kept).
sign() {
  ossl smime -sign -in "$1" -text -out "$2" -signer "$CA/ca.pem" -inkey "$CA/ca.key"
}

make_ca() {
  [ ! -e "$CA" ] || die "$CA exists already: one CA per folder (issue, revoke or rotate in it)"
  mkdir -p "$CA/issued" || die "cannot create $CA"
  chmod 700 "$CA"
  : >"$CA/index.txt"
  echo 1000 >"$CA/serial"
  echo 1000 >"$CA/crlnumber"
  ca_config
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$CA/ca.key"
  chmod 600 "$CA/ca.key"
  ossl req -new -x509 -config "$CA/openssl.cnf" -key "$CA/ca.key" -subj "/O=tiltwin/CN=tiltwin CA" \
    -days "$CA_DAYS" -sha256 -extensions v3_ca -out "$CA/ca.pem"
  governance_xml >"$CA/governance.xml"
  sign "$CA/governance.xml" "$CA/governance.p7s"
  make_crl
}

make_crl() {
  ossl ca -batch -config "$CA/openssl.cnf" -gencrl -out "$CA/crl.pem"
}

# deploy_shared FOLDER: the CA's public parts, the governance and the CRL.
deploy_shared() {
  cp "$CA/ca.pem" "$1/identity_ca.pem" && cp "$CA/ca.pem" "$1/permissions_ca.pem" &&
    cp "$CA/governance.p7s" "$1/governance.p7s" && cp "$CA/crl.pem" "$1/crl.pem" ||
    die "cannot copy the CA's files into $1"
}

# issue NAME ROLE [openssl ca validity options]: key, certificate and
# permissions of identity NAME into $DIR/NAME.
issue() {
  name=$1 role=$2
  shift 2
  out=$DIR/$name
  mkdir -p "$out" || die "cannot create $out"
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/identity.key"
  chmod 600 "$out/identity.key"
  ossl req -new -config "$CA/openssl.cnf" -key "$out/identity.key" -subj "/O=tiltwin/CN=$name" -out "$out/identity.csr"
  ossl ca -batch -config "$CA/openssl.cnf" -extensions v3_identity -notext "$@" -in "$out/identity.csr" \
    -out "$out/identity.pem"
  rm -f "$out/identity.csr"
  nb=$(cert_date "$out/identity.pem" startdate) && na=$(cert_date "$out/identity.pem" enddate) ||
    die "cannot read the validity of $out/identity.pem"
  permissions_xml "$name" "$role" "$nb" "$na" >"$CA/issued/$name.permissions.xml"
  sign "$CA/issued/$name.permissions.xml" "$out/permissions.p7s"
  echo "$role" >"$out/role"
  deploy_shared "$out"
}

# redeploy: the current CRL into every identity folder.
redeploy() {
  for d in "$DIR"/*/; do
    d=${d%/}
    [ -f "$d/role" ] && { cp "$CA/crl.pem" "$d/crl.pem" || die "cannot copy the CRL into $d"; }
  done
  return 0
}

revoke() {
  [ -f "$DIR/$1/identity.pem" ] || die "no identity $DIR/$1/identity.pem to revoke"
  ossl ca -batch -config "$CA/openssl.cnf" -revoke "$DIR/$1/identity.pem" -crl_reason keyCompromise
  make_crl
  redeploy
}

[ $# -ge 1 ] || usage
command -v openssl >/dev/null 2>&1 || die "openssl is not installed (Debian package openssl)"
DIR=$1
shift
CA=$DIR/ca
if [ $# -eq 0 ]; then
  make_ca
  for r in $ROLES; do issue "$r" "$r"; done
  echo "$PROG: CA, governance and identities $ROLES in $DIR"
  exit 0
fi
[ -f "$CA/ca.key" ] || die "$CA/ca.key not found: run '$PROG $DIR' first"
cmd=$1
shift
case $cmd in
issue)
  [ $# -ge 2 ] || usage
  name=$1 role=$2
  shift 2
  echo "$name" | grep -q '^[A-Za-z0-9][A-Za-z0-9_.-]*$' || die "identity name '$name': letters, digits, _ . - only"
  [ "$name" != ca ] || die "'ca' is the CA's folder"
  role_topics "$role" >/dev/null || die "unknown role '$role' ($ROLES)"
  [ ! -e "$DIR/$name" ] || die "$DIR/$name exists already (rotate it, or pick another name)"
  case ${1:-} in
  "") issue "$name" "$role" ;;
  --days) [ $# -eq 2 ] || usage; issue "$name" "$role" -days "$2" ;;
  --not-before) [ $# -eq 4 ] && [ "$3" = --not-after ] || usage
    issue "$name" "$role" -startdate "$2" -enddate "$4" ;;
  *) usage ;;
  esac
  echo "$PROG: identity $name ($role) in $DIR/$name"
  ;;
revoke)
  [ $# -eq 1 ] || usage
  revoke "$1"
  echo "$PROG: $1 revoked; copy crl.pem of any identity folder to every host and restart its processes"
  ;;
rotate)
  [ $# -eq 1 ] || usage
  [ -f "$DIR/$1/role" ] || die "no identity $DIR/$1 to rotate"
  role=$(cat "$DIR/$1/role")
  revoke "$1"
  rm -rf "${DIR:?}/$1"
  issue "$1" "$role"
  echo "$PROG: $1 ($role) has a new key and certificate; the old one is revoked"
  ;;
*) usage ;;
esac
