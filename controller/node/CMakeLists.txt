# The controller process: the law of adcs_control in an RT loop, closing the loop over Fast DDS.
add_library(adcs_controller_node STATIC sensor_inputs.cpp lockstep_input.cpp controller_node.cpp
            multisat_controller_node.cpp)
target_include_directories(adcs_controller_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adcs_controller_node PUBLIC adcs_dds adcs_control adcs_config adcs_recorder
                      PRIVATE adcs_warnings)

add_executable(controller ${CMAKE_CURRENT_SOURCE_DIR}/../main.cpp)
target_link_libraries(controller PRIVATE adcs_controller_node adcs_monitor adcs_warnings)
set_target_properties(controller PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
