#include "gcm/analysis/jamming.hpp"

#include <algorithm>
#include <numeric>

namespace gcm::analysis {

JammedWindow select_jammed(std::span<const double> density, std::span<const double> punch_pressure,
                           std::span<const char> usable, double threshold) {
  JammedWindow window;
  window.threshold = threshold;
  std::vector<int> order;
  for (std::size_t k = 0; k < density.size(); ++k) {
    if (usable[k] != 0) order.push_back(static_cast<int>(k));
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return density[static_cast<std::size_t>(a)] < density[static_cast<std::size_t>(b)];
  });
  std::size_t first = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto index = static_cast<std::size_t>(order[k]);
    if (!(punch_pressure[index] >= threshold)) {
      first = k + 1;
      window.last_unjammed_density = density[index];
    }
  }
  window.frames.assign(order.begin() + static_cast<std::ptrdiff_t>(first), order.end());
  return window;
}

}  // namespace gcm::analysis
