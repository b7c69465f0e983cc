# G&C types shared by guidance, the MVM and control (a leaf: only common/).
fsvf_add_library(fsvf_gnc_types
  SOURCES gnc_types.cpp
  DEPS fsvf_common)
