#pragma once
// Pieces the equilibrium strategies share (equilibrium.cpp's FIRE-Newton and
// preconditioned_lbfgs.cpp): the criterion, the network refresh, the relaxation masses
// and per-particle step limits.
#include <Eigen/Core>
#include <chrono>

#include "gcm/solver/equilibrium.hpp"

namespace gcm::solver::detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Mean particle radius of a network, m (0 without particles).
inline double mean_radius(const ContactNetwork& network) {
  return network.particle_count() > 0 ? network.radius.mean() : 0.0;
}

inline Eigen::Map<const Eigen::VectorXd> flat(const Eigen::Matrix3Xd& matrix) {
  return {matrix.data(), matrix.size()};
}

/// Brings the network to the state's positions, rebuilding (and carrying gNL) when needed.
void refresh_network(EquilibriumState& state, EquilibriumSummary& summary);

/// Sets the criterion fields of `summary` (max and mean force, threshold, residual) from
/// the law's forces in `mechanics`; `floor` is force_floor(), N.
void measure_criterion(const Mechanics& mechanics, double force_tolerance, double floor,
                       EquilibriumSummary& summary);

/// Mechanics::particle_stiffness floored at 1e-3 of the mean over loaded particles, three
/// entries per particle (N/m): the masses of FIRE and the Levenberg-Marquardt scaling.
/// `raise` keeps the larger of the old and the new value (in place). O(N).
void local_stiffness(const Mechanics& mechanics, Eigen::VectorXd& mass, bool raise = false);

/// Largest displacement of one particle in a step (3N vector, particle-major), m.
double largest_move(const Eigen::VectorXd& step);

/// Shortens the displacement of every particle that moves more than `cap`; true if any.
bool cap_moves(Eigen::VectorXd& step, double cap);

}  // namespace gcm::solver::detail
