#pragma once
// The particle-particle (PP) and particle-wall (PW) force networks of a frame (docs/physics.md
// §6.4, Reading): the forces and contact radii of its mechanical contacts, whose distributions
// analysis fits. Not the solver's ContactNetwork (gcm/solver/contact_network.hpp), the candidate
// contacts the mechanics evaluates. PP holds the mechanical pair contacts whose two particles are
// both in the bulk, PW every mechanical wall contact (punches and die wall). "Mechanical" is the
// coordination number's e_c > eps_tol, so the networks count the same non-zero forces the
// coordination number does. Each network is non-dimensionalised by its own mean:
// f-bar = f / f_av, a-bar = a / a_av.
#include <span>
#include <vector>

#include "gcm/core/contact_set.hpp"
#include "gcm/core/die.hpp"

namespace gcm::analysis {

/// Forces and contact radii of one network, in contact order.
struct ForceNetwork {
  std::vector<double> forces{};  ///< P, N
  std::vector<double> radii{};   ///< a, m

  int count() const { return static_cast<int>(forces.size()); }
  /// Means, NaN for an empty network.
  double mean_force() const;
  double mean_radius() const;
};

struct ForceNetworks {
  ForceNetwork pp{};
  ForceNetwork pw{};
};

/// Splits the mechanical contacts (deformations[c] > eps_tol) into PP (both particles with
/// bulk != 0) and PW (partner a wall). O(M).
ForceNetworks select_networks(const ContactSet& contacts, std::span<const double> deformations,
                              std::span<const char> bulk, double eps_tol);

/// values / mean(values); empty for an empty input. O(n).
std::vector<double> normalised(std::span<const double> values);

}  // namespace gcm::analysis
