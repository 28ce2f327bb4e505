#pragma once
// The contact forces that hold a sphere against gravity on m <= 3 supports: the
// multipliers lambda of e_z = sum lambda_k n_k for unit normals n_k, shared by the
// deposition's cone projection and the independent bed check.
#include <array>

#include "deposition_vector.hpp"

namespace gcm::solver::detail {

// Gram determinants below this mean parallel normals: the subset is not used.
constexpr double kMinGram = 1e-12;

// Solves the symmetric system G lambda = rhs of size m <= 3; false if near-singular.
bool solve_gram(int m, const std::array<V3, 3>& n, std::array<double, 3>& lambda);

}  // namespace gcm::solver::detail
