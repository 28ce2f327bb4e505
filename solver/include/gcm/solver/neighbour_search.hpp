#pragma once
#include <Eigen/Core>
#include <vector>

namespace gcm::solver {

/// Pairs of spheres closer than a cut-off, as compressed rows: the partners of
/// particle i are partners[offsets[i] .. offsets[i+1]), all > i, increasing.
struct PairList {
  std::vector<int> offsets;   ///< N + 1 entries
  std::vector<int> partners;  ///< particle indices

  int pair_count() const { return static_cast<int>(partners.size()); }
};

/// All pairs i < j with |x_i - x_j| < R_i + R_j + extra (extra >= 0, m), found with
/// a uniform cell grid of edge 2 max(R) + extra: O(N) time and memory for packings
/// of bounded density. Deterministic, and independent of the thread count.
PairList find_pairs(const Eigen::Matrix3Xd& positions, const Eigen::VectorXd& radii, double extra);

}  // namespace gcm::solver
