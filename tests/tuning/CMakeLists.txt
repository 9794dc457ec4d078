# Tests of controller/tuning/: the multi-start optimiser, the gain tuner, the paper table.
adcs_add_gtest(tuning_test LABEL unit
  SOURCES multi_start_test.cpp parameter_space_test.cpp gain_tuner_test.cpp paper_table_test.cpp
  LIBS adcs_tuning)
target_compile_definitions(tuning_test PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
