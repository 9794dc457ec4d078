# adcs_link_emulator: delay, jitter, duplication and reordering on one link of a namespaced rig,
# in user space (this kernel has no sch_netem). deploy/rigs/README.md, "Network faults".
add_library(adcs_linkemu STATIC delay_line.cpp frame_checksum.cpp)
target_include_directories(adcs_linkemu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_linkemu PRIVATE adcs_warnings)
add_executable(adcs_link_emulator main.cpp)
target_link_libraries(adcs_link_emulator PRIVATE adcs_linkemu adcs_rt CLI11::CLI11
                      nlohmann_json::nlohmann_json adcs_common adcs_warnings Threads::Threads)
set_target_properties(adcs_link_emulator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
