#include "gcm/analysis/binomial.hpp"

#include <cmath>
#include <limits>

namespace gcm::analysis {

double binomial_pmf(int n, double p, int k) {
  if (k < 0 || k > n) return 0.0;
  // The degenerate ends, where the log form would meet 0 * log(0).
  if (p <= 0.0) return k == 0 ? 1.0 : 0.0;
  if (p >= 1.0) return k == n ? 1.0 : 0.0;
  const double log_choose = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  return std::exp(log_choose + k * std::log(p) + (n - k) * std::log1p(-p));
}

BinomialModel binomial_model(double mean, double variance) {
  BinomialModel model;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  model.p = kNaN;
  model.mean_neighbours = kNaN;
  if (!(std::isfinite(mean) && std::isfinite(variance) && mean > 0.0 && variance >= 0.0 &&
        variance < mean)) {
    return model;
  }
  model.valid = true;
  model.p = 1.0 - variance / mean;
  model.mean_neighbours = mean / model.p;
  // A relative 1e-12 guard: N-bar that is an integer up to round-off must not become the
  // next integer (Var = 0 gives N-bar = Z-bar exactly in theory).
  model.trials = static_cast<int>(std::ceil(model.mean_neighbours * (1.0 - 1e-12)));
  model.pmf.resize(static_cast<std::size_t>(model.trials) + 1);
  for (int z = 0; z <= model.trials; ++z) {
    model.pmf[static_cast<std::size_t>(z)] = binomial_pmf(model.trials, model.p, z);
  }
  return model;
}

}  // namespace gcm::analysis
