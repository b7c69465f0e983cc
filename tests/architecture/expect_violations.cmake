# Proof that the module include check can fail: configures the fixture project (fsvf_add_library +
# fsvf_check_module_includes, deliberate violations) and requires the configure step to FAIL reporting
# exactly the violations of EXPECTED (no more, no fewer); then requires the test-time check
# (cmake -P cmake/module_includes.cmake on the fixture's manifest) to fail the same way, and the
# compiler to refuse the violating include when the fixture is built with per-target include views.
#   cmake -DFIXTURE=dir -DWORK=dir -DFSVF_CMAKE_DIR=cmake -DEXPECTED=file [-DGENERATOR=Ninja] -P this
cmake_minimum_required(VERSION 3.25)
foreach(v FIXTURE WORK FSVF_CMAKE_DIR EXPECTED)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "expect_violations: -D${v}= is required")
  endif()
endforeach()
if(NOT GENERATOR)
  set(GENERATOR Ninja)
endif()
file(STRINGS ${EXPECTED} expected)
list(SORT expected)

function(check_run what result output)
  string(REGEX MATCHALL "[^\n ]+:[0-9]+: includes '[^']+' of [^\n]* does not depend on it" found "${output}")
  list(SORT found)
  list(REMOVE_DUPLICATES found)
  if(result EQUAL 0)
    message(FATAL_ERROR "expect_violations: the ${what} passed on a fixture with violations:\n${output}")
  endif()
  if(NOT found STREQUAL expected)
    list(JOIN found "\n  " f)
    list(JOIN expected "\n  " e)
    message(FATAL_ERROR "expect_violations: the ${what} reported\n  ${f}\nexpected\n  ${e}\nfull output:\n${output}")
  endif()
  list(LENGTH found n)
  message(STATUS "expect_violations: the ${what} failed as expected with ${n} violation(s)")
endfunction()

file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${FIXTURE} -B ${WORK} -G ${GENERATOR}
                        -DFSVF_CMAKE_DIR=${FSVF_CMAKE_DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check_run("configure step" "${rc}" "${out}${err}")  # indented message lines are never re-wrapped

execute_process(COMMAND ${CMAKE_COMMAND} -DMANIFEST=${WORK}/module_deps.cmake -P ${FSVF_CMAKE_DIR}/module_includes.cmake
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check_run("test-time check" "${rc}" "${out}${err}")

# With -DFSVF_INCLUDE_VIEWS=ON the compiler itself refuses the violation: fix_mid's view has no
# base/inner/ header, while fix_inner (which depends on fix_base) still builds.
set(views ${WORK}-views)
file(REMOVE_RECURSE ${views})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${FIXTURE} -B ${views} -G ${GENERATOR} -DFSVF_CMAKE_DIR=${FSVF_CMAKE_DIR}
                        -DFSVF_INCLUDE_VIEWS=ON -DFSVF_CHECK_MODULE_INCLUDES=OFF
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "expect_violations: configuring the fixture with include views failed:\n${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${views} --target fix_inner
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "expect_violations: fix_inner does not build through its include view:\n${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${views} --target fix_mid
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "base/inner/inner.hpp")
  message(FATAL_ERROR "expect_violations: fix_mid compiled its include of base/inner/inner.hpp through its view:\n${out}${err}")
endif()
message(STATUS "expect_violations: with include views the compiler refuses the violation")
