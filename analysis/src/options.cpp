#include "gcm/analysis/options.hpp"

#include <cmath>

namespace gcm::analysis {
namespace {

bool in_open_closed(double value, double low, double high) {
  return std::isfinite(value) && value > low && value <= high;
}

bool in_closed(double value, double low, double high) {
  return std::isfinite(value) && value >= low && value <= high;
}

}  // namespace

std::string AnalysisOptions::validate() const {
  if (!in_open_closed(eps_tol, 0.0, 0.1)) return "eps_tol must be in (0, 0.1]";
  if (!in_closed(gap_radii, 0.0, 1000.0)) return "gap_radii must be in [0, 1000]";
  for (double value : eps_tol_sensitivity) {
    if (!in_open_closed(value, 0.0, 0.1)) return "eps_tol_sensitivity values must be in (0, 0.1]";
  }
  for (double value : gap_sensitivity) {
    if (!in_closed(value, 0.0, 1000.0)) return "gap_sensitivity values must be in [0, 1000]";
  }
  if (!in_open_closed(histogram_bin_width, 0.0, 1.0)) {
    return "histogram_bin_width must be in (0, 1]";
  }
  if (!in_open_closed(radius_bin_width, 0.0, 1.0)) return "radius_bin_width must be in (0, 1]";
  if (min_distribution_samples < 10 || min_distribution_samples > 1000000000) {
    return "min_distribution_samples must be in [10, 1e9]";
  }
  if (max_likelihood_samples < 0 || max_likelihood_samples > 1000000000) {
    return "max_likelihood_samples must be in [0, 1e9]";
  }
  if (max_likelihood_samples > 0 && max_likelihood_samples < min_distribution_samples) {
    return "max_likelihood_samples must be 0 or >= min_distribution_samples";
  }
  if (!in_open_closed(jamming_pressure, 0.0, 1e-2)) return "jamming_pressure must be in (0, 1e-2]";
  if (std::string bad = bond_order.validate(); !bad.empty()) return "bond_order: " + bad;
  if (!in_open_closed(chains_density, 0.0, 2.0)) return "chains_density must be in (0, 2]";
  if (!in_open_closed(chains_ratio, 0.0, 1000.0)) return "chains_ratio must be in (0, 1000]";
  if (threads < 0 || threads > 1024) return "threads must be in [0, 1024]";
  return {};
}

}  // namespace gcm::analysis
