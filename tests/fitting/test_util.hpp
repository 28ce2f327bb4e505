#pragma once
// Shared helpers of the fitting tests.
#include <cmath>
#include <ostream>

#include "gcm/fitting/fit_result.hpp"

namespace gcm::fitting {

/// GoogleTest prints statuses by name instead of their bytes.
inline void PrintTo(FitStatus status, std::ostream* os) {
  *os << to_string(status);
}

}  // namespace gcm::fitting

namespace gcm::fitting::testing_util {

/// Number of correct significant digits of `estimate` (log relative error), capped at 15.
inline double log_relative_error(double estimate, double reference) {
  const double relative = std::abs(estimate - reference) / std::abs(reference);
  return relative == 0.0 ? 15.0 : -std::log10(relative);
}

}  // namespace gcm::fitting::testing_util
