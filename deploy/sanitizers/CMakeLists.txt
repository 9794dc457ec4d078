# The sanitizer builds' own pieces (added last by adcs_sanitizers_finalize(), cmake/Sanitizers.cmake).

# Labels for the tests that cannot run meaningfully under a sanitizer (test_labels.cmake says
# which and why). This directory's tests file is read after every other one, so the script
# sees every test, the discovered GoogleTest cases included.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/test_labels.cmake)

# TSan: the Fast DDS mutexes locked with pthread_mutex_clocklock, made visible to TSan
# (tsan_mutex_clocklock.cpp), in every executable of the build.
if(ADCS_SANITIZE_THREAD)
  add_library(adcs_tsan_mutex_clocklock OBJECT tsan_mutex_clocklock.cpp)
  _adcs_executables(${PROJECT_SOURCE_DIR} executables)
  foreach(t ${executables})
    target_link_libraries(${t} PRIVATE adcs_tsan_mutex_clocklock)
  endforeach()
endif()

if(NOT ADCS_SANITIZE OR NOT ADCS_BUILD_RIG)
  return()
endif()

# ASan: the suppression of Fast DDS's one mismatched delete (asan_fastdds_statistics_delete.cpp
# says which and why), linked into every executable of the build.
add_library(adcs_asan_fastdds_statistics_delete OBJECT asan_fastdds_statistics_delete.cpp)
target_link_libraries(adcs_asan_fastdds_statistics_delete PUBLIC ${CMAKE_DL_LIBS})

add_executable(adcs_asan_suppression_test asan_suppression_test.cpp)
target_link_libraries(adcs_asan_suppression_test PRIVATE adcs_dds adcs_asan_fastdds_statistics_delete)
# In bin/ like the rig processes: adcs_dds finds deploy/qos/adcs_qos.xml from there.
set_target_properties(adcs_asan_suppression_test PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

_adcs_executables(${PROJECT_SOURCE_DIR} executables)
foreach(t ${executables})
  target_link_libraries(${t} PRIVATE adcs_asan_fastdds_statistics_delete)
endforeach()

# It hides that delete and nothing else: Fast DDS deleting readers and writers is quiet, a size
# mismatch in this project's code is still reported.
add_test(NAME unit.asan_fastdds_endpoint_delete_is_suppressed
         COMMAND adcs_asan_suppression_test endpoints)
set_tests_properties(unit.asan_fastdds_endpoint_delete_is_suppressed PROPERTIES
                     LABELS unit TIMEOUT 60 FAIL_REGULAR_EXPRESSION "Sanitizer"
                     PASS_REGULAR_EXPRESSION "endpoints created and deleted")
add_test(NAME unit.asan_other_size_mismatch_is_reported COMMAND adcs_asan_suppression_test mismatch)
set_tests_properties(unit.asan_other_size_mismatch_is_reported PROPERTIES
                     LABELS unit TIMEOUT 60 PASS_REGULAR_EXPRESSION "new-delete-type-mismatch")
