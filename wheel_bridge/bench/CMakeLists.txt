# Google Benchmark: codec cost per frame, bridge cycle cost; prints the bus load table first.
if(ADCS_BUILD_BENCHMARKS)
  add_executable(wheel_codec_bench codec_bench.cpp)
  target_link_libraries(wheel_codec_bench PRIVATE adcs_wheel_bridge_core benchmark::benchmark
    fmt::fmt adcs_warnings)
  set_target_properties(wheel_codec_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
