# adcs_rt: the skeleton every periodic loop shares (RT set-up, absolute-time sleep, timing
# statistics leaving the loop through a lock-free ring).
add_library(adcs_rt STATIC src/rt_setup.cpp src/cyclic_loop.cpp src/timing_stats.cpp
            src/loop_wakeup.cpp)
target_include_directories(adcs_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_rt PUBLIC adcs_common spdlog::spdlog Threads::Threads PRIVATE adcs_warnings)
