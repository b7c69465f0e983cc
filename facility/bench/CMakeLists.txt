# Benchmarks of the composed facility (JSON on stdout; scripts/bench). Single-module benchmarks
# (vehicle_sim_bench, guidance_bench, fsw_bench) stay beside their module: they need nothing else.
fsvf_add_executable(fes_bench
  SOURCES fes_bench.cpp
  DEPS fsvf_fes)
