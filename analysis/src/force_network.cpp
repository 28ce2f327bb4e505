#include "gcm/analysis/force_network.hpp"

#include <limits>
#include <numeric>

namespace gcm::analysis {
namespace {

double mean_of(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

}  // namespace

double ForceNetwork::mean_force() const {
  return mean_of(forces);
}

double ForceNetwork::mean_radius() const {
  return mean_of(radii);
}

ForceNetworks select_networks(const ContactSet& contacts, std::span<const double> deformations,
                              std::span<const char> bulk, double eps_tol) {
  ForceNetworks networks;
  for (int c = 0; c < contacts.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (!(deformations[k] > eps_tol)) continue;
    const int i = contacts.i[k], j = contacts.j[k];
    ForceNetwork* network = nullptr;
    if (is_wall(j)) {
      network = &networks.pw;
    } else if (bulk[static_cast<std::size_t>(i)] != 0 && bulk[static_cast<std::size_t>(j)] != 0) {
      network = &networks.pp;
    }
    if (network == nullptr) continue;
    network->forces.push_back(contacts.force[k]);
    network->radii.push_back(contacts.radius[k]);
  }
  return networks;
}

std::vector<double> normalised(std::span<const double> values) {
  if (values.empty()) return {};
  const double mean =
      std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  std::vector<double> out(values.begin(), values.end());
  for (double& v : out) v /= mean;
  return out;
}

}  // namespace gcm::analysis
