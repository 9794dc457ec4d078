#!/usr/bin/env bash
# Makes the rig's DDS Security files (deploy/security/README.md): a rig CA, one key and
# certificate per process role, the governance document and one permissions document per role,
# both signed by the CA (S/MIME, as Fast DDS reads them). One command regenerates everything;
# OUT_DIR's files are overwritten.
#
# Usage: deploy/security/make-pki.sh OUT_DIR [--days N] [--expired-role ROLE]
#   --days N             validity of the CA, the certificates and the permissions [days]
#                        (default 365)
#   --expired-role ROLE  issue ROLE's certificate with a validity that ended yesterday (for the
#                        tests of the refusal; everything else stays valid)
#
# OUT_DIR afterwards:
#   ca/cert.pem                 the rig CA: identity CA and permissions CA (one CA for both)
#   ca/key.pem, ca/db/          the CA's private key and openssl ca's database (never commit)
#   governance.xml, governance.p7s
#   ROLE/cert.pem, ROLE/key.pem, ROLE/permissions.xml, ROLE/permissions.p7s
#     for ROLE in plant_sim controller controller_standby wheel_bridge monitor
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
readonly roles=(plant_sim controller controller_standby wheel_bridge monitor)

usage() {
  sed -n '7,11p' "$0" >&2
  exit 1
}

