#include "gcm/analysis/held_uncertainty.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

namespace gcm::analysis {

fitting::FitResult widen_by_held(fitting::FitResult central, const HeldInterval& held,
                                 const std::function<fitting::FitResult(double)>& fit_at) {
  if (!central.ok() || !(held.high > held.low)) return central;
  const fitting::FitResult ends[] = {fit_at(held.low), fit_at(held.high)};
  for (const fitting::FitResult& end : ends) {
    if (!end.ok()) {
      const double at = &end == &ends[0] ? held.low : held.high;
      central.message += fmt::format(
          "; intervals conditional on {} (the refit at {} = {:.6g} did not converge: {})",
          held.name, held.name, at, fitting::to_string(end.status));
      return central;
    }
  }
  for (fitting::ParameterEstimate& p : central.parameters) {
    if (p.fixed) continue;
    for (const fitting::FitResult& end : ends) {
      const fitting::ParameterEstimate* q = end.find(p.name);
      if (q == nullptr || q->fixed) continue;
      p.ci95_low = std::min(p.ci95_low, q->ci95_low);
      p.ci95_high = std::max(p.ci95_high, q->ci95_high);
    }
    p.ci95_percent = 50.0 * (p.ci95_high - p.ci95_low) / std::abs(p.value);
  }
  central.message += fmt::format("; intervals include {}'s [{:.6g}, {:.6g}] (refits at both ends)",
                                 held.name, held.low, held.high);
  return central;
}

}  // namespace gcm::analysis
