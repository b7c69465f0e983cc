# One library per folder, its tests and executables, with explicit dependencies (no globbing).
#
#   fsvf_add_library(NAME SOURCES a.cpp b.cpp DEPS other_lib Eigen3::Eigen [HEADERS only.hpp])
#   fsvf_add_test(NAME SOURCES a_test.cpp DEPS lib [LABELS slow])   # Catch2 v2, discovered by ctest
#   fsvf_add_executable(NAME SOURCES main.cpp DEPS lib)            # lands in build/bin
#
# Project code compiles with warnings as errors and reproducible floating point.
#
# Module boundaries: every call records its target's folder, SOURCES and DEPS (global properties);
# fsvf_check_module_includes(), the last line of the top CMakeLists.txt, fails the configure step when
# a module includes a project header of a module it does not depend on (cmake/module_includes.cmake),
# and writes the dependency table <build>/module_deps.md (docs/architecture.md carries a copy,
# checked by ctest architecture:docs_dependency_table). A header-only file in a folder shared by
# several libraries belongs to all of them unless one names it: fsvf_add_library(NAME ... HEADERS x.hpp).

set(FSVF_CMAKE_DIR ${CMAKE_CURRENT_LIST_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/module_includes.cmake)
option(FSVF_CHECK_MODULE_INCLUDES "Fail the configure step on includes that do not follow DEPS" ON)
# Per-target include directories: each target sees only a view (symlinks, <build>/include_view/<target>)
# of the headers of itself and of its transitive DEPS instead of the whole source tree, so the compiler
# enforces the DEPS too. Off by default: see fsvf_check_module_includes.
option(FSVF_INCLUDE_VIEWS "Per-target include views: a target sees only its and its DEPS' headers" OFF)

# Records a module for the include check and the dependency table (paths relative to the source root).
function(fsvf_record_module name kind)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;HEADERS" ${ARGN})
  set(rel_sources "")
  foreach(list_name IN ITEMS SOURCES HEADERS)
    set(rel "")
    foreach(s IN LISTS ARG_${list_name})
      cmake_path(ABSOLUTE_PATH s BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} NORMALIZE OUTPUT_VARIABLE abs)
      cmake_path(IS_PREFIX CMAKE_SOURCE_DIR "${abs}" NORMALIZE inside)
      if(inside)  # generated sources (build tree) are not checked
        file(RELATIVE_PATH r ${CMAKE_SOURCE_DIR} ${abs})
        list(APPEND rel "${r}")
      endif()
    endforeach()
    set(rel_${list_name} "${rel}")
  endforeach()
  file(RELATIVE_PATH dir ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set_property(GLOBAL APPEND PROPERTY FSVF_MODULES ${name})
  set_property(GLOBAL PROPERTY FSVF_MODULE_${name}_KIND ${kind})
  set_property(GLOBAL PROPERTY FSVF_MODULE_${name}_DIR "${dir}")
  set_property(GLOBAL PROPERTY FSVF_MODULE_${name}_DEPS "${ARG_DEPS}")
  set_property(GLOBAL PROPERTY FSVF_MODULE_${name}_SOURCES "${rel_SOURCES}")
  set_property(GLOBAL PROPERTY FSVF_MODULE_${name}_HEADERS "${rel_HEADERS}")
endfunction()

function(fsvf_target_defaults target)
  target_compile_options(${target} PRIVATE ${FSVF_WARNINGS} ${FSVF_FP_FLAGS})
  target_compile_definitions(${target} PRIVATE FSVF_VERSION="${PROJECT_VERSION}")
  # FSVF_GIT_REVISION: a call into the one generated file (common/version.hpp), not a -D string.
  if(EXISTS ${CMAKE_SOURCE_DIR}/common/version.hpp)  # (not in the include-check fixture project)
    target_compile_options(${target} PRIVATE -include ${CMAKE_SOURCE_DIR}/common/version.hpp)
  endif()
endfunction()

function(fsvf_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;HEADERS" ${ARGN})
  fsvf_record_module(${name} library SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS} HEADERS ${ARG_HEADERS})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  fsvf_target_defaults(${name})
endfunction()

function(fsvf_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  fsvf_record_module(${name} executable SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  fsvf_target_defaults(${name})
endfunction()

# Catch2 v2 main lives in tests/catch_main.cpp, compiled once as fsvf_catch_main.
function(fsvf_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  fsvf_record_module(${name} test SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE fsvf_catch_main ${ARG_DEPS})
  fsvf_target_defaults(${name})
  fsvf_discover_catch_tests(${name} PREFIX "${name}:" WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} LABELS ${ARG_LABELS})
endfunction()

# One ctest entry per Catch2 test case, written after every build of the executable by
# cmake/catch_add_tests.cmake (instead of Catch2's CatchAddTests.cmake: it split names at ';' into
# entries that ran nothing and passed). Every entry fails when its spec selects no test case.
function(fsvf_discover_catch_tests target)
  cmake_parse_arguments(ARG "" "PREFIX;WORKING_DIRECTORY" "LABELS" ${ARGN})
  set(tests_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_catch_tests.cmake")
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_catch_include.cmake")
  get_property(emulator TARGET ${target} PROPERTY CROSSCOMPILING_EMULATOR)
  list(JOIN ARG_LABELS "," labels)
  add_custom_command(
    TARGET ${target} POST_BUILD
    BYPRODUCTS "${tests_file}"
    COMMAND "${CMAKE_COMMAND}" -D "TEST_EXECUTABLE=$<TARGET_FILE:${target}>" -D "TEST_EXECUTOR=${emulator}"
            -D "TEST_WORKING_DIR=${ARG_WORKING_DIRECTORY}" -D "TEST_PREFIX=${ARG_PREFIX}"
            -D "TEST_LABELS=${labels}" -D "CTEST_FILE=${tests_file}"
            -P "${FSVF_CMAKE_DIR}/catch_add_tests.cmake"
    VERBATIM)
  # Not built yet: one entry that fails (the executable is missing), never a silent pass.
  file(WRITE "${include_file}"
       "if(EXISTS \"${tests_file}\")\n  include(\"${tests_file}\")\nelse()\n"
       "  add_test(${target}:NOT_BUILT ${target}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include_file}")
endfunction()

# Called once, as the last line of the top CMakeLists.txt: writes the module manifest
# (<build>/module_deps.cmake, read by the ctest), the dependency table (<build>/module_deps.md) and a
# shell-friendly list (<build>/modules.tsv: kind, name, folder, transitive DEPS), then checks includes.
function(fsvf_check_module_includes)
  get_property(modules GLOBAL PROPERTY FSVF_MODULES)
  set(manifest "# Generated by fsvf_check_module_includes() (cmake/fsvf.cmake): do not edit.\n")
  string(APPEND manifest "set(FSVF_SOURCE_ROOT \"${CMAKE_SOURCE_DIR}\")\nset(FSVF_MODULES \"${modules}\")\n")
  foreach(m IN LISTS modules)
    foreach(p IN ITEMS KIND DIR DEPS SOURCES HEADERS)
      get_property(v GLOBAL PROPERTY FSVF_MODULE_${m}_${p})
      set(${p} "${v}")
      string(APPEND manifest "set(FSVF_MODULE_${m}_${p} \"${v}\")\n")
    endforeach()
  endforeach()
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/module_deps.cmake CONTENT "${manifest}" @ONLY)
  fsvf_write_module_tables(${CMAKE_BINARY_DIR}/module_deps.cmake ${CMAKE_BINARY_DIR}/module_deps.md
                           ${CMAKE_BINARY_DIR}/modules.tsv)

  if(FSVF_INCLUDE_VIEWS)
    # Replace the source root on every module target by its own view (built from the same ownership
    # rules as the check). Costs: diagnostics name the view's path (a symlink to the source), and the
    # header globs re-run at every build.
    set(views ${CMAKE_BINARY_DIR}/include_view)
    fsvf_mi_check(${CMAKE_BINARY_DIR}/module_deps.cmake violations nfiles ${views})
    foreach(m IN LISTS modules)
      foreach(p IN ITEMS INCLUDE_DIRECTORIES INTERFACE_INCLUDE_DIRECTORIES)
        get_target_property(dirs ${m} ${p})
        if(dirs)
          list(REMOVE_ITEM dirs ${CMAKE_SOURCE_DIR})
          set_property(TARGET ${m} PROPERTY ${p} "${dirs}")
        endif()
      endforeach()
      target_include_directories(${m} PRIVATE ${views}/${m})
    endforeach()
  else()
    fsvf_mi_check(${CMAKE_BINARY_DIR}/module_deps.cmake violations nfiles)
  endif()
  list(LENGTH violations nv)
  if(nv GREATER 0)
    list(JOIN violations "\n  " text)
    string(CONCAT msg "Module include check: ${nv} include(s) of a module that is not in DEPS "
           "(${nfiles} files scanned):\n  ${text}\n"
           "A module may include only the headers of itself and of what it declares, directly or "
           "transitively, in DEPS (cmake/module_includes.cmake). Add the missing dependency to DEPS if it "
           "is real and acyclic, or move the code. -DFSVF_CHECK_MODULE_INCLUDES=OFF turns this error into "
           "a warning.")
    if(FSVF_CHECK_MODULE_INCLUDES)
      message(FATAL_ERROR "${msg}")
    else()
      message(WARNING "${msg}")
    endif()
  else()
    message(STATUS "Module include check: ${nfiles} files, every project include follows DEPS")
  endif()

  if(BUILD_TESTING)
    # The same check at test time (includes added since the last configure), its proof that it can
    # fail (a fixture project with deliberate violations), and the table in docs/architecture.md.
    add_test(NAME architecture:includes_follow_deps
             COMMAND ${CMAKE_COMMAND} -DMANIFEST=${CMAKE_BINARY_DIR}/module_deps.cmake
                     -P ${FSVF_CMAKE_DIR}/module_includes.cmake)
    set(fixture ${CMAKE_SOURCE_DIR}/tests/architecture/fixtures/violation)
    add_test(NAME architecture:include_check_fails_on_violation
             COMMAND ${CMAKE_COMMAND} -DFIXTURE=${fixture} -DWORK=${CMAKE_BINARY_DIR}/architecture/fixture
                     -DFSVF_CMAKE_DIR=${FSVF_CMAKE_DIR} -DGENERATOR=${CMAKE_GENERATOR}
                     -DEXPECTED=${fixture}/expected_violations.txt
                     -P ${CMAKE_SOURCE_DIR}/tests/architecture/expect_violations.cmake)
    set_tests_properties(architecture:includes_follow_deps architecture:include_check_fails_on_violation
                         PROPERTIES LABELS architecture TIMEOUT 120)
    if(NOT FSVF_FLIGHT_SIDE_ONLY)  # the docs' table is the whole build's; a target build has a part of it
      add_test(NAME architecture:docs_dependency_table
               COMMAND ${CMAKE_COMMAND} -DDOC=${CMAKE_SOURCE_DIR}/docs/architecture.md
                       -DTABLE=${CMAKE_BINARY_DIR}/module_deps.md -P ${FSVF_CMAKE_DIR}/module_table_check.cmake)
      # Skipped (not failed) until docs/architecture.md carries the generated block; enforced after.
      set_tests_properties(architecture:docs_dependency_table PROPERTIES LABELS architecture TIMEOUT 120
                           SKIP_REGULAR_EXPRESSION "has no generated dependency table")
    endif()
  endif()
endfunction()
