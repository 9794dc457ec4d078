# Tests mirror the source folders. Each subfolder with a CMakeLists.txt joins.
# adcs_add_gtest(name LABEL label SOURCES ... LIBS ...): one GoogleTest binary, every test in it
# carrying the ctest label (unit, rig, vcan, monitor).
# Extra LABELS (e.g. slow: left out of the sanitizer run) may follow.
function(adcs_add_gtest name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock adcs_warnings)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
  # Extra labels cannot go through gtest_discover_tests' PROPERTIES (its generated script splits
  # a list value: LABELS "unit;slow" became LABELS unit and a property named slow). A ctest
  # include file read after the discovered tests sets them on ${name}_TESTS, the list of names
  # that discovery defines.
  if(ARG_LABELS)
    set(labels ${ARG_LABEL} ${ARG_LABELS})
    set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${script} "if(DEFINED ${name}_TESTS)\n"
                         "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\n"
                         "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
  endif()
endfunction()

add_subdirectory(support)
# Tests of a part that is switched off are left out with it.
set(_needs_rig rig monitor soak faults netns dds replay)
set(_needs_tuning tuning)
file(GLOB _test_parts LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(part ${_test_parts})
  get_filename_component(name ${part} NAME)
  if(name IN_LIST _needs_rig AND NOT ADCS_BUILD_RIG)
    continue()
  endif()
  if(name IN_LIST _needs_tuning AND NOT ADCS_BUILD_TUNING)
    continue()
  endif()
  if(IS_DIRECTORY ${part} AND EXISTS ${part}/CMakeLists.txt AND NOT name STREQUAL "support")
    add_subdirectory(${part})
  endif()
endforeach()
