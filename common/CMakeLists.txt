configure_file(version.cpp.in ${CMAKE_BINARY_DIR}/generated/version.cpp @ONLY)
fsvf_add_library(fsvf_common
  SOURCES
    ${CMAKE_BINARY_DIR}/generated/version.cpp
    math/rotation.cpp
    config/config_node.cpp
    config/resolved_config.cpp
    time/monotonic_clock.cpp
  DEPS Eigen3::Eigen yaml-cpp::yaml-cpp)

fsvf_add_test(common_test
  SOURCES
    math/rotation_test.cpp
    config/config_node_test.cpp
    config/overrides_test.cpp
    config/resolved_config_test.cpp
  DEPS fsvf_common)

# Vehicle and mission parameter structs and their YAML loaders.
add_subdirectory(params)
# The run record (summary.json) both processes and the facility write and read.
add_subdirectory(run)
