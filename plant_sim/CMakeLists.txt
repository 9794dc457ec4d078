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

# plant_sim/ imports nothing from controller/: the closed loop of a law around this plant
# (adcs_offline, adcs_sim, the tuner) lives in controller/.

# The plant_sim process (DDS); its own folder.
if(ADCS_BUILD_RIG AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
  add_subdirectory(replay)
endif()
