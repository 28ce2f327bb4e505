#pragma once
// Density-normalised histograms of non-negative values (f/f_av, a/a_av), on fixed-width
// bins starting at 0 so that histograms of different frames share their bin edges.
#include <span>
#include <vector>

namespace gcm::analysis {

struct Histogram {
  double bin_width = 0.0;      ///< bin k is [k w, (k + 1) w); the last one is closed
  std::vector<long> counts{};  ///< values per bin
  /// counts / (total x bin_width): sum(density) x bin_width = 1 (empty histogram: all 0).
  std::vector<double> density{};
  long total = 0;  ///< values counted

  int bins() const { return static_cast<int>(counts.size()); }
  double centre(int k) const { return (k + 0.5) * bin_width; }
};

/// Bins of width bin_width covering [0, max value]; if that needs more than max_bins bins,
/// the width grows to max value / max_bins. Values must be finite and >= 0. O(n + bins).
Histogram make_histogram(std::span<const double> values, double bin_width, int max_bins = 2000);

}  // namespace gcm::analysis
