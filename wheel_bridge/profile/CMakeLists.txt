# adcs_wheel_profile: wheel profiles selected by a YAML file in deploy/wheels/.
add_library(adcs_wheel_profile STATIC wheel_profile.cpp)
target_include_directories(adcs_wheel_profile PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(adcs_wheel_profile PUBLIC adcs_config PRIVATE adcs_can_protocol adcs_warnings)
