# Compiler options for the project's own code (third-party headers are SYSTEM includes).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Every executable lands in build/bin, libraries in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Reproducible floating point: no fast-math, no contraction (FES and SVF must agree bit for bit).
set(FSVF_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Werror)
# -ffp-contract=off matters most across ISAs: GCC fuses a*b+c into FMA by default on arm64 (baseline
# there) and cannot on baseline x86-64, so the same source would round differently (docs/target.md).
set(FSVF_FP_FLAGS -ffp-contract=off -fno-fast-math)

# The target build (arm64 cross build): the flight software side only (common, link, flight_sw and
# their tests); vehicle_sim, the facility and the two-process tests stay on the host.
if(CMAKE_CROSSCOMPILING)
  set(_fsvf_flight_side_default ON)
else()
  set(_fsvf_flight_side_default OFF)
endif()
option(FSVF_FLIGHT_SIDE_ONLY "Build only the flight-software side (the target build)" ${_fsvf_flight_side_default})

option(FSVF_SANITIZE "Sanitizers: '', 'address,undefined' or 'thread'" "")
set(FSVF_SANITIZE "" CACHE STRING "Sanitizers: '', 'address,undefined' or 'thread'")
if(FSVF_SANITIZE)
  add_compile_options(-fsanitize=${FSVF_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FSVF_SANITIZE})
endif()

# Git revision written into every run folder.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE FSVF_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT FSVF_GIT_REVISION)
  set(FSVF_GIT_REVISION "unknown")
endif()
