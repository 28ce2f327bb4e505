# Least squares, likelihood and profile fits with intervals. Depends on nothing in
# gcm; GSL and NLopt stay private (docs/design.md §2).
gcm_add_module(fitting
  SOURCES src/common.cpp src/fit_result.cpp src/least_squares.cpp src/likelihood.cpp
          src/profile.cpp src/power_law.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS GSL::gsl NLopt::nlopt)
