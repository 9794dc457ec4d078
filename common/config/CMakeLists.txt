# adcs_config: loading YAML files with errors that name the file, the key and what was expected.
add_library(adcs_config src/yaml_reader.cpp src/scenario_reference.cpp)
target_include_directories(adcs_config PUBLIC include)
target_link_libraries(adcs_config PUBLIC adcs_common yaml-cpp PRIVATE adcs_warnings)
