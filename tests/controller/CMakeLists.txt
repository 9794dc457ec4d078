# The fractional operators' and the laws' unit tests.
file(GLOB _fractional_tests ${CMAKE_CURRENT_SOURCE_DIR}/fractional_*_test.cpp)
adcs_add_gtest(adcs_controller_unit_tests LABEL unit
  SOURCES ${_fractional_tests} sliding_mode_test.cpp controller_config_test.cpp
          law_registry_test.cpp
  LIBS adcs_control adcs_test_alloc)
target_compile_definitions(adcs_controller_unit_tests PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Whole 200 s closed-loop runs of every preset: slow under the sanitizers, so labelled slow too.
adcs_add_gtest(adcs_closed_loop_tests LABEL unit LABELS slow
  SOURCES closed_loop_convergence_test.cpp reaching_time_test.cpp caputo_residual_test.cpp
          law_allocation_test.cpp
  LIBS adcs_offline adcs_test_alloc)
target_compile_definitions(adcs_closed_loop_tests PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
