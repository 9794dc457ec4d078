# The rig across hosts (label netns): network namespaces stand in for the hosts, created and
# removed by `deploy/hil run --rig` itself; every process runs inside them, on addresses that
# exist only there. Needs root, as CI runs: never skipped. Each test uses its own rig (its own
# namespace names), so ctest -j runs them side by side; DDS domain 0 inside each.
if(NOT ADCS_BUILD_RIG)
  return()
endif()
adcs_add_gtest(adcs_netns_tests LABEL netns TIMEOUT 300
  SOURCES netns_rig_test.cpp link_emulator_test.cpp
  LIBS adcs_rig_test_support adcs_linkemu)
add_dependencies(adcs_netns_tests plant_sim controller monitor adcs_sim adcs_link_emulator)

# tests/rig/realtime_test.cpp across the three hosts of deploy/rigs/three_hosts.yaml: the same
# run and checks (converges; no deadline miss unless a loop stalled past the slack), each
# process on its own namespaced host. RUN_SERIAL for the same reason as rig.realtime: its
# zero counts are a quiet machine's figures.
add_test(NAME netns.realtime_three_hosts COMMAND adcs_rig_realtime_tests)
set_tests_properties(netns.realtime_three_hosts PROPERTIES LABELS netns TIMEOUT 200 RUN_SERIAL TRUE
  ENVIRONMENT "ADCS_TEST_RIG=${PROJECT_SOURCE_DIR}/deploy/rigs/three_hosts.yaml")
