# Optimal guidance (Ipopt): library, YAML/JSON helpers for the tools, tools, tests.
fsvf_add_library(fsvf_optimal_guidance
  SOURCES
    optimal_guidance.cpp
    guidance_nlp.cpp
    stage_kkt_solver.cpp
    ma27_adapter.cpp
    ipopt_task_clock.cpp
  DEPS fsvf_common Eigen3::Eigen PkgConfig::IPOPT PkgConfig::LAPACK)

fsvf_add_library(fsvf_optimal_guidance_io
  SOURCES
    tools/problem_yaml.cpp
  DEPS fsvf_optimal_guidance fsvf_common nlohmann_json::nlohmann_json)

fsvf_add_executable(guidance_plan
  SOURCES tools/guidance_plan.cpp
  DEPS fsvf_optimal_guidance_io)

fsvf_add_executable(guidance_bench
  SOURCES tools/guidance_bench.cpp
  DEPS fsvf_optimal_guidance nlohmann_json::nlohmann_json)

fsvf_add_test(optimal_guidance_test
  SOURCES test/optimal_guidance_test.cpp
  DEPS fsvf_optimal_guidance_io)

fsvf_add_test(stage_kkt_solver_test
  SOURCES test/stage_kkt_solver_test.cpp
  DEPS fsvf_optimal_guidance Eigen3::Eigen)
