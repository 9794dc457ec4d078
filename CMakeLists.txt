cmake_minimum_required(VERSION 3.25)
project(adcs-hil VERSION 0.1.0 LANGUAGES CXX)

# adcs-hil: a real-time, distributed hardware-in-the-loop testbed for satellite attitude control.
# Each top-level folder is one part of the rig; each adds its own targets.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(ADCS_BUILD_RIG "Build the DDS processes (needs Fast DDS)" ON)
option(ADCS_BUILD_BENCHMARKS "Build the benchmark programs (Google Benchmark targets, the rig's ping-pong and key-filter baselines)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
if(ADCS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(ADCS_BUILD_RIG)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
endif()

# Warnings for the project's own code only (targets call adcs_warnings()).
add_library(adcs_warnings INTERFACE)
target_compile_options(adcs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)

# ADCS_SANITIZE (ASan + UBSan) and ADCS_SANITIZE_THREAD (TSan): cmake/Sanitizers.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/Sanitizers.cmake)

enable_testing()
include(GoogleTest)

# The rig, folder by folder. A folder joins the build when it has a CMakeLists.txt.
foreach(part common idl plant_sim controller wheel_bridge monitor tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
adcs_sanitizers_finalize()
