# The wheel_bridge process: the bridge core between Fast DDS and SocketCAN.
add_library(adcs_wheel_bridge_node STATIC telemetry_sample.cpp bridge_node.cpp)
target_include_directories(adcs_wheel_bridge_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adcs_wheel_bridge_node PUBLIC adcs_dds adcs_wheel_bridge_core
                      PRIVATE adcs_warnings)

add_executable(wheel_bridge ${CMAKE_CURRENT_SOURCE_DIR}/../main.cpp)
target_link_libraries(wheel_bridge PRIVATE adcs_wheel_bridge_node adcs_warnings)
set_target_properties(wheel_bridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
