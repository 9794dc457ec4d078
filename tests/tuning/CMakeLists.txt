# Tests of controller/tuning/: the multi-start optimiser, the gain tuner, the paper table.
adcs_add_gtest(tuning_test LABEL unit
  SOURCES multi_start_test.cpp parameter_space_test.cpp gain_tuner_test.cpp paper_table_test.cpp
  LIBS adcs_tuning)
target_compile_definitions(tuning_test PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A preset without a file is an error, not a skipped row. no_tsan: the tsan preset does not
# build adcs_paper_report.
add_test(NAME unit.paper_report_missing_preset
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_report_missing_preset_test.sh
                 $<TARGET_FILE:adcs_paper_report> ${PROJECT_SOURCE_DIR})
set_tests_properties(unit.paper_report_missing_preset PROPERTIES LABELS "unit;no_tsan" TIMEOUT 60)
