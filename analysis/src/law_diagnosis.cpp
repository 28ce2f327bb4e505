#include "gcm/analysis/law_diagnosis.hpp"

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace gcm::analysis {

LogarithmicLimit fit_logarithmic_limit(std::span<const double> x, std::span<const double> y,
                                       double x_c) {
  LogarithmicLimit out;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (x[i] > x_c && std::isfinite(x[i]) && std::isfinite(y[i])) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  const int n = static_cast<int>(order.size());
  out.points = n;
  if (n < 3) return out;
  double mean_u = 0.0, mean_y = 0.0;
  for (std::size_t i : order) {
    mean_u += std::log(x[i] - x_c) / n;
    mean_y += y[i] / n;
  }
  double suu = 0.0, suy = 0.0, syy = 0.0;
  for (std::size_t i : order) {
    const double u = std::log(x[i] - x_c) - mean_u, v = y[i] - mean_y;
    suu += u * u;
    suy += u * v;
    syy += v * v;
  }
  if (!(suu > 0.0)) return out;
  out.valid = true;
  out.c = suy / suu;
  out.a = mean_y - out.c * mean_u;
  double sse = 0.0;
  int positive = 0, negative = 0, previous = 0;
  for (std::size_t i : order) {
    const double r = y[i] - (out.a + out.c * std::log(x[i] - x_c));
    sse += r * r;
    const int sign = r > 0.0 ? 1 : (r < 0.0 ? -1 : 0);
    if (sign == 0) continue;
    (sign > 0 ? positive : negative) += 1;
    if (sign != previous) ++out.runs;
    previous = sign;
  }
  out.r2 = syy > 0.0 ? 1.0 - sse / syy : 1.0;
  out.c_half_width = gsl_cdf_tdist_Pinv(0.975, n - 2) * std::sqrt(sse / (n - 2) / suu);
  const double m = positive + negative, pn = 2.0 * positive * negative;
  out.expected_runs = 1.0 + pn / m;
  const double variance = pn * (pn - m) / (m * m * (m - 1.0));
  out.runs_z = variance > 0.0 ? (out.runs - out.expected_runs) / std::sqrt(variance)
                              : std::numeric_limits<double>::quiet_NaN();
  return out;
}

std::string diagnose_power_law(std::span<const double> x, std::span<const double> y, double x_c,
                               const std::string& y_name, const std::string& x_name,
                               const std::string& shift_name) {
  const LogarithmicLimit limit = fit_logarithmic_limit(x, y, x_c);
  if (!limit.valid) {
    return fmt::format("diagnosis: {} points with {} > {}, too few to say more", limit.points,
                       x_name, shift_name);
  }
  const bool systematic = !(limit.runs_z >= -1.96);
  return fmt::format(
      "diagnosis: the law's limit of a vanishing exponent, {} = a + c ln({} - {}), fits with "
      "c = {:.4g} +- {:.2g} (95 %), r2 = {:.4f}; its residuals change sign in {} runs over {} "
      "points ({:.1f} expected for noise, z = {:.2f}): {}",
      y_name, x_name, shift_name, limit.c, limit.c_half_width, limit.r2, limit.runs, limit.points,
      limit.expected_runs, limit.runs_z,
      systematic ? "a systematic misfit that neither law removes (the data change their law "
                   "along the series)"
                 : "the logarithm describes the data, which are straighter in ln(" + x_name +
                       " - " + shift_name + ") than any power law with a finite exponent");
}

}  // namespace gcm::analysis
