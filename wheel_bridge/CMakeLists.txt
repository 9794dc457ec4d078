# wheel_bridge: the wheel CAN protocol, SocketCAN access, the bridge core, the wheel emulator.

# Pure protocol: signal table, codecs, counters, CRC, DBC text. No bus.
add_library(adcs_can_protocol STATIC
  protocol/signal_codec.cpp
  protocol/codec.cpp
  protocol/counter_tracker.cpp
  protocol/dbc.cpp
  protocol/bus_load.cpp)
target_include_directories(adcs_can_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_can_protocol PUBLIC adcs_common PRIVATE fmt::fmt adcs_warnings)

add_executable(dbc_gen tools/dbc_gen.cpp)
target_link_libraries(dbc_gen PRIVATE adcs_can_protocol CLI11::CLI11 spdlog::spdlog fmt::fmt
  nlohmann_json::nlohmann_json adcs_warnings)
set_target_properties(dbc_gen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

foreach(part can profile core emulator bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# The DDS process (needs Fast DDS and the rig's topic types).
if(ADCS_BUILD_RIG AND TARGET adcs_dds)
  add_subdirectory(node)
endif()
