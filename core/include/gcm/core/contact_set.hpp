#pragma once
#include <vector>

namespace gcm {

/// Active contacts (g + gNL > 0), structure of arrays, all of size M.
/// Pairs appear once with i < j; a wall contact has j = kLowerPunch,
/// kUpperPunch or kDieWall (negative).
struct ContactSet {
  std::vector<int> i;            ///< particle index
  std::vector<int> j;            ///< partner particle (> i) or wall id (< 0)
  std::vector<double> overlap;   ///< g, m (may be negative when gNL > -g)
  std::vector<double> nonlocal;  ///< gNL, m (0 for Hertz)
  std::vector<double> force;     ///< P = n_H (g + gNL)^(3/2), N, > 0
  std::vector<double> radius;    ///< contact radius a = sqrt(R* (g + gNL)), m

  int size() const { return static_cast<int>(i.size()); }
  void clear();
  void reserve(int count);
  void push_back(int particle, int partner, double g, double g_nonlocal, double p, double a);
};

}  // namespace gcm
