#include "support_forces.hpp"

namespace gcm::solver::detail {

bool solve_gram(int m, const std::array<V3, 3>& n, std::array<double, 3>& lambda) {
  if (m == 0) return true;
  if (m == 1) {
    lambda[0] = n[0].z;
    return true;
  }
  if (m == 2) {
    const double g = dot(n[0], n[1]);
    const double det = 1.0 - g * g;
    if (det < kMinGram) return false;
    lambda[0] = (n[0].z - g * n[1].z) / det;
    lambda[1] = (n[1].z - g * n[0].z) / det;
    return true;
  }
  // Three normals: e_z = N lambda with N = [n0 n1 n2], by Cramer's rule.
  const V3 c12 = cross(n[1], n[2]);
  const double det = dot(n[0], c12);
  if (det * det < kMinGram) return false;
  lambda[0] = dot(kUp, c12) / det;
  lambda[1] = dot(kUp, cross(n[2], n[0])) / det;
  lambda[2] = dot(kUp, cross(n[0], n[1])) / det;
  return true;
}

}  // namespace gcm::solver::detail
