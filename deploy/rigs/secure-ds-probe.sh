#!/usr/bin/env bash
# deploy/rigs/secure-ds-probe.sh — does a Discovery Server rig work with DDS Security in this
# Fast DDS (2.9.1, Debian)? The evidence behind deploy/security/README.md, "Across hosts".
#
#   deploy/rigs/secure-ds-probe.sh [BIN_DIR]      root; about 30 s; BIN_DIR [build/default/bin]
#
# Two namespaced hosts of its own (adcs-sec-pa: plant_sim and the server; adcs-sec-pb: the
# controller; 10.77.91.0/24, DDS domain 50), removed at exit. Three cases, each a 2 s lockstep
# run of plant_sim and controller as secure clients of one fast-discovery-server:
#   1. the server secure too: its -x profile carries the PKI-DH / Access-Permissions /
#      AES-GCM-GMAC properties (propertiesPolicy), with the monitor's identity;
#   2. the server plain;
#   3. the server plain, and the governance without RTPS message protection (re-signed).
# It prints, per case, each process's exit code and the line that says why it ended.
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${1:-$REPO/build/default/bin}"
[[ -x "$bin/plant_sim" && -x "$bin/controller" ]] || { echo "secure-ds-probe: no plant_sim/controller in '$bin'" >&2; exit 1; }
[[ "$(id -u)" == 0 ]] || { echo "secure-ds-probe: needs root (network namespaces)" >&2; exit 1; }
work="$(mktemp -d)"
rigpy="$REPO/deploy/rigs/rig.py"
cat >"$work/rig.yaml" <<'EOF'
name: secprobe
network: {subnet: 10.77.91.0/24}
hosts:
  a: {address: 10.77.91.11, namespace: adcs-sec-pa}
  b: {address: 10.77.91.12, namespace: adcs-sec-pb}
discovery: {servers: [{host: a, port: 11811}]}
place: {plant_sim: a, controller: b}
security: off
EOF
trap 'python3 "$rigpy" down "$work/rig.yaml" >/dev/null 2>&1; rm -rf "$work"' EXIT

probe() {  # probe NAME SERVER_SECURE(0|1) RTPS_PROTECTION(SIGN|NONE)
  local name="$1" server_secure="$2" rtps="$3" d="$work/$1" role=monitor
  mkdir -p "$d/ds"
  "$REPO/deploy/security/make-pki.sh" "$d/pki" >/dev/null 2>&1 || { echo "secure-ds-probe: make-pki failed" >&2; exit 1; }
  if [[ "$rtps" != SIGN ]]; then
    sed -i "s#<rtps_protection_kind>SIGN</rtps_protection_kind>#<rtps_protection_kind>$rtps</rtps_protection_kind>#" "$d/pki/governance.xml"
    openssl smime -sign -text -in "$d/pki/governance.xml" -out "$d/pki/governance.p7s" \
      -signer "$d/pki/ca/cert.pem" -inkey "$d/pki/ca/key.pem"
  fi
  python3 "$rigpy" qos "$work/rig.yaml" "$REPO/deploy/qos/adcs_qos.xml" "$d/qos.xml" || exit 1
  if [[ "$server_secure" == 1 ]]; then
    python3 - "$d/qos.xml" "$d/pki" "$role" <<'PY'
import sys
path, pki, role = sys.argv[1:]
props = {
    "dds.sec.auth.plugin": "builtin.PKI-DH",
    "dds.sec.auth.builtin.PKI-DH.identity_ca": f"file://{pki}/ca/cert.pem",
    "dds.sec.auth.builtin.PKI-DH.identity_certificate": f"file://{pki}/{role}/cert.pem",
    "dds.sec.auth.builtin.PKI-DH.private_key": f"file://{pki}/{role}/key.pem",
    "dds.sec.access.plugin": "builtin.Access-Permissions",
    "dds.sec.access.builtin.Access-Permissions.permissions_ca": f"file://{pki}/ca/cert.pem",
    "dds.sec.access.builtin.Access-Permissions.governance": f"file://{pki}/governance.p7s",
    "dds.sec.access.builtin.Access-Permissions.permissions": f"file://{pki}/{role}/permissions.p7s",
    "dds.sec.crypto.plugin": "builtin.AES-GCM-GMAC",
}
xml = "<propertiesPolicy><properties>" + "".join(
    f"<property><name>{k}</name><value>{v}</value></property>" for k, v in props.items()
) + "</properties></propertiesPolicy>\n"
s = open(path).read()
anchor = '<participant profile_name="adcs_rig_discovery">\n      <rtps>\n'
assert anchor in s, "no adcs_rig_discovery profile"
open(path, "w").write(s.replace(anchor, anchor + xml))
PY
  fi
  python3 "$rigpy" up "$work/rig.yaml" --owner $$ >/dev/null || exit 1
  ip netns exec adcs-sec-pa env -C "$d/ds" fast-discovery-server -i 0 -l 10.77.91.11 -p 11811 \
    -x "adcs_rig_discovery@$d/qos.xml" >"$d/discovery.log" 2>&1 &
  local ds=$!
  sleep 1
  local common=(--qos "$d/qos.xml" --domain 50 --clock lockstep --rate-hz 100 --discovery-timeout 8
                --security-dir "$d/pki" --scenario "$REPO/deploy/scenarios/nominal.yaml" --priority 0)
  ip netns exec adcs-sec-pb "$bin/controller" "${common[@]}" --transport adcs_rig_controller \
    --controller "$REPO/deploy/controllers/pd_smc.yaml" >"$d/controller.log" 2>&1 &
  local ctrl=$!
  ip netns exec adcs-sec-pa "$bin/plant_sim" "${common[@]}" --transport adcs_rig_plant_sim \
    --out "$d" --duration 2 >"$d/plant_sim.log" 2>&1
  local plant_rc=$?
  wait "$ctrl"; local ctrl_rc=$?
  kill "$ds" 2>/dev/null; wait "$ds"; local ds_rc=$?
  echo "== $name (server secure: $server_secure, rtps_protection_kind: $rtps)"
  local p
  for p in plant_sim controller; do
    [[ "$p" == plant_sim ]] && echo "   plant_sim exit $plant_rc:" || echo "   controller exit $ctrl_rc:"
    grep -E -m1 'Assertion|Security manager' "$d/$p.log" | sed 's/\x1b\[[0-9;]*m//g' | cut -c1-200 | sed 's/^/     /'
    grep -E -m1 'discovery timeout|completed' "$d/$p.log" | cut -c1-200 | sed 's/^/     /'
  done
  echo "   server exit $ds_rc: $(grep -E 'GUID prefix' "$d/discovery.log" | head -1 | sed 's/^ *//'); $(grep -E -m1 'Assertion' "$d/discovery.log" | cut -c1-200)"
  python3 "$rigpy" down "$work/rig.yaml" >/dev/null
}

echo "secure-ds-probe: Fast DDS $(dpkg-query -W -f='${Version}' libfastrtps2.9 2>/dev/null || echo '?'), $bin"
probe secure_server 1 SIGN
probe plain_server 0 SIGN
probe plain_server_rtps_none 0 NONE
