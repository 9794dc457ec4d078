# The wheel emulator: adcs_wheel_emulator (testable library) and the wheel_emulator process.
add_library(adcs_wheel_emulator STATIC simulated_wheel.cpp emulator_config.cpp wheel_emulator.cpp
  emulator_report.cpp)
target_include_directories(adcs_wheel_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(adcs_wheel_emulator
  PUBLIC adcs_can_protocol adcs_can adcs_wheel_profile
  PRIVATE adcs_common adcs_config fmt::fmt adcs_warnings)

add_executable(wheel_emulator main.cpp)
target_link_libraries(wheel_emulator PRIVATE adcs_wheel_emulator adcs_rt CLI11::CLI11 spdlog::spdlog
  adcs_warnings)
set_target_properties(wheel_emulator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
