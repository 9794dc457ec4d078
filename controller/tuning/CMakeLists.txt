# adcs_tuning: eq. (30) gain tuning (multi-start NLopt Nelder-Mead) and the paper-reproduction
# table generator; the adcs_tune and adcs_paper_report tools.
add_library(adcs_tuning
  src/parameter_space.cpp
  src/multi_start.cpp
  src/gain_tuner.cpp
  src/paper_values.cpp
  src/paper_table.cpp)
target_include_directories(adcs_tuning PUBLIC include)
target_link_libraries(adcs_tuning PUBLIC adcs_offline PRIVATE NLopt::nlopt adcs_config yaml-cpp
  Threads::Threads adcs_warnings)

add_executable(adcs_tune src/tune_main.cpp)
target_link_libraries(adcs_tune PRIVATE adcs_tuning CLI11::CLI11 spdlog::spdlog adcs_warnings)
add_executable(adcs_paper_report src/paper_report_main.cpp)
target_link_libraries(adcs_paper_report PRIVATE adcs_tuning CLI11::CLI11 spdlog::spdlog
  adcs_warnings)
set_target_properties(adcs_tune adcs_paper_report PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
