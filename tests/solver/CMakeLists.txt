gcm_add_test(gcm_solver_tests
  SOURCES
    contact_law_test.cpp
    contact_network_test.cpp
    deposition_test.cpp
    equilibrium_test.cpp
    gmres_test.cpp
    kernels_test.cpp
    law_config_test.cpp
    nonlocal_tangent_test.cpp
    polydisperse_deposition_test.cpp
    punch_schedule_test.cpp
    reach_use_test.cpp
    sparse_hessian_test.cpp
  LIBS gcm::solver OpenMP::OpenMP_CXX fmt::fmt CHOLMOD::CHOLMOD)
# gmres_test.cpp and sparse_hessian_test.cpp test internal headers of the solver.
target_include_directories(gcm_solver_tests PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
