cmake_minimum_required(VERSION 3.25)
project(vtol_svf VERSION 0.1.0 LANGUAGES CXX)

# Build options and the one-library-per-folder helper.
include(cmake/options.cmake)
include(cmake/fsvf.cmake)
include(cmake/dependencies.cmake)

enable_testing()
include(CTest)
include(Catch)

# Order follows the dependency graph: common <- link, vehicle_sim, flight_sw <- apps/tests.
add_subdirectory(tests)   # catch main first; cross-module tests are added at the end
add_subdirectory(common)
add_subdirectory(common/mat)   # MAT v5 export of run logs (libmatio)
add_subdirectory(link)
add_subdirectory(vehicle_sim)
add_subdirectory(flight_sw)
add_subdirectory(facility)   # the top floor: composes vehicle_sim and flight_sw
add_subdirectory(flight_sw/app)    # the flight_sw process (SVF)
add_subdirectory(tests/integration)
add_subdirectory(tests/equivalence)  # FES vs SVF
add_subdirectory(tests/campaign_report)  # campaign report, browser check, Slurm / GNU parallel samples
fsvf_check_module_includes()   # LAST line: module include check and dependency table (cmake/fsvf.cmake)
