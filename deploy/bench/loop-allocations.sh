#!/usr/bin/env bash
# Heap allocations on the RT loop threads, per DDS transport: plant_sim's and the controller's
# nodes close the loop in realtime for 4 s in one process (tests/rig/loop_allocation_test.cpp,
# its count mode) and the binary's replaced operator new and malloc count the allocations made
# on the two threads named adcs_rt_loop. Profiles: adcs_udp_loopback (UDPv4, the default), adcs_shm (shared
# memory only) and an SHM + UDPv4 profile written here. Not a test: it prints counts.
#   deploy/bench/loop-allocations.sh [build dir] [runs per profile] [DDS domain] \
#       > deploy/bench/results-<date>-loop-allocations.md
# Defaults: build/default, 3 runs, domain 160 (about 10 s per run). Prints Markdown; the results
# file is exactly its output.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
runs="${2:-3}"
domain="${3:-160}"
bin="$build/bin/adcs_rig_alloc_tests"
[[ -x "$bin" ]] || bin="$(find "$build/tests" -name adcs_rig_alloc_tests -type f -perm -u+x | head -1)"
[[ -x "$bin" ]] || { echo "no adcs_rig_alloc_tests in $build: build that target first" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/shm_udp.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>bench_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>bench_udp_lo</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="bench_shm_udp_loopback">
      <rtps>
        <userTransports>
          <transport_id>bench_shm</transport_id>
          <transport_id>bench_udp_lo</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
XML
source deploy/bench/results_header.sh
results_header "Heap allocations on the RT loop threads, by transport" \
  "deploy/bench/loop-allocations.sh $build $runs $domain"
echo
echo "\`ADCS_LOOP_ALLOC_PROFILE=<profile> $bin --gtest_filter=LoopAllocationCount.*\`"
echo "(DDS domain $domain): PD-SMC at 100 Hz on the nominal case, plant_sim's and the controller's"
echo "nodes in one process, realtime, SCHED_OTHER, intra-process delivery off; the plant runs 4 s."
echo "*Window*: allocations on both loop threads in 1.5 s after a 0.5 s warm-up (the window"
echo "LoopAllocationTest requires to be 0 over UDPv4). *Whole run*: from the loops' start to the"
echo "last poll (every 10 ms) before one of them ended. bench_shm_udp_loopback is SHM + UDPv4 on"
echo "127.0.0.1 (written by the script; not in deploy/qos/adcs_qos.xml)."
echo
echo "| participant profile | run | window (1.5 s) | whole run (≈ 4 s) | plant completed |"
echo "|---|---|---:|---:|---|"
for profile in adcs_udp_loopback adcs_shm bench_shm_udp_loopback; do
  qos=""
  [[ "$profile" == bench_shm_udp_loopback ]] && qos="$tmp/shm_udp.xml"
  for ((r = 1; r <= runs; r++)); do
    ADCS_LOOP_ALLOC_PROFILE="$profile" ADCS_LOOP_ALLOC_QOS="$qos" ADCS_LOOP_ALLOC_DOMAIN="$domain" \
      "$bin" --gtest_filter='LoopAllocationCount.*' > "$tmp/out.log" 2>&1 || true
    line="$(grep -m1 '^loop-allocations:' "$tmp/out.log" || true)"
    if [[ -z "$line" ]]; then
      echo "| $profile | $r | – | – | did not run: $(grep -m1 -E 'Failure|error|Error' "$tmp/out.log" | tr '|' '/') |"
      continue
    fi
    read -r _ _ p _ window _ whole _ completed <<<"$line"
    [[ "$completed" == 1 ]] && completed=yes || completed=no
    echo "| $p | $r | $window | $whole | $completed |"
  done
done
