# The distributed rig with real processes and real Fast DDS (label rig). Each test uses its own
# DDS domain (100..128, 201..216, 229; input_test.cpp: 125, 58, 59, 60) on UDPv4 loopback, so ctest -j
# does not mix them.
if(NOT ADCS_BUILD_RIG)
  return()
endif()
add_library(adcs_rig_test_support STATIC child_process.cpp fake_plant.cpp)
target_include_directories(adcs_rig_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adcs_rig_test_support PUBLIC adcs_dds nlohmann_json::nlohmann_json
                      PRIVATE adcs_warnings)
target_compile_definitions(adcs_rig_test_support PUBLIC ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ADCS_BIN_DIR="${PROJECT_BINARY_DIR}/bin")

adcs_add_gtest(adcs_rig_tests LABEL rig TIMEOUT 240
  SOURCES lockstep_test.cpp bad_input_test.cpp failure_test.cpp
          restart_test.cpp lockstep_bad_input_test.cpp stale_wheels_test.cpp input_test.cpp
  LIBS adcs_rig_test_support adcs_offline adcs_test_eventually)
add_dependencies(adcs_rig_tests plant_sim controller)

# Lockstep == adcs_sim for each of the 8 presets at 100 Hz (200 s) and 1 kHz (50 s) (16 cases,
# DDS domains 201..216; label slow: minutes of CPU in all, so the sanitizer runs leave it out).
adcs_add_gtest(adcs_rig_lockstep_tests LABEL rig LABELS slow TIMEOUT 480
  SOURCES lockstep_presets_test.cpp
  LIBS adcs_rig_test_support)
add_dependencies(adcs_rig_lockstep_tests plant_sim controller adcs_sim)

# The pure pieces of common/dds and common/rt (no processes): label unit.
# The lock-free ring, the seqlock slot and LoopWakeup: the only unit tests the tsan preset
# builds, so the only ones of its unit label (CMakePresets.json).
adcs_add_gtest(adcs_rig_unit_tests LABEL unit
  SOURCES sample_check_test.cpp lockfree_test.cpp loop_wakeup_test.cpp cyclic_loop_phase_test.cpp
  LIBS adcs_dds adcs_rt adcs_test_eventually)

# The node harness (common/dds/node_harness.h: watches, stats file, a supervised real loop) and
# the exit codes of every rig process (exit_codes.h); one participant on DDS domain 229.
adcs_add_gtest(adcs_node_harness_tests LABEL unit TIMEOUT 60
  SOURCES node_harness_test.cpp
  LIBS adcs_rig_test_support adcs_dds adcs_rt)

# The controller's RT thread allocates nothing (own binary: it replaces global operator new).
adcs_add_gtest(adcs_rig_alloc_tests LABEL rig TIMEOUT 120
  SOURCES loop_allocation_test.cpp
  LIBS adcs_rig_test_support adcs_controller_node adcs_plant_node adcs_test_alloc adcs_test_eventually)

# The "idle machine" realtime run: its own binary so ctest runs it alone (RUN_SERIAL) and
# the other rig tests' processes do not load the 2 cores meanwhile.
add_executable(adcs_rig_realtime_tests realtime_test.cpp)
target_link_libraries(adcs_rig_realtime_tests PRIVATE adcs_rig_test_support GTest::gtest_main
                      adcs_warnings)
add_dependencies(adcs_rig_realtime_tests plant_sim controller)
gtest_discover_tests(adcs_rig_realtime_tests PROPERTIES LABELS rig TIMEOUT 200 RUN_SERIAL TRUE
                     DISCOVERY_TIMEOUT 60)

# The launcher with --monitor: monitor output and the run report land in the run folder.
add_test(NAME rig.hil_monitor_report
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_monitor_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_monitor_report PROPERTIES LABELS rig TIMEOUT 120)

# The launcher with --secure: a stranger's commands reach the open rig, not the secure one, and
# a weaker second writer is ignored (three 10 s realtime runs on DDS domain 44).
add_test(NAME rig.hil_secure
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secure_run_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_secure PROPERTIES LABELS rig TIMEOUT 240)
# The same by the trajectory: a stranger racing the controller's lockstep answers steers the
# open rig's 200 s case, and the secure rig's is adcs_sim's byte for byte (DDS domain 73).
add_test(NAME rig.hil_secure_lockstep
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secure_lockstep_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_secure_lockstep PROPERTIES LABELS rig TIMEOUT 300)

# The launcher with --standby: the primary controller killed, the standby takes the command
# stream; and with --restart controller, the primary takes it back (two 40 s runs).
add_test(NAME rig.hil_standby
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_standby_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_standby PROPERTIES LABELS rig TIMEOUT 240)

# The launcher with --satellites N (tests/rig/hil_satellites_test.sh says what each part checks):
# core: bad --satellites values exit 1; 4 in lockstep, each pair's CSV adcs_sim's of its own
# scenario, one monitor for all; 3 in realtime, killing satellite 2's controller hits
# satellite 2 only. scale: 12 in lockstep that all find their peers, --vary (plain and
# secure), and --standby --restart controller with 2 satellites.
add_test(NAME rig.hil_satellites
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_satellites_test.sh ${PROJECT_BINARY_DIR}/bin core)
set_tests_properties(rig.hil_satellites PROPERTIES LABELS rig TIMEOUT 300)
add_test(NAME rig.hil_satellites_scale
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_satellites_test.sh ${PROJECT_BINARY_DIR}/bin scale)
set_tests_properties(rig.hil_satellites_scale PROPERTIES LABELS rig TIMEOUT 300)

