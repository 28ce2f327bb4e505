gcm_add_test(gcm_solver_tests
  SOURCES
    contact_law_test.cpp
    contact_network_test.cpp
    deposition_test.cpp
    equilibrium_test.cpp
    kernels_test.cpp
    polydisperse_deposition_test.cpp
    punch_schedule_test.cpp
  LIBS gcm::solver OpenMP::OpenMP_CXX)
