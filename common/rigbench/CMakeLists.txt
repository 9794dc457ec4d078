# Baselines for deploy/bench/rig-bench.sh: a bare Fast DDS ping-pong of the rig's payload and a
# raw UDP ping-pong, so the rig's loop round trip can be read as a ratio on the same machine.
if(NOT ADCS_BUILD_RIG)
  return()
endif()
add_executable(adcs_dds_pingpong dds_pingpong.cpp)
target_link_libraries(adcs_dds_pingpong PRIVATE adcs_dds CLI11::CLI11 adcs_warnings)
add_executable(adcs_udp_pingpong udp_pingpong.cpp)
target_link_libraries(adcs_udp_pingpong PRIVATE adcs_rt CLI11::CLI11 nlohmann_json::nlohmann_json
                      adcs_warnings)
set_target_properties(adcs_dds_pingpong adcs_udp_pingpong PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
