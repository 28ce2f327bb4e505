#pragma once
// Binomial model of the local coordination number (paper eq. 2, docs/physics.md §6.1):
//
//   p = 1 - Var(Z) / Z-bar,   N-bar = Z-bar / p,   Z ~ B(ceil(N-bar), p).
//
// N-bar is the mean number of closest neighbours, p the probability that a neighbour is
// a mechanical contact. The ceiling biases the model's mean up, so the neighbour law is
// fitted to the unrounded N-bar. V9: Z-bar = 6, Var = 1.64 gives p = 0.7267,
// N-bar = 8.2569, trials = 9.
#include <vector>

namespace gcm::analysis {

struct BinomialModel {
  /// Z-bar > 0 and 0 <= Var < Z-bar (so that 0 < p <= 1); otherwise the rest is NaN / empty.
  bool valid = false;
  double p = 0.0;                ///< probability of a contact per neighbour, (0, 1]
  double mean_neighbours = 0.0;  ///< N-bar, unrounded
  int trials = 0;                ///< ceil(N-bar)
  /// pmf[z] = C(trials, z) p^z (1-p)^(trials-z), z = 0 ... trials.
  std::vector<double> pmf{};
};

/// The model for a coordination mean and (population) variance. O(trials).
BinomialModel binomial_model(double mean, double variance);

/// C(n, k) p^k (1-p)^(n-k) for 0 <= k <= n, 0 <= p <= 1, computed in logs (lgamma) so that
/// large n do not overflow; 0 outside 0 <= k <= n.
double binomial_pmf(int n, double p, int k);

}  // namespace gcm::analysis
