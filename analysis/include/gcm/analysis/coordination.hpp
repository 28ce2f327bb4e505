#pragma once
// Mechanical coordination number (docs/physics.md §6.1).
//
// A contact is mechanical when its normalised deformation
//
//   e_c = (g + gNL) / (2 R_c) > eps_tol,
//
// R_c = (R_i + R_j) / 2 for a pair (the mean of the two radii: for equal spheres the
// paper's (g + gNL)/2R; for unequal ones the same fraction of the mean diameter) and
// R_c = R_i for a wall contact (the one sphere's radius). Z_i counts the mechanical
// particle-particle contacts of particle i (wall contacts never count); Z-bar, Var(Z),
// the histogram and the rattler fraction (Z = 0) are taken over the bulk particles,
// rattlers included.
//
//   const auto e = normalised_deformations(frame.contacts, frame.packing);
//   const auto z = mechanical_coordination(frame.contacts, e, frame.packing.size(), 5e-5);
//   const auto bulk = bulk_mask(boundary_distances(frame.packing, frame.die), 4 * R);
//   CoordinationStatistics s = coordination_statistics(z, bulk);
#include <span>
#include <vector>

#include "gcm/core/contact_set.hpp"
#include "gcm/core/frame.hpp"
#include "gcm/core/packing.hpp"

namespace gcm::analysis {

/// e_c above for every contact (dimensionless). O(M).
std::vector<double> normalised_deformations(const ContactSet& contacts, const Packing& packing);

/// Z_i for every particle: mechanical (e_c > eps_tol) pair contacts. O(N + M).
std::vector<int> mechanical_coordination(const ContactSet& contacts,
                                         std::span<const double> deformations, int particles,
                                         double eps_tol);

struct CoordinationStatistics {
  int bulk_particles = 0;         ///< particles counted (the bulk)
  double mean = 0.0;              ///< Z-bar over the bulk, rattlers included; NaN if no bulk
  double variance = 0.0;          ///< population variance (1/n) of Z over the bulk; NaN if none
  double rattler_fraction = 0.0;  ///< bulk fraction with Z = 0; NaN if no bulk
  /// histogram[z] = bulk particles with Z = z, z = 0 ... max Z (empty without bulk).
  std::vector<long> histogram{};
};

/// Statistics of z over the particles with bulk[i] != 0. Sizes must agree. O(N).
CoordinationStatistics coordination_statistics(std::span<const int> z, std::span<const char> bulk);

/// All of the above for one frame: eps_tol as above, Gap = gap_radii x mean radius. O(N + M).
CoordinationStatistics coordination(const Frame& frame, double eps_tol, double gap_radii);

/// Z-bar for one value of a swept threshold.
struct SensitivityPoint {
  double value = 0.0;  ///< eps_tol, or Gap in mean radii
  double mean = 0.0;   ///< Z-bar (NaN without bulk particles)
  int bulk_particles = 0;
};

/// The paper's sensitivity study: Z-bar against eps_tol at the default Gap, and against
/// Gap at the default eps_tol.
struct CoordinationSensitivity {
  std::vector<SensitivityPoint> eps_tol{};
  std::vector<SensitivityPoint> gap{};
};

/// Sweeps eps_values (at gap_radii) and gap_values (at eps_tol), from the precomputed
/// deformations and boundary distances (m); radius is the mean radius, m. O((E + G)(N + M)).
CoordinationSensitivity coordination_sensitivity(const ContactSet& contacts,
                                                 std::span<const double> deformations,
                                                 std::span<const double> distances, double radius,
                                                 double eps_tol, double gap_radii,
                                                 std::span<const double> eps_values,
                                                 std::span<const double> gap_values);

}  // namespace gcm::analysis
