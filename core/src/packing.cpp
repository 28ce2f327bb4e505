#include "gcm/core/packing.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace gcm {

double Packing::solid_volume() const {
  return 4.0 / 3.0 * std::numbers::pi * radii.array().cube().sum();
}

std::string Packing::validate() const {
  const auto count = radii.size();
  if (positions.cols() != count || static_cast<Eigen::Index>(material.size()) != count) {
    return "positions, radii and material must have one entry per particle";
  }
  if (materials.empty()) return "at least one material is needed";
  for (Eigen::Index p = 0; p < count; ++p) {
    if (!positions.col(p).allFinite())
      return "particle " + std::to_string(p) + ": non-finite position";
    if (!std::isfinite(radii[p]) || radii[p] <= 0.0) {
      return "particle " + std::to_string(p) + ": radius must be finite and > 0";
    }
    if (material[p] < 0 || material[p] >= static_cast<int>(materials.size())) {
      return "particle " + std::to_string(p) + ": material index out of range";
    }
  }
  return {};
}

double relative_density(const Packing& packing, const Die& die) {
  return packing.solid_volume() / die.volume();
}

double height_for_density(const Packing& packing, const Die& die, double relative_density) {
  return packing.solid_volume() / (die.punch_area() * relative_density);
}

}  // namespace gcm
