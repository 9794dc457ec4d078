# adcs_wheel_bridge_core: the bridge without DDS (watchdog, command frames, telemetry, bus faults).
add_library(adcs_wheel_bridge_core STATIC
  command_watchdog.cpp bus_fault_monitor.cpp telemetry_receiver.cpp command_encoder.cpp
  bridge_core.cpp)
target_include_directories(adcs_wheel_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(adcs_wheel_bridge_core
  PUBLIC adcs_can_protocol adcs_can adcs_wheel_profile
  PRIVATE adcs_common adcs_warnings)
