#!/usr/bin/env bash
# Installs every Debian package adcs-hil uses. Idempotent: quiet and quick when all is there.
# Usage: deploy/install-deps.sh        (as root, or with sudo available)
set -euo pipefail

readonly PACKAGES=(
  # build
  cmake g++ make pkg-config git python3 time
  # libraries
  libeigen3-dev libspdlog-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libnlopt-cxx-dev libnlopt-dev
  # DDS
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # DDS Security: the checks of the security files (libcrypto) and deploy/security/make-pki.sh
  libssl-dev openssl
  # CAN, kernel for vcan where the host has none
  can-utils user-mode-linux kmod iproute2
  # sanitizers and fuzzing
  clang libclang-rt-14-dev
  # reports and measurement
  gnuplot-nox rt-tests stress-ng
  # the loops' system calls, traced (tests/rig/loop_syscalls_test.sh)
  strace
  # an outside DBC parser for the DBC interop test (tests/wheel_bridge/dbc_interop_vcan_test.sh)
  python3-canmatrix
  # rig files (deploy/rigs/rig.py), their namespaced hosts (iproute2: ip netns, veth, bridge)
  # and lossy links (nftables)
  python3-yaml nftables
  # systemd-analyze verify, over the units deploy/hil units writes (tests/netns)
  systemd
  # zstd chunks of the MCAP recordings (common/mcap)
  libzstd-dev
)

# The outside readers of the MCAP tests (tests/mcap/outside: @mcap/core and Foxglove's omgidl
# decoder, pinned by its package-lock.json), when node is there and a package is not yet installed.
install_mcap_outside() {
  local dir
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/mcap/outside"
  # Installed already when every dependency of package.json is in node_modules.
  if command -v node >/dev/null && node -e '
      const d = process.argv[1], fs = require("fs");
      const deps = Object.keys(require(d + "/package.json").dependencies);
      process.exit(deps.every((p) => fs.existsSync(d + "/node_modules/" + p)) ? 0 : 1);' "$dir"; then
    return 0
  fi
  if ! command -v npm >/dev/null; then
    echo "install-deps: no npm; tests/mcap/outside not installed (its tests are skipped)"
    return 0
  fi
  echo "install-deps: npm ci in tests/mcap/outside"
  npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error </dev/null >/dev/null ||
    echo "install-deps: npm ci in tests/mcap/outside failed (its tests are skipped)" >&2
}

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  install_mcap_outside
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# Progress: one line per 25 packages set up (a fresh machine sets up a few hundred).
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" |
  awk '/^Setting up / { n++; if (n % 25 == 0) { printf "install-deps: %d packages set up\n", n; fflush() } }
       END { printf "install-deps: %d packages set up\n", n }'
install_mcap_outside
echo "install-deps: done"
