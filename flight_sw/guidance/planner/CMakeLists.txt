# Plan request/result types and the warm-start plan solver (the FES and the executive's solver thread).
fsvf_add_library(fsvf_planner
  SOURCES warm_start_solver.cpp
  DEPS fsvf_optimal_guidance)

fsvf_add_test(warm_start_solver_test
  SOURCES warm_start_solver_test.cpp
  DEPS fsvf_planner fsvf_optimal_guidance_io)
