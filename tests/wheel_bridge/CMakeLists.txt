# Tests of wheel_bridge/. Unit tests run anywhere; vcan tests run through
# deploy/vcan/with-vcan.sh (host vcan0, or a user-mode Linux guest), one boot per binary.

adcs_add_gtest(wheel_protocol_test LABEL unit
  SOURCES crc8_test.cpp codec_test.cpp counter_tracker_test.cpp dbc_test.cpp bus_load_test.cpp
  LIBS adcs_can_protocol)
target_compile_definitions(wheel_protocol_test PRIVATE
  ADCS_WHEELS_DBC_PATH="${PROJECT_SOURCE_DIR}/deploy/can/adcs_wheels.dbc")

adcs_add_gtest(wheel_bridge_core_test LABEL unit
  SOURCES command_watchdog_test.cpp bus_fault_monitor_test.cpp telemetry_receiver_test.cpp
          bridge_core_test.cpp bridge_answers_test.cpp wheel_profile_test.cpp
  LIBS adcs_wheel_bridge_core)
target_compile_definitions(wheel_bridge_core_test PRIVATE ADCS_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")

# vcan tests: one binary, one with-vcan.sh run (one user-mode Linux boot where the host kernel
# has no CAN). Not discovered per test: that would boot once per test case.
add_executable(wheel_bridge_vcan_test
  vcan_peer.cpp can_socket_vcan_test.cpp bridge_core_vcan_test.cpp emulator_vcan_test.cpp
  babble_vcan_test.cpp hot_path_vcan_test.cpp)
target_link_libraries(wheel_bridge_vcan_test PRIVATE adcs_wheel_bridge_core adcs_wheel_emulator
  adcs_rt adcs_test_alloc GTest::gtest_main adcs_warnings)
target_compile_definitions(wheel_bridge_vcan_test PRIVATE
  ADCS_WHEEL_EMULATOR="$<TARGET_FILE:wheel_emulator>"
  ADCS_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(wheel_bridge_vcan_test wheel_emulator)
# With the rig: the wheel_bridge process over real Fast DDS, in the same binary (same boot).
if(TARGET wheel_bridge)
  target_sources(wheel_bridge_vcan_test PRIVATE bridge_process_vcan_test.cpp)
  target_link_libraries(wheel_bridge_vcan_test PRIVATE adcs_dds nlohmann_json::nlohmann_json)
  target_compile_definitions(wheel_bridge_vcan_test PRIVATE
    ADCS_WHEEL_BRIDGE="$<TARGET_FILE:wheel_bridge>")
  add_dependencies(wheel_bridge_vcan_test wheel_bridge)
endif()
add_test(NAME vcan.wheel_bridge
  COMMAND ${PROJECT_SOURCE_DIR}/deploy/vcan/with-vcan.sh $<TARGET_FILE:wheel_bridge_vcan_test>
          --gtest_color=no)
set_tests_properties(vcan.wheel_bridge PROPERTIES LABELS vcan TIMEOUT 600 RESOURCE_LOCK vcan0)

# libFuzzer run of the frame decoders (deploy/can/fuzz.sh), where clang++ exists.
find_program(ADCS_CLANGXX clang++)
if(ADCS_CLANGXX)
  add_test(NAME unit.wheel_frame_decoder_fuzz
    COMMAND ${PROJECT_SOURCE_DIR}/deploy/can/fuzz.sh ${CMAKE_BINARY_DIR}/fuzz
            -runs=200000 -max_total_time=20)
  set_tests_properties(unit.wheel_frame_decoder_fuzz PROPERTIES LABELS unit TIMEOUT 300)
endif()

adcs_add_gtest(wheel_emulator_test LABEL unit
  SOURCES simulated_wheel_test.cpp emulator_config_test.cpp
  LIBS adcs_wheel_emulator adcs_config)
target_compile_definitions(wheel_emulator_test PRIVATE ADCS_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")

# The wrapper itself (its user-mode Linux path, forced): env, cwd, output, exit status. One boot.
add_test(NAME vcan.with_vcan_wrapper
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_vcan_test.sh ${PROJECT_SOURCE_DIR}/deploy/vcan/with-vcan.sh)
set_tests_properties(vcan.with_vcan_wrapper PROPERTIES LABELS vcan TIMEOUT 120)

# The whole wheel chain through the launcher (deploy/hil run --wheels emulator) on vcan0: one boot;
# its recording's CAN channel played back (canplayer) and replayed into a bridge: a second boot.
# Needs plant_sim, controller, wheel_bridge, wheel_emulator, monitor, recorder, mcap_tool and
# can_replay_check built.
if(TARGET wheel_bridge AND TARGET plant_sim AND TARGET controller AND TARGET can_replay_check)
  add_test(NAME vcan.hil_wheel_chain
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_chain_vcan_test.sh
            ${PROJECT_SOURCE_DIR}/deploy/vcan/with-vcan.sh ${PROJECT_SOURCE_DIR}/deploy/hil
            $<TARGET_FILE_DIR:plant_sim> $<TARGET_FILE:can_replay_check>)
  set_tests_properties(vcan.hil_wheel_chain PROPERTIES LABELS vcan TIMEOUT 1200 RESOURCE_LOCK vcan0)
endif()

# DBC interop: deploy/can/adcs_wheels.dbc read by an outside parser (canmatrix) against the
# signal table (dbc_gen --json), then a candump capture of the real wheel_bridge and
# wheel_emulator (lockstep, vcan0, DDS domain 162) decoded from the DBC and compared frame by
# frame with the commands the bridge was sent and the telemetry it published. One boot.
if(TARGET wheel_bridge)
  add_executable(dbc_interop_driver dbc_interop_driver.cpp)
  target_link_libraries(dbc_interop_driver PRIVATE adcs_dds adcs_can_protocol adcs_rt CLI11::CLI11
    spdlog::spdlog nlohmann_json::nlohmann_json adcs_warnings)
  add_dependencies(dbc_interop_driver wheel_bridge wheel_emulator dbc_gen)
  add_test(NAME vcan.dbc_interop
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dbc_interop_vcan_test.sh
            ${PROJECT_SOURCE_DIR}/deploy/vcan/with-vcan.sh ${PROJECT_SOURCE_DIR}
            $<TARGET_FILE:wheel_bridge> $<TARGET_FILE:wheel_emulator> $<TARGET_FILE:dbc_gen>
            $<TARGET_FILE:dbc_interop_driver>)
  set_tests_properties(vcan.dbc_interop PROPERTIES LABELS vcan TIMEOUT 600 RESOURCE_LOCK vcan0)
endif()
