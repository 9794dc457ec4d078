# adcs_mcap: the MCAP container (record/replay files, issue #16), written from the public MCAP
# specification: Writer, Reader, the CAN frame payload, and mcap_tool (info, verify, candump).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(adcs_mcap STATIC src/records.cpp src/writer.cpp src/reader.cpp src/can_frame.cpp)
target_include_directories(adcs_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_mcap PRIVATE PkgConfig::ZSTD adcs_warnings)

add_executable(mcap_tool tools/mcap_tool.cpp)
target_link_libraries(mcap_tool PRIVATE adcs_mcap adcs_warnings)
set_target_properties(mcap_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
