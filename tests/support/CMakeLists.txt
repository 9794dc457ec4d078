# adcs_test_alloc: replaces operator new, malloc & co. and pthread_mutex_lock in a test binary
# to count allocations and locks per thread (allocation_counter.h).
add_library(adcs_test_alloc STATIC allocation_counter.cpp)
target_include_directories(adcs_test_alloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adcs_test_alloc PRIVATE adcs_warnings)

# adcs_test_eventually: the tests' one poll-until helper (eventually.h).
add_library(adcs_test_eventually INTERFACE)
target_include_directories(adcs_test_eventually INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
