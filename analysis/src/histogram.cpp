#include "gcm/analysis/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace gcm::analysis {

Histogram make_histogram(std::span<const double> values, double bin_width, int max_bins) {
  Histogram h;
  h.bin_width = bin_width;
  if (values.empty()) return h;
  const double largest = *std::max_element(values.begin(), values.end());
  double bins = std::max(1.0, std::ceil(largest / bin_width));
  if (bins > max_bins) {
    bins = max_bins;
    h.bin_width = largest / max_bins;
  }
  const auto count = static_cast<std::size_t>(bins);
  h.counts.assign(count, 0);
  for (double v : values) {
    const auto k = std::min(static_cast<std::size_t>(v / h.bin_width), count - 1);
    ++h.counts[k];
  }
  h.total = static_cast<long>(values.size());
  h.density.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    h.density[k] = static_cast<double>(h.counts[k]) / (static_cast<double>(h.total) * h.bin_width);
  }
  return h;
}

}  // namespace gcm::analysis