# The launcher's supervision: a killed controller, with and without --restart (two 40 s runs).
add_test(NAME rig.hil_supervision
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_supervision_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_supervision PROPERTIES LABELS rig TIMEOUT 300)

# The stop's grace ($ADCS_HIL_STOP_GRACE_S): a controller that does not stop is killed, and
# the run fails saying so.
add_test(NAME rig.hil_stop_grace
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_stop_grace_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_stop_grace PROPERTIES LABELS rig TIMEOUT 120)

# Usage errors exit 1 in every program (CLI11's own codes are mapped).
add_test(NAME rig.usage_exit_codes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/usage_exit_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.usage_exit_codes PROPERTIES LABELS rig TIMEOUT 60)

# The RT loop threads make no system call but sleep, send and futex (strace, 6 s realtime).
add_test(NAME rig.loop_syscalls
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loop_syscalls_test.sh ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(rig.loop_syscalls PROPERTIES LABELS rig TIMEOUT 120)

# The launcher with --record (monitor/recorder): a 3 s lockstep run with the monitor on DDS domain
# 78; the recording against the plant's steps, the CSV, the monitor's counts (recording_check),
# then read by @mcap/core (rig.hil_record_outside; skipped, 77, without tests/mcap/outside's
# node_modules). Not under TSan: its build has neither recorder nor mcap_tool.
add_executable(recording_check recording_check.cpp)
target_link_libraries(recording_check PRIVATE adcs_mcap adcs_idl nlohmann_json::nlohmann_json adcs_warnings)
add_dependencies(recording_check recorder mcap_tool)
# The CAN replay's check (vcan.hil_wheel_chain, tests/wheel_bridge): the bridge's telemetry
# replayed from a recording's CAN frames against the telemetry it published in that recording.
add_executable(can_replay_check can_replay_check.cpp)
target_link_libraries(can_replay_check PRIVATE adcs_mcap adcs_idl adcs_can_protocol nlohmann_json::nlohmann_json
                      adcs_warnings)
set(_hil_record_dir ${CMAKE_CURRENT_BINARY_DIR}/hil_record)
add_test(NAME rig.hil_record
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_record_test.sh ${PROJECT_BINARY_DIR}/bin
                 $<TARGET_FILE:recording_check> ${_hil_record_dir})
set_tests_properties(rig.hil_record PROPERTIES LABELS rig TIMEOUT 120
                     FIXTURES_SETUP hil_recording)
add_test(NAME rig.hil_record_outside
         COMMAND ${PROJECT_SOURCE_DIR}/tests/mcap/outside/run_check.sh --recording
                 ${_hil_record_dir}/recording.mcap ${_hil_record_dir}/expected.json)
set_tests_properties(rig.hil_record_outside PROPERTIES LABELS rig TIMEOUT 60 SKIP_RETURN_CODE 77
                     FIXTURES_REQUIRED hil_recording)
# The recorder's bad input (DDS domain 79): a clear message and a non-zero exit.
add_test(NAME rig.recorder_bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recorder_bad_input_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.recorder_bad_input PROPERTIES LABELS rig TIMEOUT 60)

# deploy/hil replay: a lockstep recording replayed into its preset (identical), another preset
# (a divergence), cut at half (up to the damage); bad run folders refused (about 20 s).
add_test(NAME rig.hil_record_replay
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_record_replay_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_record_replay PROPERTIES LABELS rig TIMEOUT 180)
# deploy/hil replay of a realtime run (DDS domains 85 and 86): a 4 s pd_smc run replayed into
# pd_smc (identical over the seqs both answered) and pd_beta_smc (a divergence) (about 20 s).
add_test(NAME rig.hil_replay_realtime
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_replay_realtime_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_replay_realtime PROPERTIES LABELS rig TIMEOUT 120)

# The shared layout of issue #15 (plant_sim and controller --satellites 12): 12 satellites per
# process for 2 s, each plant slot gets its own satellite's commands only, each satellite its
# own files. DDS domain 223.
add_test(NAME rig.multisat_layout
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multisat_layout_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.multisat_layout PROPERTIES LABELS rig TIMEOUT 60)
# deploy/hil run --satellites N --layout shared (tests/rig/hil_shared_layout_test.sh says what
# each part checks): usage, 4 satellites on their own scenarios against adcs_sim, the default
# for 32 (secure), the shared controller's crash, lockstep. DDS domains 150..152 (about 50 s).
add_test(NAME rig.hil_shared_layout
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_shared_layout_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(rig.hil_shared_layout PROPERTIES LABELS rig TIMEOUT 240)
# deploy/bench/key-filter.sh end to end, 1 s per row (benchmark builds only): every row ran, no
# process crashed, filter rows deliver their own satellite only. Own network namespaces.
if(TARGET adcs_key_filter_bench)
  add_test(NAME rig.key_filter_bench
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/key_filter_bench_test.sh ${PROJECT_BINARY_DIR}/bin)
  set_tests_properties(rig.key_filter_bench PROPERTIES LABELS rig TIMEOUT 180)
endif()
