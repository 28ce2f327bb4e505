#pragma once
// Bulk selection (docs/physics.md §6.1, Reading "Gap"): a particle is in the bulk when its
// centre lies at least Gap from every boundary of the die,
//
//   d_i = min(D/2 - r_i, z_i - z_lower, z_upper - z_i) >= Gap,   r_i = sqrt(x_i^2 + y_i^2),
//
// with Gap = K R, R the arithmetic mean radius of the packing. The ordering imposed by
// the walls reaches one or two radii into the bed, so the paper's Gap = 4R keeps the
// statistics free of it.
#include <span>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/packing.hpp"

namespace gcm::analysis {

/// Arithmetic mean of the radii, m; 0 for an empty packing. O(N).
double mean_radius(const Packing& packing);

/// d_i above for every particle, m (negative for a centre outside the die). O(N).
std::vector<double> boundary_distances(const Packing& packing, const Die& die);

/// 1 where distance >= gap (m), else 0; one entry per particle. O(N).
std::vector<char> bulk_mask(std::span<const double> distances, double gap);

}  // namespace gcm::analysis
