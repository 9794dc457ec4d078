# The monitor: a library of streaming statistics (fixed memory) and DDS listening, the
# `monitor` process, and two tools for tests and latency campaigns (a known-pattern publisher
# and a latency probe built on common/rt's loop).
if(NOT ADCS_BUILD_RIG)
  return()
endif()

# Statistics without DDS (histograms, sequence gaps, topic/process/end-to-end stats, reports).
add_library(adcs_monitor_stats STATIC
  src/log_histogram.cpp src/sequence_tracker.cpp src/topic_stats.cpp src/end_to_end.cpp
  src/bus_view.cpp src/clock_plan.cpp src/loop_clocks.cpp src/process_stats.cpp src/monitor_stats.cpp src/constellation_stats.cpp src/report_json.cpp src/summary_screen.cpp)
target_include_directories(adcs_monitor_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_monitor_stats PUBLIC adcs_idl_names nlohmann_json::nlohmann_json
                      PRIVATE adcs_common adcs_warnings)

# The DDS side and the statistics thread.
add_library(adcs_monitor STATIC src/monitor_node.cpp src/monitor_runner.cpp src/pattern_source.cpp
  src/probe_loop.cpp)
target_include_directories(adcs_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_monitor PUBLIC adcs_monitor_stats adcs_dds adcs_idl adcs_rt spdlog::spdlog
                      PRIVATE adcs_warnings)

add_executable(monitor src/main.cpp)
target_link_libraries(monitor PRIVATE adcs_monitor CLI11::CLI11 adcs_warnings)

add_executable(pattern_publisher tools/pattern_publisher.cpp)
target_link_libraries(pattern_publisher PRIVATE adcs_monitor CLI11::CLI11 adcs_warnings)

add_executable(latency_probe tools/latency_probe.cpp)
target_link_libraries(latency_probe PRIVATE adcs_monitor CLI11::CLI11 adcs_warnings)

set_target_properties(monitor pattern_publisher latency_probe PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_subdirectory(recorder)
