// The argument checks of a bed's measures (see bed_arguments.hpp).
#include "bed_arguments.hpp"

#include <cmath>
#include <string>

#include "gcm/core/error.hpp"

namespace gcm::solver::detail {

void check_bed_shape(std::string_view caller, const Eigen::Matrix3Xd& positions,
                     const Eigen::VectorXd& radii, double die_radius) {
  const std::string prefix = std::string(caller) + ": ";
  if (positions.cols() != radii.size()) {
    throw InputError(prefix + std::to_string(positions.cols()) + " centres but " +
                     std::to_string(radii.size()) + " radii");
  }
  if (!std::isfinite(die_radius) || die_radius <= 0.0) {
    throw InputError(prefix + "die_radius must be finite and > 0");
  }
}

void check_bed_values(std::string_view caller, const Eigen::Matrix3Xd& positions,
                      const Eigen::VectorXd& radii) {
  if (!positions.allFinite() || !radii.allFinite() || radii.minCoeff() <= 0.0) {
    throw InputError(std::string(caller) + ": centres must be finite and radii finite and > 0");
  }
}

}  // namespace gcm::solver::detail
