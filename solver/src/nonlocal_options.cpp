#include "gcm/solver/nonlocal_options.hpp"

#include <cmath>

namespace gcm {
namespace {

bool in_open_closed(double value, double low, double high) {
  return std::isfinite(value) && value > low && value <= high;
}

}  // namespace

std::string NonlocalOptions::validate() const {
  if (!in_open_closed(tolerance, 0.0, 1e-3)) return "tolerance must be in (0, 1e-3]";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (anderson_depth < 0 || anderson_depth > 20) return "anderson_depth must be in [0, 20]";
  if (!in_open_closed(relaxation, 0.0, 1.0)) return "relaxation must be in (0, 1]";
  if (!std::isfinite(near_gap) || near_gap < 0.0 || near_gap > 1.0) {
    return "near_gap must be in [0, 1]";
  }
  if (!in_open_closed(min_half_angle_sine, 0.0, 0.5)) {
    return "min_half_angle_sine must be in (0, 0.5]";
  }
  if (!std::isfinite(divergence_radii) || divergence_radii <= 0.0) {
    return "divergence_radii must be > 0";
  }
  return {};
}

}  // namespace gcm
