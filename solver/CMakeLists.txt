gcm_add_module(solver
  SOURCES
    src/bed_arguments.cpp
    src/bed_check.cpp
    src/bed_draws.cpp
    src/bulk_measure.cpp
    src/compaction.cpp
    src/contact_law.cpp
    src/contact_network.cpp
    src/deposition.cpp
    src/deposition_engine.cpp
    src/equilibrium.cpp
    src/equilibrium_detail.cpp
    src/fire_newton.cpp
    src/hertz_force.cpp
    src/hertz_law.cpp
    src/mechanics.cpp
    src/neighbour_search.cpp
    src/nonlocal_law.cpp
    src/nonlocal_options.cpp
    src/normal_force.cpp
    src/nonlocal_tangent.cpp
    src/preconditioned_lbfgs.cpp
    src/sparse_hessian.cpp
    src/stop_request.cpp
    src/support_forces.cpp
  PUBLIC_DEPS gcm::core
  PRIVATE_DEPS fmt::fmt OpenMP::OpenMP_CXX CHOLMOD::CHOLMOD)
# Eigen's own OpenMP would make reductions depend on the thread count.
target_compile_definitions(gcm_solver PRIVATE EIGEN_DONT_PARALLELIZE)
# The compliance build takes a square root per pair of contacts at a particle; without
# errno, GCC vectorises it (the results are the same: IEEE square roots are exact-rounded).
set_source_files_properties(src/nonlocal_law.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
