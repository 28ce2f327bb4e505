#include "equilibrium_detail.hpp"

#include <algorithm>
#include <cmath>

#include "reduction.hpp"

namespace gcm::solver::detail {

void refresh_network(EquilibriumState& state, EquilibriumSummary& summary) {
  if (state.network.needs_rebuild(state.positions, state.die)) {
    state.network.rebuild(state.positions, state.die, &state.nonlocal);
    ++summary.neighbour_rebuilds;
  } else {
    state.network.update(state.positions, state.die);
  }
}

void measure_criterion(const Mechanics& mechanics, double force_tolerance, double floor,
                       EquilibriumSummary& summary) {
  summary.max_net_force = mechanics.max_net_force();
  summary.mean_contact_force = mechanics.mean_contact_force;
  summary.force_threshold = std::max(force_tolerance * summary.mean_contact_force, floor);
  summary.floor_criterion = summary.force_threshold == floor;
  summary.residual = summary.mean_contact_force > 0.0
                         ? summary.max_net_force / summary.mean_contact_force
                         : (summary.max_net_force > 0.0 ? INFINITY : 0.0);
}

void local_stiffness(const Mechanics& mechanics, Eigen::VectorXd& mass, bool raise) {
  const Eigen::VectorXd& k = mechanics.particle_stiffness;
  double sum = 0.0;
  int loaded = 0;
  for (double value : k) {
    if (value > 0.0) {
      sum += value;
      ++loaded;
    }
  }
  const double floor = loaded > 0 ? 1e-3 * sum / loaded : 1.0;
  if (!raise) mass.resize(3 * k.size());
  const Eigen::Index particles = k.size();
#pragma omp parallel for schedule(static) if (particles >= grain().parallel_min)
  for (Eigen::Index p = 0; p < particles; ++p) {
    const double stiffness = std::max(k[p], floor);
    for (Eigen::Index a = 3 * p; a < 3 * p + 3; ++a) {
      mass[a] = raise ? std::max(mass[a], stiffness) : stiffness;
    }
  }
}

double largest_move(const Eigen::VectorXd& step) {
  double largest = 0.0;
  for (Eigen::Index p = 0; p < step.size() / 3; ++p) {
    largest = std::max(largest, step.segment<3>(3 * p).norm());
  }
  return largest;
}

bool cap_moves(Eigen::VectorXd& step, double cap) {
  bool capped = false;
  for (Eigen::Index p = 0; p < step.size() / 3; ++p) {
    const double move = step.segment<3>(3 * p).norm();
    if (move > cap) {
      step.segment<3>(3 * p) *= cap / move;
      capped = true;
    }
  }
  return capped;
}

}  // namespace gcm::solver::detail
