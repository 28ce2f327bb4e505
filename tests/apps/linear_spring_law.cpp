#include "linear_spring_law.hpp"

#include <cmath>

#include "gcm/core/law_reader.hpp"

namespace gcm::testing {

std::unique_ptr<solver::ContactLaw> LinearSpringLaw::make(const LawConfig& section) {
  const LawReader reader(section, {"stiffness"});
  double stiffness = kDefaultStiffness;
  reader.read("stiffness", stiffness);
  if (!(std::isfinite(stiffness) && stiffness > 0.0)) reader.check("stiffness must be > 0 (N/m)");
  return std::make_unique<LinearSpringLaw>(stiffness);
}

solver::NonlocalSummary LinearSpringLaw::solve_nonlocal(const solver::ContactNetwork& network,
                                                        std::vector<double>& nonlocal,
                                                        double /*tolerance*/) const {
  nonlocal.assign(network.size(), 0.0);
  return {};
}

}  // namespace gcm::testing
