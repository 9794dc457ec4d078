# Baselines for deploy/bench/rig-bench.sh: a bare Fast DDS ping-pong of the rig's payload and a
# raw UDP ping-pong, so the rig's loop round trip can be read as a ratio on the same machine.
# Benchmark programs only (no test runs them): left out of the sanitizer builds
# (ADCS_BUILD_BENCHMARKS OFF there), which they only made longer.
if(NOT ADCS_BUILD_RIG OR NOT ADCS_BUILD_BENCHMARKS)
  return()
endif()
add_executable(adcs_dds_pingpong dds_pingpong.cpp)
target_link_libraries(adcs_dds_pingpong PRIVATE adcs_dds CLI11::CLI11 adcs_warnings)
add_executable(adcs_udp_pingpong udp_pingpong.cpp)
target_link_libraries(adcs_udp_pingpong PRIVATE adcs_rt CLI11::CLI11 nlohmann_json::nlohmann_json
                      adcs_warnings)
set_target_properties(adcs_dds_pingpong adcs_udp_pingpong PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# deploy/bench/key-filter.sh: a keyed reader's cost, plain key check or ContentFilteredTopic.
# Fast DDS's DDS-SQL filter needs the type's TypeObject, which the rig's types (adcs_idl) are
# generated without: the bench registers one for Attitude, made here with -typeobject (only the
# TypeObject sources are compiled; the type itself is adcs_idl's).
# common/ is configured before idl/, which finds fastddsgen: on a fresh configure this is the first.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(_typeobject_dir ${CMAKE_CURRENT_BINARY_DIR}/typeobject)
set(_typeobject_sources)
foreach(name stamp attitude)
  add_custom_command(
    OUTPUT ${_typeobject_dir}/${name}TypeObject.cxx ${_typeobject_dir}/${name}TypeObject.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_typeobject_dir}
    COMMAND ${FASTDDSGEN} -typeobject -replace -d ${_typeobject_dir} -I ${PROJECT_SOURCE_DIR}/idl
            ${PROJECT_SOURCE_DIR}/idl/${name}.idl
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/${name}.idl ${PROJECT_SOURCE_DIR}/idl/stamp.idl
    COMMENT "fastddsgen -typeobject ${name}.idl"
    VERBATIM)
  list(APPEND _typeobject_sources ${_typeobject_dir}/${name}TypeObject.cxx)
endforeach()
add_library(adcs_bench_typeobject STATIC ${_typeobject_sources})
target_include_directories(adcs_bench_typeobject SYSTEM PUBLIC ${_typeobject_dir})
target_link_libraries(adcs_bench_typeobject PUBLIC fastrtps fastcdr)
add_executable(adcs_key_filter_bench key_filter_bench.cpp)
target_link_libraries(adcs_key_filter_bench PRIVATE adcs_dds adcs_bench_typeobject CLI11::CLI11
                      adcs_warnings)
set_target_properties(adcs_key_filter_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
