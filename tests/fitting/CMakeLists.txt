gcm_add_test(gcm_fitting_tests
  SOURCES nist_test.cpp least_squares_test.cpp likelihood_test.cpp profile_test.cpp
          power_law_test.cpp
  LIBS gcm::fitting)
