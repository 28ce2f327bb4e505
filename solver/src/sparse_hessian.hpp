#pragma once
// The energy Hessian H = -K of a contact network as a sparse symmetric matrix and its
// Cholesky factor: exact (SuiteSparse CHOLMOD, supernodal, METIS/AMD ordering) or
// incomplete (Eigen's ICT), to precondition the minimisers.
#include <Eigen/CholmodSupport>
#include <Eigen/Core>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <memory>

#include "gcm/solver/contact_network.hpp"
#include "gcm/solver/mechanics.hpp"

namespace gcm::solver::detail {

/// H + shift diag(d) over the upper triangle, the pattern that of the network's candidate
/// contacts (open ones hold zeros), so the symbolic factorisation is reused until the
/// candidate list is rebuilt. Memory: 9 values per particle and per candidate pair, plus
/// the factor (25x the matrix at 10,000 spheres, growing with N; bench/RESULTS.md, round 18).
class SparseHessian {
 public:
  /// `incomplete`: an incomplete factor (cheaper to build and apply, approximate).
  explicit SparseHessian(bool incomplete = false);
  ~SparseHessian();
  SparseHessian(const SparseHessian&) = delete;
  SparseHessian& operator=(const SparseHessian&) = delete;

  /// Fills the values from `mechanics` (its blocks, Mechanics::block) and adds
  /// shift x diagonal[a] to each diagonal entry a (size 3N, N/m); rebuilds the pattern
  /// and its ordering when the network's candidate list changed. Returns false when
  /// the shifted matrix is not positive definite (the factor is then unusable). O(M)
  /// plus the numeric factorisation.
  bool factorize(const ContactNetwork& network, const Mechanics& mechanics,
                 const Eigen::VectorXd& diagonal, double shift);
  /// x = (H + shift D)^-1 b with the last successful factorisation (approximately, for
  /// an incomplete factor).
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// Symbolic analyses so far (one per new candidate list).
  int analyses() const { return analyses_; }

 private:
  void build_pattern(const ContactNetwork& network);

  Eigen::SparseMatrix<double> upper_;
  // Per candidate contact: where its off-diagonal 3x3 block starts in its column's
  // rows (the rank of the lower particle among the higher one's lower neighbours), or
  // -1 for walls. The diagonal block of particle p starts after its lower neighbours.
  std::vector<int> pair_rank_;
  std::vector<int> lower_neighbours_;
  std::vector<int> pattern_first_, pattern_second_;  // the candidate list analysed
  using Factor = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper>;
  std::unique_ptr<Factor> factor_;
  std::unique_ptr<Eigen::IncompleteCholesky<double, Eigen::Upper>> incomplete_;
  bool use_incomplete_;
  int analyses_ = 0;
};

}  // namespace gcm::solver::detail
