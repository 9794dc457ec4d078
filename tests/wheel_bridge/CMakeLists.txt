# Tests of wheel_bridge/. Unit tests run anywhere; vcan tests run through
# deploy/vcan/with-vcan.sh (host vcan0, or a user-mode Linux guest), one boot per binary.

adcs_add_gtest(wheel_protocol_test LABEL unit
  SOURCES crc8_test.cpp codec_test.cpp counter_tracker_test.cpp dbc_test.cpp
  LIBS adcs_can_protocol)
target_compile_definitions(wheel_protocol_test PRIVATE
  ADCS_WHEELS_DBC_PATH="${PROJECT_SOURCE_DIR}/deploy/can/adcs_wheels.dbc")

adcs_add_gtest(wheel_bridge_core_test LABEL unit
  SOURCES command_watchdog_test.cpp bus_fault_monitor_test.cpp telemetry_receiver_test.cpp
          bridge_core_test.cpp wheel_profile_test.cpp
  LIBS adcs_wheel_bridge_core)
target_compile_definitions(wheel_bridge_core_test PRIVATE ADCS_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
