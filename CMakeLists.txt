cmake_minimum_required(VERSION 3.25)
project(vtol_svf VERSION 0.1.0 LANGUAGES CXX)

# Build options and the one-library-per-folder helper.
include(cmake/options.cmake)
include(cmake/fsvf.cmake)
include(cmake/dependencies.cmake)

enable_testing()
include(CTest)

# Order follows the dependency graph: common <- link, vehicle_sim, flight_sw <- apps/tests.
add_subdirectory(tests)   # catch main first; cross-module tests are added at the end
add_subdirectory(common)
add_subdirectory(common/mat)   # MAT v5 export of run logs (libmatio)
add_subdirectory(link)
if(NOT FSVF_FLIGHT_SIDE_ONLY)  # the target build (cmake/toolchains, docs/target.md): flight side only
  add_subdirectory(vehicle_sim)
endif()
add_subdirectory(flight_sw)
if(NOT FSVF_FLIGHT_SIDE_ONLY)
  add_subdirectory(facility)   # the top floor: composes vehicle_sim and flight_sw
endif()
add_subdirectory(flight_sw/app)    # the flight_sw process (SVF)
if(NOT FSVF_FLIGHT_SIDE_ONLY)
  add_subdirectory(tests/integration)
  add_subdirectory(tests/equivalence)  # FES vs SVF
  add_subdirectory(tests/campaign_report)  # campaign report, browser check, Slurm / GNU parallel samples
  add_subdirectory(tests/cli)  # the exit-code contract of every executable (docs/exit_codes.md)
endif()
add_subdirectory(tests/target)  # the arm64 target: pty termios test; cross-ISA equivalence (host build)
fsvf_check_module_includes()   # LAST line: module include check and dependency table (cmake/fsvf.cmake)
