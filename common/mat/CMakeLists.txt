# MAT v5 export of a run's CSV logs (libmatio): MATLAB users load one file instead of parsing CSVs.
fsvf_add_library(fsvf_mat
  SOURCES
    log_mat.cpp
  DEPS PkgConfig::MATIO)

fsvf_add_test(mat_test
  SOURCES
    log_mat_test.cpp
  DEPS fsvf_mat)
