#include "gcm/solver/mechanics.hpp"

#include "gcm/solver/hertz.hpp"
#include "reduction.hpp"

namespace gcm::solver {

double Mechanics::max_net_force() const {
  return net_force.cols() == 0 ? 0.0 : net_force.colwise().norm().maxCoeff();
}

void evaluate_mechanics(const ContactNetwork& network, std::span<const double> nonlocal,
                        Stiffness stiffness, Mechanics& mechanics) {
  const bool with_stiffness = stiffness != Stiffness::none;
  const int contacts = network.size();
  const int particles = network.particle_count();
  mechanics.force.resize(contacts);
  mechanics.slope.resize(contacts);
  if (with_stiffness) {
    mechanics.block.resize(contacts);
  } else {
    mechanics.block.clear();
  }

#pragma omp parallel for schedule(static) if (contacts >= detail::kParallelMin)
  for (int c = 0; c < contacts; ++c) {
    const double delta = network.gap[c] + nonlocal[c];
    mechanics.force[c] = hertz_force(network.hertz[c], delta);
    mechanics.slope[c] = hertz_force_derivative(network.hertz[c], delta);
  }
  // A frictionless sphere with fewer than four contacts cannot carry load in stable
  // equilibrium: the backbone model keeps the geometric term only between spheres
  // that can.
  std::vector<int> active_count;
  if (stiffness == Stiffness::backbone) {
    active_count.assign(particles, 0);
    for (int c = 0; c < contacts; ++c) {
      if (mechanics.force[c] > 0.0) {
        ++active_count[network.first[c]];
        if (!is_wall(network.second[c])) ++active_count[network.second[c]];
      }
    }
  }
#pragma omp parallel for schedule(static) if (contacts >= detail::kParallelMin)
  for (int c = 0; c < contacts; ++c) {
    const double p = mechanics.force[c];
    const double slope = mechanics.slope[c];
    if (!with_stiffness) continue;
    const Eigen::Vector3d& n = network.normal[c];
    const Eigen::Matrix3d nn = n * n.transpose();
    Eigen::Matrix3d& block = mechanics.block[c];
    switch (network.second[c]) {
      case kLowerPunch:
      case kUpperPunch:
        block = slope * nn;
        break;
      case kDieWall: {
        Eigen::Matrix3d tangential = Eigen::Matrix3d::Zero();
        tangential(0, 0) = tangential(1, 1) = 1.0;
        tangential -= nn;
        block = slope * nn + (p / network.distance[c]) * tangential;
        break;
      }
      default:
        block = slope * nn;
        if (stiffness == Stiffness::exact ||
            (stiffness == Stiffness::backbone && active_count[network.first[c]] >= 4 &&
             active_count[network.second[c]] >= 4)) {
          block -= (p / network.distance[c]) * (Eigen::Matrix3d::Identity() - nn);
        }
    }
  }

  mechanics.net_force.resize(3, particles);
#pragma omp parallel for schedule(static) if (particles >= detail::kParallelMin)
  for (int p = 0; p < particles; ++p) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int c : network.contacts_of(p)) sum -= mechanics.force[c] * network.direction(c, p);
    mechanics.net_force.col(p) = sum;
  }

  mechanics.energy = detail::deterministic_sum(contacts, [&](int c) {
    return hertz_energy(network.hertz[c], network.gap[c] + nonlocal[c]);
  });
  auto wall_sum = [&](int wall) {
    return detail::deterministic_sum(
        contacts, [&](int c) { return network.second[c] == wall ? mechanics.force[c] : 0.0; });
  };
  mechanics.lower_punch_force = wall_sum(kLowerPunch);
  mechanics.upper_punch_force = wall_sum(kUpperPunch);
  mechanics.die_wall_force = wall_sum(kDieWall);
  const double total =
      detail::deterministic_sum(contacts, [&](int c) { return mechanics.force[c]; });
  int active = 0;
  for (int c = 0; c < contacts; ++c) active += mechanics.force[c] > 0.0 ? 1 : 0;
  mechanics.active_contacts = active;
  mechanics.mean_contact_force = active > 0 ? total / active : 0.0;
}

void apply_hessian(const ContactNetwork& network, const Mechanics& mechanics,
                   const Eigen::VectorXd& v, Eigen::VectorXd& y) {
  const int particles = network.particle_count();
  y.resize(3 * particles);
#pragma omp parallel for schedule(static) if (particles >= detail::kParallelMin)
  for (int p = 0; p < particles; ++p) {
    const Eigen::Vector3d vp = v.segment<3>(3 * p);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int c : network.contacts_of(p)) {
      if (mechanics.slope[c] == 0.0) continue;  // inactive candidate
      const int q = network.other(c, p);
      if (is_wall(q)) {
        sum += mechanics.block[c] * vp;
      } else {
        sum += mechanics.block[c] * (vp - v.segment<3>(3 * q));
      }
    }
    y.segment<3>(3 * p) = sum;
  }
}

std::vector<Eigen::Matrix3d> hessian_diagonal_blocks(const ContactNetwork& network,
                                                     const Mechanics& mechanics) {
  const int particles = network.particle_count();
  std::vector<Eigen::Matrix3d> diagonal(particles);
#pragma omp parallel for schedule(static) if (particles >= detail::kParallelMin)
  for (int p = 0; p < particles; ++p) {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (int c : network.contacts_of(p)) {
      if (mechanics.slope[c] != 0.0) sum += mechanics.block[c];
    }
    diagonal[p] = sum;
  }
  return diagonal;
}

Eigen::SparseMatrix<double> stiffness_matrix(const ContactNetwork& network,
                                             const Mechanics& mechanics) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(network.size()) * 36);
  auto add = [&](int row, int col, const Eigen::Matrix3d& block, double sign) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b)
        triplets.emplace_back(3 * row + a, 3 * col + b, sign * block(a, b));
    }
  };
  for (int c = 0; c < network.size(); ++c) {
    if (mechanics.slope[c] == 0.0) continue;
    const int i = network.first[c];
    const int j = network.second[c];
    add(i, i, mechanics.block[c], -1.0);
    if (is_wall(j)) continue;
    add(j, j, mechanics.block[c], -1.0);
    add(i, j, mechanics.block[c], 1.0);
    add(j, i, mechanics.block[c], 1.0);
  }
  const int size = 3 * network.particle_count();
  Eigen::SparseMatrix<double> stiffness(size, size);
  stiffness.setFromTriplets(triplets.begin(), triplets.end());
  return stiffness;
}

}  // namespace gcm::solver
