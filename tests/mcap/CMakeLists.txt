adcs_add_gtest(mcap_test LABEL unit SOURCES mcap_test.cpp LIBS adcs_mcap)

# @mcap/core (the reference TypeScript reader) reads what mcap_tool selftest-write writes, with
# zstd and without; skipped (77) when tests/mcap/outside/node_modules is not installed
# (deploy/install-deps.sh installs it).
foreach(compression zstd none)
  add_test(NAME mcap.outside_${compression}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outside/run_check.sh $<TARGET_FILE:mcap_tool>
                   ${compression})
  set_tests_properties(mcap.outside_${compression} PROPERTIES LABELS unit SKIP_RETURN_CODE 77
                       TIMEOUT 60)
endforeach()
