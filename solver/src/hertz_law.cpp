#include "gcm/solver/hertz_law.hpp"

#include "gcm/core/law_reader.hpp"

namespace gcm::solver {

std::unique_ptr<ContactLaw> HertzLaw::make(const LawConfig& section) {
  const LawReader reader(section, {});
  return std::make_unique<HertzLaw>();
}

NonlocalSummary HertzLaw::solve_nonlocal(const ContactNetwork& network,
                                         std::vector<double>& nonlocal,
                                         double /*tolerance*/) const {
  nonlocal.assign(network.size(), 0.0);
  return {};
}

}  // namespace gcm::solver
