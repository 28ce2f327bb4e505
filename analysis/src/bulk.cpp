#include "gcm/analysis/bulk.hpp"

#include <algorithm>
#include <cmath>

namespace gcm::analysis {

double mean_radius(const Packing& packing) {
  return packing.size() == 0 ? 0.0 : packing.radii.mean();
}

std::vector<double> boundary_distances(const Packing& packing, const Die& die) {
  std::vector<double> distances(static_cast<std::size_t>(packing.size()));
  for (int i = 0; i < packing.size(); ++i) {
    const auto x = packing.positions.col(i);
    const double wall = die.radius - std::hypot(x[0], x[1]);
    distances[static_cast<std::size_t>(i)] =
        std::min({wall, x[2] - die.z_lower, die.z_upper - x[2]});
  }
  return distances;
}

std::vector<char> bulk_mask(std::span<const double> distances, double gap) {
  std::vector<char> mask(distances.size());
  for (std::size_t i = 0; i < distances.size(); ++i) mask[i] = distances[i] >= gap ? 1 : 0;
  return mask;
}

}  // namespace gcm::analysis
