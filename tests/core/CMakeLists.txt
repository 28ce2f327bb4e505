gcm_add_test(gcm_core_tests SOURCES die_test.cpp packing_test.cpp options_test.cpp
  radius_distribution_test.cpp
  LIBS gcm::core)
