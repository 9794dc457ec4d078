# The plant_sim process: the scenario's plant, publishing sensors and applying commands over Fast DDS.
add_library(adcs_plant_node STATIC sensor_output.cpp measured_wheels.cpp plant_node.cpp
            multisat_plant_node.cpp)
target_include_directories(adcs_plant_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adcs_plant_node PUBLIC adcs_dds adcs_plant PRIVATE adcs_warnings)

add_executable(plant_sim ${CMAKE_CURRENT_SOURCE_DIR}/../main.cpp)
target_link_libraries(plant_sim PRIVATE adcs_plant_node adcs_warnings)
set_target_properties(plant_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
