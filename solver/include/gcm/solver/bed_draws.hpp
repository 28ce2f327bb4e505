#pragma once
// What to deposit (docs/physics.md §5): radii and materials of a generated bed,
// reproducible from the bed's seed. Each draw has its own std::mt19937_64 stream derived from the
// seed (the drop points of deposit_ballistic use the seed itself), so changing the radius law does
// not move the materials and vice versa. Uniforms are built from the engine's top 53
// bits, u = (k + 1/2) 2^-53 in (0, 1), and every transformation is an explicit formula
// (no std:: distribution, whose output differs between standard libraries): radii of
// the continuous laws are RadiusDistribution::quantile(u) (uniform, truncated normal
// and lognormal by inverse CDF, the normal through erfc, log and exp, so bit-identical
// for a given maths library; the uniform law uses only * and +).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "gcm/core/radius_distribution.hpp"

namespace gcm::solver {

/// `count` (>= 0) radii, m, in deposition order. Monodisperse: all equal, nothing
/// drawn. Uniform, normal, lognormal: independent draws by inverse CDF. Table: exact
/// counts (number fraction x count, rounded cumulatively so that they sum to count: a
/// row's count is off by less than 1 from fraction x count) in a random order (Fisher-
/// Yates on raw 64-bit draws). Throws InputError for an invalid distribution. O(count).
/// Example: draw_radii(config.particles.radius, config.particles.count, config.bed.seed).
Eigen::VectorXd draw_radii(const RadiusDistribution& distribution, int count, std::uint64_t seed);

/// Material indices 0 ... fractions.size() - 1 of `count` particles with the given
/// number fractions (each > 0, summing to about 1): exact counts as for a radius
/// table, in a random order. Throws InputError for empty or non-positive fractions. O(count).
std::vector<int> draw_materials(const std::vector<double>& fractions, int count,
                                std::uint64_t seed);

}  // namespace gcm::solver
