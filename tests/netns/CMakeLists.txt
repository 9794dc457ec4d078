# The rig across hosts (label netns): network namespaces stand in for the hosts, created and
# removed by `deploy/hil run --rig` itself; every process runs inside them, on addresses that
# exist only there. Needs root, as CI runs: never skipped. Each test uses its own rig (its own
# namespace names), so ctest -j runs them side by side; DDS domain 0 inside each.
if(NOT ADCS_BUILD_RIG)
  return()
endif()
adcs_add_gtest(adcs_netns_tests LABEL netns TIMEOUT 300
  SOURCES netns_rig_test.cpp link_emulator_test.cpp secure_rig_test.cpp
  LIBS adcs_rig_test_support adcs_linkemu)
add_dependencies(adcs_netns_tests plant_sim controller monitor adcs_sim adcs_link_emulator
                 pattern_publisher)

# tests/rig/realtime_test.cpp across the three hosts of deploy/rigs/three_hosts.yaml: the same
# run and checks (converges; no deadline miss unless a loop stalled past the slack), each
# process on its own namespaced host. RUN_SERIAL for the same reason as rig.realtime: its
# zero counts are a quiet machine's figures.
add_test(NAME netns.realtime_three_hosts COMMAND adcs_rig_realtime_tests)
set_tests_properties(netns.realtime_three_hosts PROPERTIES LABELS netns TIMEOUT 200 RUN_SERIAL TRUE
  ENVIRONMENT "ADCS_TEST_RIG=${PROJECT_SOURCE_DIR}/deploy/rigs/three_hosts.yaml")

# wheel_host_test.cpp: the wheel chain in a user-mode Linux guest host of the rig, against the
# same chain on one host (inside one guest: deploy/vcan/with-vcan.sh). The one-host chain runs
# every process under user-mode Linux, minutes for its 1000 lockstep steps on a loaded 2-core
# machine: its own timeout, set after discovery (as adcs_add_gtest's LABELS). Not in the ASan
# run (label no_asan): user-mode Linux cannot run ASan's binaries (deploy/vcan/with-vcan.sh).
# RESOURCE_LOCK vcan0, as the vcan tests: its one-host chain uses the host's vcan0 where there
# is one, and two guests' lockstep chains side by side on a loaded 2-core machine slowed a step
# past the plant's answer timeout (vcan.hil_wheel_chain beside stress-ng at c99d8dd).
# The secure runs (secure_rig_test.cpp's stranger, the static-peers lockstep run, the standby
# across hosts: security is on by default across hosts) are no_tsan, as rig.hil_secure: Fast
# DDS 2.9.1's SecurityManager takes its locks in orders TSan reports in every secure process
# (deploy/sanitizers/test_labels.cmake).
target_sources(adcs_netns_tests PRIVATE wheel_host_test.cpp)
if(TARGET wheel_bridge AND TARGET wheel_emulator)
  add_dependencies(adcs_netns_tests wheel_bridge wheel_emulator)
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/adcs_netns_wheel_host_timeout.cmake
     "foreach(t IN LISTS adcs_netns_tests_TESTS)\n"
     "  if(t MATCHES \"^WheelHostTest\\\\.Lockstep\")\n"
     "    set_tests_properties(\${t} PROPERTIES TIMEOUT 1500 LABELS \"netns;no_asan\"\n"
     "                         RESOURCE_LOCK vcan0)\n"
     "  endif()\n"
     "  if(t MATCHES \"^SecureRigTest\\\\.StrangerOnARigHost|/static_peers|^StandbyAcrossHostsTest\")\n"
     "    set_tests_properties(\${t} PROPERTIES LABELS \"netns;no_tsan\")\n"
     "  endif()\n"
     "endforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_BINARY_DIR}/adcs_netns_wheel_host_timeout.cmake)
# deploy/hil run --satellites N --rig: N pairs across a two-host rig (its own namespaces
# adcs-sr-*, 10.77.81.0/24), lockstep, each satellite byte-identical to adcs_sim of its own
# scenario; with a Discovery Server (plain) and with static peers (secure: no_tsan, as above).
add_test(NAME netns.hil_satellites_rig
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_satellites_rig_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(netns.hil_satellites_rig PROPERTIES LABELS "netns;no_tsan" TIMEOUT 180)
