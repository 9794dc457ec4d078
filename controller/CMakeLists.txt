# adcs_control: the paper's sliding-mode laws and their fractional operators, free of middleware.
file(GLOB _fractional_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/fractional/*.cpp)
add_library(adcs_control
  src/sliding_mode.cpp
  src/controller_config.cpp
  src/law_registry.cpp
  src/laws/pd_smc.cpp
  src/laws/pd_smc_modified.cpp
  src/laws/pd_beta_smc.cpp
  src/laws/pd_beta_smc_modified.cpp
  ${_fractional_sources})
target_include_directories(adcs_control PUBLIC include)
target_link_libraries(adcs_control PUBLIC adcs_common adcs_config PRIVATE adcs_warnings)

foreach(tool_source IN ITEMS tools/fractional_error_table.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool_source})
    get_filename_component(tool ${tool_source} NAME_WE)
    add_executable(${tool} ${tool_source})
    target_link_libraries(${tool} PRIVATE adcs_control adcs_warnings)
    set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  endif()
endforeach()

# adcs_offline: a law closed around the plant model in one process (adcs_plant, from plant_sim/;
# the one direction of import between the two parts), the adcs_sim tool and its benchmark.
add_library(adcs_offline offline/closed_loop.cpp)
target_include_directories(adcs_offline PUBLIC offline/include)
target_link_libraries(adcs_offline PUBLIC adcs_plant adcs_control PRIVATE adcs_warnings)

add_executable(adcs_sim offline/sim_main.cpp)
target_link_libraries(adcs_sim PRIVATE adcs_offline CLI11::CLI11 spdlog::spdlog adcs_warnings)
set_target_properties(adcs_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(ADCS_BUILD_BENCHMARKS)
  add_executable(adcs_offline_bench offline/bench/closed_loop_bench.cpp)
  target_link_libraries(adcs_offline_bench PRIVATE adcs_offline benchmark::benchmark_main adcs_warnings)
  target_compile_definitions(adcs_offline_bench PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(adcs_offline_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

# The controller process (DDS) and the tuner, each in its own folder.
if(ADCS_BUILD_RIG AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
option(ADCS_BUILD_TUNING "Build the gain tuner and the paper report" ON)
if(ADCS_BUILD_TUNING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tuning/CMakeLists.txt)
  add_subdirectory(tuning)
endif()
if(ADCS_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  file(GLOB _control_benches ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  if(_control_benches)
    add_executable(adcs_control_bench ${_control_benches})
    target_link_libraries(adcs_control_bench PRIVATE adcs_control benchmark::benchmark_main adcs_warnings)
    set_target_properties(adcs_control_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  endif()
endif()
