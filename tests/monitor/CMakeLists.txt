# Monitor tests (label monitor): statistics against exact references, bounded memory over a
# long synthetic stream, and the monitor against a real Fast DDS publisher with a known pattern
# (loopback only; one DDS domain per test, 61..69 and 75..77, to avoid cross-talk).
if(NOT ADCS_BUILD_RIG)
  return()
endif()
adcs_add_gtest(adcs_monitor_stats_tests LABEL monitor
  SOURCES log_histogram_test.cpp sequence_tracker_test.cpp monitor_stats_test.cpp
          end_to_end_test.cpp bus_view_test.cpp loop_clocks_test.cpp constellation_stats_test.cpp
  LIBS adcs_monitor_stats adcs_test_alloc)
adcs_add_gtest(adcs_monitor_dds_tests LABEL monitor
  SOURCES monitor_dds_test.cpp
  LIBS adcs_monitor)
target_compile_definitions(adcs_monitor_dds_tests PRIVATE ADCS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
adcs_add_gtest(adcs_monitor_satellites_dds_tests LABEL monitor
  SOURCES monitor_satellites_dds_test.cpp
  LIBS adcs_monitor)
target_compile_definitions(adcs_monitor_satellites_dds_tests PRIVATE ADCS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
# The recorder library (monitor/recorder) against a real writer on DDS domain 79.
adcs_add_gtest(adcs_recorder_tests LABEL monitor
  SOURCES recorder_test.cpp
  LIBS adcs_recorder)
target_compile_definitions(adcs_recorder_tests PRIVATE ADCS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
