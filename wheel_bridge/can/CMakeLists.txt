# adcs_can: SocketCAN CAN_RAW access (free syscall functions, CanSocket RAII owner).
add_library(adcs_can STATIC can_io.cpp can_socket.cpp)
target_include_directories(adcs_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(adcs_can PUBLIC adcs_rt PRIVATE adcs_warnings)
