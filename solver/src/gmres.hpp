#pragma once
// Restarted GMRES with right preconditioning (Saad & Schultz 1986; Saad, Iterative
// Methods for Sparse Linear Systems, 2nd ed., algorithm 9.5), for the non-symmetric
// Newton model of the nonlocal law. Matrix-free: `product(v, y)` sets y = A v,
// `precondition(v, z)` sets z = M^-1 v. Modified Gram-Schmidt, Givens rotations; the
// dot products are reduction.hpp's, so the bits do not depend on the thread count.
// Memory: (restart + 1) vectors of the system's size.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "reduction.hpp"

namespace gcm::solver::detail {

struct GmresResult {
  Eigen::VectorXd solution;
  int iterations = 0;      // Krylov vectors built, all cycles
  bool converged = false;  // |b - A x| <= tolerance |b|
};

template <typename Product, typename Precondition>
GmresResult gmres(Product&& product, Precondition&& precondition, const Eigen::VectorXd& rhs,
                  double relative_tolerance, int max_iterations, int restart) {
  GmresResult result;
  const Eigen::Index size = rhs.size();
  result.solution.setZero(size);
  const double target = relative_tolerance * std::sqrt(dot(rhs, rhs));
  Eigen::VectorXd residual = rhs, preconditioned, image;
  double beta = std::sqrt(dot(residual, residual));
  if (beta <= target) {
    result.converged = true;
    return result;
  }
  Eigen::MatrixXd basis(size, restart + 1);
  Eigen::MatrixXd hessenberg = Eigen::MatrixXd::Zero(restart + 1, restart);
  Eigen::VectorXd cosine(restart), sine(restart), g(restart + 1);
  while (result.iterations < max_iterations) {
    basis.col(0) = residual / beta;
    g.setZero();
    g[0] = beta;
    int used = 0;
    for (int j = 0; j < restart && result.iterations < max_iterations; ++j) {
      ++result.iterations;
      precondition(basis.col(j), preconditioned);
      product(preconditioned, image);
      for (int i = 0; i <= j; ++i) {
        hessenberg(i, j) = dot(image, basis.col(i));
        image -= hessenberg(i, j) * basis.col(i);
      }
      hessenberg(j + 1, j) = std::sqrt(dot(image, image));
      if (hessenberg(j + 1, j) > 0.0) basis.col(j + 1) = image / hessenberg(j + 1, j);
      for (int i = 0; i < j; ++i) {
        const double upper = hessenberg(i, j), lower = hessenberg(i + 1, j);
        hessenberg(i, j) = cosine[i] * upper + sine[i] * lower;
        hessenberg(i + 1, j) = -sine[i] * upper + cosine[i] * lower;
      }
      const double radius = std::hypot(hessenberg(j, j), hessenberg(j + 1, j));
      cosine[j] = radius > 0.0 ? hessenberg(j, j) / radius : 1.0;
      sine[j] = radius > 0.0 ? hessenberg(j + 1, j) / radius : 0.0;
      hessenberg(j, j) = radius;
      hessenberg(j + 1, j) = 0.0;
      g[j + 1] = -sine[j] * g[j];
      g[j] = cosine[j] * g[j];
      used = j + 1;
      // A breakdown (h = 0) means the Krylov space holds the solution.
      if (std::abs(g[j + 1]) <= target || !(radius > 0.0)) break;
    }
    if (used == 0) break;
    // y from the triangular system; x += M^-1 (V y).
    Eigen::VectorXd y = g.head(used);
    for (int i = used - 1; i >= 0; --i) {
      for (int k = i + 1; k < used; ++k) y[i] -= hessenberg(i, k) * y[k];
      y[i] = hessenberg(i, i) != 0.0 ? y[i] / hessenberg(i, i) : 0.0;
    }
    const Eigen::VectorXd combination = basis.leftCols(used) * y;
    precondition(combination, preconditioned);
    result.solution += preconditioned;
    product(result.solution, image);
    residual = rhs - image;
    beta = std::sqrt(dot(residual, residual));
    if (beta <= target) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace gcm::solver::detail
