# All dependencies come from Debian 12 packages (scripts/setup installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(LAPACK REQUIRED IMPORTED_TARGET lapack)  # dense stage blocks of the KKT solver
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)    # MAT v5 export of the logs (common/mat)
if(NOT FSVF_FLIGHT_SIDE_ONLY)  # vehicle_sim only (not in the target's sysroot)
  find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial)
endif()

# yaml-cpp 0.7 in Debian exports 'yaml-cpp' without a namespace.
if(TARGET yaml-cpp AND NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()
