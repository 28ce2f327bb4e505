#include "sparse_hessian.hpp"

#include <algorithm>
#include <utility>

#include "reduction.hpp"

namespace gcm::solver::detail {

SparseHessian::SparseHessian(bool incomplete) : use_incomplete_(incomplete) {}
SparseHessian::~SparseHessian() = default;

void SparseHessian::build_pattern(const ContactNetwork& network) {
  const int particles = network.particle_count();
  pair_rank_.assign(network.size(), -1);
  lower_neighbours_.assign(particles, 0);
  std::vector<std::pair<int, int>> lower;  // (partner, contact) of one particle
  for (int p = 0; p < particles; ++p) {
    lower.clear();
    for (int c : network.contacts_of(p)) {
      const int q = network.other(c, p);
      if (q >= 0 && q < p) lower.emplace_back(q, c);
    }
    std::sort(lower.begin(), lower.end());
    for (int k = 0; k < static_cast<int>(lower.size()); ++k) pair_rank_[lower[k].second] = k;
    lower_neighbours_[p] = static_cast<int>(lower.size());
  }
  // Column 3p + b holds the rows of p's lower neighbours (3 each, ascending), then rows
  // 3p ... 3p + b of the diagonal block.
  const int size = 3 * particles;
  std::vector<int> outer(size + 1, 0);
  for (int p = 0; p < particles; ++p) {
    for (int b = 0; b < 3; ++b) outer[3 * p + b + 1] = 3 * lower_neighbours_[p] + b + 1;
  }
  for (int a = 0; a < size; ++a) outer[a + 1] += outer[a];
  std::vector<int> inner(outer[size]);
  for (int p = 0; p < particles; ++p) {
    for (int c : network.contacts_of(p)) {
      const int q = network.other(c, p);
      if (q < 0 || q >= p) continue;
      for (int b = 0; b < 3; ++b) {
        for (int a = 0; a < 3; ++a) inner[outer[3 * p + b] + 3 * pair_rank_[c] + a] = 3 * q + a;
      }
    }
    for (int b = 0; b < 3; ++b) {
      for (int a = 0; a <= b; ++a)
        inner[outer[3 * p + b] + 3 * lower_neighbours_[p] + a] = 3 * p + a;
    }
  }
  upper_.resize(size, size);
  upper_.resizeNonZeros(outer[size]);
  std::copy(outer.begin(), outer.end(), upper_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), upper_.innerIndexPtr());
  if (use_incomplete_) {
    incomplete_ = std::make_unique<Eigen::IncompleteCholesky<double, Eigen::Upper>>();
    incomplete_->analyzePattern(upper_);
  } else {
    factor_ = std::make_unique<Factor>();
    // An indefinite matrix is an expected outcome, reported by the return value.
    factor_->cholmod().print = 0;
    factor_->cholmod().quick_return_if_not_posdef = 1;
    factor_->analyzePattern(upper_);
  }
  pattern_first_ = network.first;
  pattern_second_ = network.second;
  ++analyses_;
}

bool SparseHessian::factorize(const ContactNetwork& network, const Mechanics& mechanics,
                              const Eigen::VectorXd& diagonal, double shift) {
  if (analyses_ == 0 || network.first != pattern_first_ || network.second != pattern_second_) {
    build_pattern(network);
  }
  double* value = upper_.valuePtr();
  const int* outer = upper_.outerIndexPtr();
  std::fill(value, value + upper_.nonZeros(), 0.0);
  const int particles = network.particle_count();
  // Each entry is written by one particle's loop: the bits do not depend on the threads.
#pragma omp parallel for schedule(static) if (particles >= grain().parallel_min)
  for (int p = 0; p < particles; ++p) {
    Eigen::Matrix3d diagonal_block = Eigen::Matrix3d::Zero();
    for (int c : network.contacts_of(p)) {
      if (mechanics.slope[c] == 0.0) continue;
      const Eigen::Matrix3d& block = mechanics.block[c];
      diagonal_block += block;
      const int q = network.other(c, p);
      if (q < 0 || q >= p) continue;
      for (int b = 0; b < 3; ++b) {
        for (int a = 0; a < 3; ++a) value[outer[3 * p + b] + 3 * pair_rank_[c] + a] = -block(a, b);
      }
    }
    for (int b = 0; b < 3; ++b) {
      const int start = outer[3 * p + b] + 3 * lower_neighbours_[p];
      for (int a = 0; a < b; ++a) value[start + a] = diagonal_block(a, b);
      value[start + b] = diagonal_block(b, b) + shift * diagonal[3 * p + b];
    }
  }
  if (use_incomplete_) {
    incomplete_->factorize(upper_);
    return incomplete_->info() == Eigen::Success;
  }
  factor_->factorize(upper_);
  return factor_->info() == Eigen::Success;
}

Eigen::VectorXd SparseHessian::solve(const Eigen::VectorXd& b) const {
  if (use_incomplete_) return incomplete_->solve(b);
  return factor_->solve(b);
}

}  // namespace gcm::solver::detail
