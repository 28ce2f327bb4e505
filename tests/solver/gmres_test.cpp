// The restarted GMRES of the coupled Newton model (solver/src/gmres.hpp, internal) on a
// small non-symmetric system against a dense LU solve.
#include "gmres.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

namespace gcm::solver::detail {
namespace {

// A random 60 x 60 matrix, diagonal plus an antisymmetric part as large as the
// symmetric one: GMRES with a restart of 8 must restart several times and still reach
// the tolerance, and the solution must match LU to tolerance x condition number.
TEST(Gmres, SolvesNonSymmetricSystemAcrossRestarts) {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int size = 60;
  Eigen::MatrixXd matrix(size, size);
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j < size; ++j) matrix(i, j) = 0.3 * uniform(random);
  }
  matrix.diagonal().array() += 4.0 + Eigen::ArrayXd::LinSpaced(size, 0.0, 20.0);
  Eigen::VectorXd rhs(size);
  for (double& entry : rhs) entry = uniform(random);
  const Eigen::VectorXd inverse_diagonal = matrix.diagonal().cwiseInverse();
  auto product = [&](const Eigen::VectorXd& v, Eigen::VectorXd& y) { y = matrix * v; };
  auto precondition = [&](const Eigen::VectorXd& v, Eigen::VectorXd& z) {
    z = inverse_diagonal.cwiseProduct(v);
  };
  const GmresResult result = gmres(product, precondition, rhs, 1e-12, 500, 8);
  ASSERT_TRUE(result.converged) << result.iterations;
  EXPECT_GT(result.iterations, 8) << "the test must cross a restart";
  const Eigen::VectorXd exact = matrix.partialPivLu().solve(rhs);
  EXPECT_LT((result.solution - exact).norm(), 1e-10 * exact.norm());
  // An iteration cap is honoured and reported as not converged.
  const GmresResult capped = gmres(product, precondition, rhs, 1e-14, 3, 8);
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.iterations, 3);
}

}  // namespace
}  // namespace gcm::solver::detail
