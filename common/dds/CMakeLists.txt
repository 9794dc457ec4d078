# adcs_dds: Fast DDS set-up shared by every rig process: the QoS file, one RAII participant,
# typed writers/readers with counting listeners, a lock-free latest-sample slot, the
# validation of incoming samples, the node harness (loop, supervisor, stats file, exit
# codes) every rig process runs on, and the checks of the DDS Security files (OpenSSL's libcrypto,
# which Fast DDS's security plugins use too).
if(NOT ADCS_BUILD_RIG)
  return()
endif()
add_library(adcs_dds STATIC src/qos_file.cpp src/participant.cpp src/sample_check.cpp
  src/rig_options.cpp src/timing_reporter.cpp src/received.cpp src/node_harness.cpp
  src/exit_codes.cpp src/security_files.cpp)
find_package(OpenSSL REQUIRED)
target_include_directories(adcs_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_dds PUBLIC adcs_idl adcs_rt adcs_common spdlog::spdlog fastrtps
                      CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE OpenSSL::Crypto adcs_warnings)
