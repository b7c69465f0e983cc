# The arm64 target (docs/target.md).
# 1. The serial transport with the termios settings a real port gets, read back through a pty: built
#    in every build (host, and arm64 where it runs under qemu-aarch64).
fsvf_add_test(serial_termios_test SOURCES serial_termios_test.cpp DEPS fsvf_link LABELS "target;link")
# The floating-point contract (-ffp-contract=off) in effect on this ISA: fails on arm64 without it.
fsvf_add_test(fp_contract_test SOURCES fp_contract_test.cpp DEPS LABELS "target")

# 2. Cross-ISA equivalence (host build only, and only when an arm64 build exists: a machine without
#    the sysroot still passes scripts/test): the x86-64 FES against vehicle_sim (host) + flight_sw
#    (arm64 under qemu-aarch64-static) over a pty pair in lockstep. .ci/run sets FSVF_ARM64_BUILD_DIR.
set(FSVF_ARM64_BUILD_DIR "" CACHE PATH "arm64 build folder (cmake --preset arm64): enables the arm64 equivalence tests")
if(NOT FSVF_FLIGHT_SIDE_ONLY AND FSVF_ARM64_BUILD_DIR)
  if(NOT EXISTS "${FSVF_ARM64_BUILD_DIR}/CMakeCache.txt")
    message(FATAL_ERROR "FSVF_ARM64_BUILD_DIR='${FSVF_ARM64_BUILD_DIR}' is not a configured build (cmake --preset arm64)")
  endif()
  set(_port 47600)
  foreach(m IN ITEMS fig9a_nominal_3d fig9b_retarget fig9c_retarget_engine_fault fig9d_wind_gust)
    add_test(NAME equivalence:arm64:${m}:lockstep_pty
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/equivalence_arm64.sh ${CMAKE_BINARY_DIR}/bin
                     ${FSVF_ARM64_BUILD_DIR} config/missions/${m}.yaml ${_port}
                     ${CMAKE_BINARY_DIR}/equivalence_arm64/${m}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    # Emulated: ~N x slower than native (docs/target.md has the measured times).
    set_tests_properties(equivalence:arm64:${m}:lockstep_pty PROPERTIES
                         LABELS "arm64;equivalence;svf" TIMEOUT 1500)
    math(EXPR _port "${_port} + 2")
  endforeach()
endif()
