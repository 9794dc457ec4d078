adcs_add_gtest(adcs_plant_unit_tests LABEL unit
  SOURCES rigid_body_plant_test.cpp disturbance_test.cpp scenario_test.cpp metrics_test.cpp
    scenario_plant_measured_wheels_test.cpp sensor_fault_test.cpp
  LIBS adcs_plant adcs_test_alloc)
target_compile_definitions(adcs_plant_unit_tests PRIVATE
  ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
