// Radii and materials of a generated bed (see gcm/solver/bed_draws.hpp).
#include "gcm/solver/bed_draws.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "gcm/core/error.hpp"

namespace gcm::solver {
namespace {

// Stream constants (odd, arbitrary): the materials' is the one gcm-simulate has always
// used, so existing beds keep their materials.
constexpr std::uint64_t kMaterialStream = 0x9E3779B97F4A7C15ull;
constexpr std::uint64_t kRadiusStream = 0xC2B2AE3D27D4EB4Full;

// Indices of `count` items with exact counts for the fractions (cumulative rounding,
// the last row takes the rest), then a Fisher-Yates shuffle on raw 64-bit draws (the
// modulo bias, below 1e-13 for any bed, is kept: it is part of the beds' definition).
std::vector<int> shuffled_counts(const std::vector<double>& fractions, int count,
                                 std::uint64_t stream_seed) {
  std::vector<int> index;
  index.reserve(static_cast<std::size_t>(std::max(count, 0)));
  double cumulative = 0.0;
  int assigned = 0;
  for (std::size_t m = 0; m < fractions.size(); ++m) {
    cumulative += fractions[m];
    const int until = m + 1 == fractions.size()
                          ? count
                          : std::min(count, static_cast<int>(std::lround(cumulative * count)));
    for (; assigned < until; ++assigned) index.push_back(static_cast<int>(m));
  }
  std::mt19937_64 random(stream_seed);
  for (int k = count - 1; k > 0; --k) {
    const auto pick = static_cast<int>(random() % static_cast<std::uint64_t>(k + 1));
    std::swap(index[k], index[pick]);
  }
  return index;
}

}  // namespace

Eigen::VectorXd draw_radii(const RadiusDistribution& distribution, int count, std::uint64_t seed) {
  if (const std::string problem = distribution.validate(); !problem.empty()) {
    throw InputError("draw_radii: radius distribution: " + problem);
  }
  if (count < 0) throw InputError("draw_radii: count must be >= 0");
  Eigen::VectorXd radii(count);
  switch (distribution.type) {
    case RadiusDistributionType::monodisperse:
      radii.setConstant(distribution.radius);
      return radii;
    case RadiusDistributionType::table: {
      std::vector<double> fractions;
      for (const RadiusFraction& row : distribution.table) fractions.push_back(row.fraction);
      const std::vector<int> row = shuffled_counts(fractions, count, seed ^ kRadiusStream);
      for (int i = 0; i < count; ++i) radii[i] = distribution.table[row[i]].radius;
      return radii;
    }
    default: {
      std::mt19937_64 random(seed ^ kRadiusStream);
      for (int i = 0; i < count; ++i) {
        const double u = (static_cast<double>(random() >> 11) + 0.5) * 0x1.0p-53;
        radii[i] = distribution.quantile(u);
      }
      return radii;
    }
  }
}

std::vector<int> draw_materials(const std::vector<double>& fractions, int count,
                                std::uint64_t seed) {
  if (fractions.empty()) throw InputError("draw_materials: no fractions");
  for (double f : fractions) {
    if (!(std::isfinite(f) && f > 0.0)) {
      throw InputError("draw_materials: fractions must be finite and > 0");
    }
  }
  if (count < 0) throw InputError("draw_materials: count must be >= 0");
  return shuffled_counts(fractions, count, seed ^ kMaterialStream);
}

}  // namespace gcm::solver
