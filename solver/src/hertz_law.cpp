#include "gcm/solver/hertz_law.hpp"

#include <algorithm>

namespace gcm::solver {

NonlocalSummary HertzLaw::solve_nonlocal(const ContactNetwork& network,
                                         std::vector<double>& nonlocal,
                                         double /*tolerance*/) const {
  nonlocal.assign(network.size(), 0.0);
  return {};
}

}  // namespace gcm::solver
