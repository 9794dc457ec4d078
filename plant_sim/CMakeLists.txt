# adcs_plant: the satellite with its reaction wheels, scenarios, metrics (shared by every tool).
add_library(adcs_plant
  src/rigid_body_plant.cpp
  src/disturbance.cpp
  src/scenario.cpp
  src/sensor_fault.cpp
  src/scenario_plant.cpp
  src/metrics.cpp
  src/trajectory_csv.cpp)
target_include_directories(adcs_plant PUBLIC include)
target_link_libraries(adcs_plant PUBLIC adcs_common adcs_config nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt adcs_warnings)

# adcs_offline: the closed loop in one process (plant + law), and the adcs_sim tool.
add_library(adcs_offline offline/closed_loop.cpp)
target_include_directories(adcs_offline PUBLIC offline/include)
target_link_libraries(adcs_offline PUBLIC adcs_plant adcs_control PRIVATE adcs_warnings)

add_executable(adcs_sim offline/sim_main.cpp)
target_link_libraries(adcs_sim PRIVATE adcs_offline CLI11::CLI11 spdlog::spdlog adcs_warnings)
set_target_properties(adcs_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The plant_sim process (DDS); its own folder.
if(ADCS_BUILD_RIG AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
if(ADCS_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  file(GLOB _plant_benches ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  if(_plant_benches)
    add_executable(adcs_plant_bench ${_plant_benches})
    target_link_libraries(adcs_plant_bench PRIVATE adcs_offline benchmark::benchmark_main adcs_warnings)
    target_compile_definitions(adcs_plant_bench PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_target_properties(adcs_plant_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  endif()
endif()
