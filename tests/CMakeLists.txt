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
  set(labels ${ARG_LABEL} ${ARG_LABELS})
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${ARG_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(support)
file(GLOB _test_parts LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(part ${_test_parts})
  if(IS_DIRECTORY ${part} AND EXISTS ${part}/CMakeLists.txt AND NOT part MATCHES "/support$")
    add_subdirectory(${part})
  endif()
endforeach()
