# adcs_replay: the plant's part of a lockstep run played from a recording (deploy/hil replay).
add_library(adcs_replay_recording STATIC recording.cpp)
target_include_directories(adcs_replay_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adcs_replay_recording PUBLIC adcs_idl PRIVATE adcs_mcap adcs_warnings)

add_executable(adcs_replay replay_main.cpp)
target_link_libraries(adcs_replay PRIVATE adcs_replay_recording adcs_dds fmt::fmt
  nlohmann_json::nlohmann_json adcs_warnings)
set_target_properties(adcs_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
