# adcs_common: conventions shared by every process (quaternions, invariants).
add_library(adcs_common INTERFACE)
target_include_directories(adcs_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcs_common INTERFACE Eigen3::Eigen)

# Each sub-library of common/ (config loading, RT loop, DDS set-up, ...) has its own folder.
file(GLOB _common_parts LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(part ${_common_parts})
  if(IS_DIRECTORY ${part} AND EXISTS ${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
