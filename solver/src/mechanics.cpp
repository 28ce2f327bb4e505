#include "gcm/solver/mechanics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reduction.hpp"

namespace gcm::solver {

double Mechanics::max_net_force() const {
  // The largest squared norm, then one square root: the same bits as the largest norm
  // (the root is monotonic and correctly rounded) without a root per particle. A max is
  // exact in any order, so the threads do not change it; NaN anywhere gives NaN.
  const int particles = static_cast<int>(net_force.cols());
  double largest = 0.0;
  bool not_a_number = false;
  const bool parallel = particles >= detail::grain().parallel_min;
#pragma omp parallel for reduction(max : largest) reduction(|| : not_a_number) if (parallel)
  for (int p = 0; p < particles; ++p) {
    const double squared = net_force.col(p).squaredNorm();
    not_a_number = not_a_number || std::isnan(squared);
    largest = std::max(largest, squared);
  }
  return not_a_number ? std::numeric_limits<double>::quiet_NaN() : std::sqrt(largest);
}

namespace {

// Sums over the contacts of one chunk (reduction.hpp: chunks make them deterministic).
struct ChunkSums {
  double energy = 0.0, lower = 0.0, upper = 0.0, wall = 0.0, total = 0.0;
  int active = 0;
};

}  // namespace

std::vector<int> active_contact_counts(const ContactNetwork& network,
                                       std::span<const double> force) {
  std::vector<int> count(network.particle_count(), 0);
  for (int c = 0; c < network.size(); ++c) {
    if (force[c] > 0.0) {
      ++count[network.first[c]];
      if (!is_wall(network.second[c])) ++count[network.second[c]];
    }
  }
  return count;
}

void evaluate_mechanics(const ContactNetwork& network, std::span<const double> nonlocal,
                        Stiffness stiffness, Mechanics& mechanics, Potential potential) {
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

  // Per chunk, the forces (the law's NormalForce, or the surrogate) and then every sum
  // over its contacts, in contact order. Raw pointers: the compiler cannot tell that the
  // stores leave the vectors' own data pointers alone.
  const double* const gap = network.gap.data();
  const double* const coefficient = network.coefficient.data();
  const double* const surrogate = network.surrogate_stiffness.data();
  const double* const gnl = nonlocal.data();
  const int* const second = network.second.data();
  double* const force_out = mechanics.force.data();
  double* const slope_out = mechanics.slope.data();
  const NormalForce& normal = network.normal_force();
  // Chunks of grain().chunk particles, each summing the contacts whose first particle it holds
  // (a contiguous range, in list order). Open candidates add exact zeros, so the sums are
  // those of the closed contacts in a fixed order: the same bits whatever the skin and
  // whenever the list was rebuilt (chunks of contacts would regroup them).
  const int* const first_offset = network.first_offset.data();
  const int chunk_size = detail::grain().chunk;
  const int chunks = (particles + chunk_size - 1) / chunk_size;
  std::vector<ChunkSums> partial(static_cast<std::size_t>(chunks));
#pragma omp parallel for schedule(static) if (contacts >= detail::grain().parallel_min)
  for (int chunk = 0; chunk < chunks; ++chunk) {
    ChunkSums sums;
    const int begin = first_offset[chunk * chunk_size];
    const int end = first_offset[std::min(particles, (chunk + 1) * chunk_size)];
    // The law's force over the chunk in one call (no virtual call per contact).
    if (potential == Potential::law) {
      sums.energy = normal.evaluate(coefficient, gap, gnl, begin, end, force_out, slope_out);
    } else {
      for (int c = begin; c < end; ++c) {
        const double delta = gap[c] + gnl[c];
        const double overlap = std::max(0.0, delta);
        const double slope = surrogate[c] * (delta > 0.0 ? 1.0 : 0.0);
        const double force = slope * overlap;
        sums.energy += 0.5 * force * overlap;
        force_out[c] = force;
        slope_out[c] = slope;
      }
    }
    for (int c = begin; c < end; ++c) {
      const double force = force_out[c];
      sums.total += force;
      sums.active += gap[c] + gnl[c] > 0.0 ? 1 : 0;
      switch (second[c]) {
        case kLowerPunch:
          sums.lower += force;
          break;
        case kUpperPunch:
          sums.upper += force;
          break;
        case kDieWall:
          sums.wall += force;
          break;
        default:
          break;
      }
    }
    partial[chunk] = sums;
  }
  ChunkSums sums;
  for (const ChunkSums& part : partial) {
    sums.energy += part.energy;
    sums.lower += part.lower;
    sums.upper += part.upper;
    sums.wall += part.wall;
    sums.total += part.total;
    sums.active += part.active;
  }
  mechanics.energy = sums.energy;
  mechanics.lower_punch_force = sums.lower;
  mechanics.upper_punch_force = sums.upper;
  mechanics.die_wall_force = sums.wall;
  mechanics.active_contacts = sums.active;
  mechanics.mean_contact_force = sums.active > 0 ? sums.total / sums.active : 0.0;

  // The backbone model keeps the geometric term only between spheres that can carry load.
  std::vector<int> active_count;
  if (stiffness == Stiffness::backbone)
    active_count = active_contact_counts(network, mechanics.force);
  if (with_stiffness) {
#pragma omp parallel for schedule(static) if (contacts >= detail::grain().parallel_min)
    for (int c = 0; c < contacts; ++c) {
      const double p = mechanics.force[c];
      const double slope = mechanics.slope[c];
      const Eigen::Vector3d& n = network.normal[c];
      Eigen::Matrix3d& block = mechanics.block[c];
      // Exact zeros for open candidates: apply_hessian adds them without a branch.
      if (slope == 0.0) {
        block.setZero();
        continue;
      }
      const Eigen::Matrix3d nn = n * n.transpose();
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
              (stiffness == Stiffness::backbone &&
               active_count[network.first[c]] >= kBackboneContacts &&
               active_count[network.second[c]] >= kBackboneContacts)) {
            block -= (p / network.distance[c]) * (Eigen::Matrix3d::Identity() - nn);
          }
      }
    }
  }

  mechanics.net_force.resize(3, particles);
  mechanics.particle_stiffness.resize(particles);
#pragma omp parallel for schedule(static) if (particles >= detail::grain().parallel_min)
  for (int p = 0; p < particles; ++p) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double stiffness_sum = 0.0;
    // Branch-free like the pass above: open candidates add exact zeros.
    for (int k = network.incidence_offset[p]; k < network.incidence_offset[p + 1]; ++k) {
      const int c = network.incidence[k];
      sum += (network.incidence_sign[k] * mechanics.force[c]) * network.normal[c];
      stiffness_sum += mechanics.slope[c];
    }
    mechanics.net_force.col(p) = sum;
    mechanics.particle_stiffness[p] = stiffness_sum;
  }
}

void apply_hessian(const ContactNetwork& network, const Mechanics& mechanics,
                   const Eigen::VectorXd& v, Eigen::VectorXd& y) {
  const int particles = network.particle_count();
  y.resize(3 * particles);
#pragma omp parallel for schedule(static) if (particles >= detail::grain().parallel_min)
  for (int p = 0; p < particles; ++p) {
    const Eigen::Vector3d vp = v.segment<3>(3 * p);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    // Open candidates have zero blocks (evaluate_mechanics): no branch on them, which
    // about half the entries would mispredict.
    for (int k = network.incidence_offset[p]; k < network.incidence_offset[p + 1]; ++k) {
      const int c = network.incidence[k];
      const int q = network.incidence_partner[k];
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
#pragma omp parallel for schedule(static) if (particles >= detail::grain().parallel_min)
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
