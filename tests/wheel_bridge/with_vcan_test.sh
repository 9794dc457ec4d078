#!/usr/bin/env bash
# Test of deploy/vcan/with-vcan.sh's user-mode Linux path (forced, so it runs on any host):
# the command sees vcan0 and /dev/shm, keeps the caller's environment and working directory,
# its output is shown and its exit status is the wrapper's.
set -uo pipefail
readonly WRAPPER="$1"
dir="$(mktemp -d /tmp/adcs-with-vcan-test.XXXXXX)"
trap 'rm -rf "$dir"' EXIT
cd "$dir"
out="$(ADCS_VCAN_FORCE_UML=1 ADCS_TEST_MARK=marker-42 "$WRAPPER" bash -c \
  'echo "env=$ADCS_TEST_MARK cwd=$PWD"; ip -o link show vcan0; grep " /dev/shm " /proc/mounts; exit 7')"
rc=$?
fail=0
check() { if ! grep -q -- "$1" <<<"$out"; then echo "FAIL: output lacks '$1'"; fail=1; fi; }
check "env=marker-42 cwd=$dir"
check "vcan0: <NOARP,UP,LOWER_UP>"
check "tmpfs /dev/shm"
if [[ $rc -ne 7 ]]; then echo "FAIL: exit status $rc, expected 7"; fail=1; fi
echo "$out"
[[ $fail -eq 0 ]] && echo "PASS: with-vcan.sh (user-mode Linux) keeps env, cwd, output and exit status"
exit $fail