[[ $# -ge 1 && "$1" != -* ]] || usage
out="$1"
shift
days=365
expired_role=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --days) [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || usage; days="$2"; shift 2 ;;
    --expired-role) [[ $# -ge 2 ]] || usage; expired_role="$2"; shift 2 ;;
    *) usage ;;
  esac
done
if [[ -n "$expired_role" && ! " ${roles[*]} " =~ " $expired_role " ]]; then
  echo "make-pki: unknown role '$expired_role' (roles: ${roles[*]})" >&2
  exit 1
fi
command -v openssl >/dev/null || { echo "make-pki: openssl not found (apt-get install openssl)" >&2; exit 1; }

mkdir -p "$out"
out="$(cd "$out" && pwd)"
# Only what this script makes is removed: OUT_DIR may hold other files.
rm -rf "$out/ca" "$out/governance.xml" "$out/governance.p7s"
for role in "${roles[@]}"; do rm -rf "${out:?}/$role"; done
umask 077
mkdir -p "$out/ca/db"
: >"$out/ca/db/index.txt"

# openssl ca's configuration: ECDSA P-256 keys signed with SHA-256 (what Fast DDS's PKI-DH
# reads: ecdsa-with-SHA256 or sha256WithRSAEncryption), no extensions copied from requests.
cat >"$out/ca/db/ca.cnf" <<EOF
[ ca ]
default_ca = rig_ca
[ rig_ca ]
dir = $out/ca
database = \$dir/db/index.txt
new_certs_dir = \$dir/db
certificate = \$dir/cert.pem
private_key = \$dir/key.pem
serial = \$dir/db/serial
default_md = sha256
policy = policy_rig
x509_extensions = identity_ext
unique_subject = no
[ policy_rig ]
organizationName = supplied
organizationalUnitName = supplied
commonName = supplied
[ identity_ext ]
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
[ req ]
prompt = no
distinguished_name = dn
[ dn ]
EOF
openssl rand -hex 8 >"$out/ca/db/serial"

# The CA: self-signed. No keyUsage: it signs certificates and the S/MIME documents, and
# PKCS7_verify (Fast DDS) checks the S/MIME signing purpose of the signer.
openssl req -x509 -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
  -days "$days" -subj "/O=adcs-hil/OU=rig/CN=adcs-hil rig CA" \
  -addext "basicConstraints=critical,CA:true" \
  -keyout "$out/ca/key.pem" -out "$out/ca/cert.pem" 2>/dev/null

# Times of the permissions' validity (xs:dateTime, UTC). Fast DDS 2.9.1 reads them with
# std::mktime, i.e. as the local time of the reading process: not_before is one day back so that
# a process west of UTC does not see the permissions as not yet valid.
not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"

sign() {  # sign IN OUT: S/MIME clear-signed by the CA, text mode (Fast DDS verifies with PKCS7_TEXT)
  openssl smime -sign -text -in "$1" -out "$2" -signer "$out/ca/cert.pem" -inkey "$out/ca/key.pem"
}

# grant ROLE PUBLISHES SUBSCRIBES: one permissions document, default DENY.
grant() {
  local role="$1" publishes="$2" subscribes="$3" subject
  # The subject exactly as Fast DDS prints the certificate's (RFC 2253, most specific first).
  subject="$(openssl x509 -in "$out/$role/cert.pem" -noout -subject -nameopt RFC2253)"
  subject="${subject#subject=}"
  {
    cat <<EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${role}">
      <subject_name>${subject}</subject_name>
      <validity>
        <not_before>${not_before}</not_before>
        <not_after>${not_after}</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range>
            <min>0</min>
            <max>232</max>
          </id_range>
        </domains>
EOF
    local kind list topic
    for kind in publish subscribe; do
      [[ "$kind" == publish ]] && list="$publishes" || list="$subscribes"
      [[ -n "$list" ]] || continue
      echo "        <${kind}>"
      echo "          <topics>"
      for topic in $list; do echo "            <topic>${topic}</topic>"; done
      echo "          </topics>"
      # Every satellite's partition (deploy/RIG.md "Many satellites"): a criteria without
      # <partitions> grants the default partition only (Fast DDS 2.9.1, PermissionsParser.cpp
      # parse_criteria), and a grant's pattern matches the endpoints' partitions by fnmatch
      # (Permissions.cpp is_partition_in_criterias): satellite-K and the observers' satellite-*.
      echo "          <partitions>"
      echo "            <partition>satellite-*</partition>"
      echo "          </partitions>"
      echo "        </${kind}>"
    done
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$out/$role/permissions.xml"
  sign "$out/$role/permissions.xml" "$out/$role/permissions.p7s"
}

for role in "${roles[@]}"; do
  mkdir -p "$out/$role"
  openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes \
    -subj "/O=adcs-hil/OU=rig/CN=$role" -keyout "$out/$role/key.pem" \
    -out "$out/ca/db/$role.csr" 2>/dev/null
  if [[ "$role" == "$expired_role" ]]; then
    validity=(-startdate "$(date -u -d '-3 days' +%Y%m%d%H%M%SZ)"
              -enddate "$(date -u -d '-1 day' +%Y%m%d%H%M%SZ)")
  else
    validity=(-days "$days")
  fi
  openssl ca -batch -notext -config "$out/ca/db/ca.cnf" "${validity[@]}" \
    -in "$out/ca/db/$role.csr" -out "$out/$role/cert.pem" 2>/dev/null
done

# Least privilege (README.md's table). Every process may publish adcs/loop_timing.
readonly sensors="adcs/attitude adcs/body_rate adcs/sensor_set adcs/wheel_telemetry adcs/wheel_telemetry_bus"
readonly command="adcs/wheel_torque_command"
readonly timing="adcs/loop_timing"
grant plant_sim "adcs/attitude adcs/body_rate adcs/sensor_set adcs/wheel_telemetry adcs/command_receipt $timing" \
  "$command adcs/wheel_telemetry_bus"
grant controller "$command $timing" "$sensors"
grant controller_standby "$command $timing" "$sensors"
grant wheel_bridge "adcs/wheel_telemetry_bus $timing" "$command"
grant monitor "$timing" "adcs/*"

cp "$here/governance.xml" "$out/governance.xml"
sign "$out/governance.xml" "$out/governance.p7s"

# Certificates and signed documents are public; the keys stay readable by their owner only.
chmod 0755 "$out/ca" "${roles[@]/#/$out/}"
chmod 0644 "$out/ca/cert.pem" "$out/governance.xml" "$out/governance.p7s"
for role in "${roles[@]}"; do
  chmod 0644 "$out/$role/cert.pem" "$out/$role/permissions.xml" "$out/$role/permissions.p7s"
done
echo "make-pki: $out: CA, ${#roles[@]} roles (${roles[*]}), valid $days days" >&2
