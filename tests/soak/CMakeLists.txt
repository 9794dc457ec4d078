# The CI soak (issue #11 §4; label rig, ~2.5 min): deploy/bench/soak.sh for 2 minutes with
# --check. It asserts only what load does not change: the realtime run with the monitor
# completes, no rig process dies or restarts, open fds and threads stay constant after a 30 s
# warm-up, and RSS grows by less than 2 MB over the last ~85 s (start-up allocation is
# expected, so nothing before the warm-up counts). No latency, miss or stall figure is asserted,
# so it needs no quiet machine and is not RUN_SERIAL: it holds beside other tests and builds on
# the shared 2-core VM (whose host stalls it for 10-100 ms under load). Its own DDS domain, 172
# (the 1 h soak uses 171), keeps it apart from the other rig tests (100..128).
if(NOT ADCS_BUILD_RIG)
  return()
endif()
add_test(NAME soak.rig_2min
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(soak.rig_2min PROPERTIES LABELS rig TIMEOUT 300)
