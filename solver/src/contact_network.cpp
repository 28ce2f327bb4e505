#include "gcm/solver/contact_network.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "gcm/solver/neighbour_search.hpp"
#include "reduction.hpp"

namespace gcm::solver {

ContactNetwork::ContactNetwork(const Packing& packing, double reach, double skin,
                               const NormalForce& force)
    : radius(packing.radii), force_(&force), reach_(reach), skin_(skin) {
  material.reserve(packing.size());
  for (int p = 0; p < packing.size(); ++p) material.push_back(packing.material_of(p));
}

void ContactNetwork::rebuild(const Eigen::Matrix3Xd& positions, const Die& die,
                             std::vector<double>* carried) {
  const int count = particle_count();
  const double cutoff = reach_ + skin_;
  const PairList pairs = find_pairs(positions, radius, cutoff);

  std::vector<int> old_first, old_second;
  if (carried != nullptr) {
    old_first.swap(first);
    old_second.swap(second);
  }
  first.clear();
  second.clear();
  first.reserve(pairs.pair_count() + count / 4);
  second.reserve(pairs.pair_count() + count / 4);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d x = positions.col(i);
    const double r = radius[i];
    // Walls first, in increasing id (die -3, upper -2, lower -1), then pairs.
    if (std::hypot(x.x(), x.y()) + r - die.radius > -cutoff) {
      first.push_back(i);
      second.push_back(kDieWall);
    }
    if (x.z() + r - die.z_upper > -cutoff) {
      first.push_back(i);
      second.push_back(kUpperPunch);
    }
    if (r - (x.z() - die.z_lower) > -cutoff) {
      first.push_back(i);
      second.push_back(kLowerPunch);
    }
    for (int k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) {
      first.push_back(i);
      second.push_back(pairs.partners[k]);
    }
  }

  set_topology();

  if (carried != nullptr) {
    // Both lists are sorted by (first, second): merge.
    const int contacts = size();
    std::vector<double> values(contacts, 0.0);
    std::size_t k = 0;
    for (int c = 0; c < contacts; ++c) {
      while (k < old_first.size() &&
             (old_first[k] < first[c] || (old_first[k] == first[c] && old_second[k] < second[c]))) {
        ++k;
      }
      if (k < old_first.size() && old_first[k] == first[c] && old_second[k] == second[c] &&
          k < carried->size()) {
        values[c] = (*carried)[k];
      }
    }
    carried->swap(values);
  }

  built_positions_ = positions;
  built_die_ = die;
  update(positions, die);
}

void ContactNetwork::set_topology() {
  const int count = particle_count();
  const int contacts = size();
  coefficient.resize(contacts);
  reduced_radius.resize(contacts);
  surrogate_stiffness.resize(contacts);
  for (int c = 0; c < contacts; ++c) {
    const int i = first[c];
    const int j = second[c];
    if (is_wall(j)) {
      coefficient[c] = force_->wall_coefficient(material[i], radius[i]);
      reduced_radius[c] = radius[i];
    } else {
      coefficient[c] = force_->pair_coefficient(material[i], radius[i], material[j], radius[j]);
      reduced_radius[c] = 1.0 / (1.0 / radius[i] + 1.0 / radius[j]);
    }
    surrogate_stiffness[c] = force_->slope(coefficient[c], 1e-3 * reduced_radius[c]);
  }

  first_offset.assign(count + 1, 0);
  for (int c = 0; c < contacts; ++c) ++first_offset[first[c] + 1];
  for (int p = 0; p < count; ++p) first_offset[p + 1] += first_offset[p];

  incidence_offset.assign(count + 1, 0);
  for (int c = 0; c < contacts; ++c) {
    ++incidence_offset[first[c] + 1];
    if (!is_wall(second[c])) ++incidence_offset[second[c] + 1];
  }
  for (int p = 0; p < count; ++p) incidence_offset[p + 1] += incidence_offset[p];
  incidence.resize(incidence_offset[count]);
  std::vector<int> fill(incidence_offset.begin(), incidence_offset.end() - 1);
  // Contacts are sorted by (first, second), so each particle's list comes out sorted.
  for (int c = 0; c < contacts; ++c) {
    incidence[fill[first[c]]++] = c;
    if (!is_wall(second[c])) incidence[fill[second[c]]++] = c;
  }
  incidence_sign.resize(incidence.size());
  incidence_partner.resize(incidence.size());
  for (int p = 0; p < count; ++p) {
    std::sort(incidence.begin() + incidence_offset[p], incidence.begin() + incidence_offset[p + 1]);
    for (int k = incidence_offset[p]; k < incidence_offset[p + 1]; ++k) {
      incidence_sign[k] = first[incidence[k]] == p ? 1.0 : -1.0;
      incidence_partner[k] = other(incidence[k], p);
    }
  }
}

bool ContactNetwork::needs_rebuild(const Eigen::Matrix3Xd& positions, const Die& die) const {
  if (built_positions_.cols() != positions.cols() || die.radius != built_die_.radius) return true;
  // Called at every FIRE iteration: a loop, not a temporary of 3N doubles, over squared
  // moves with one square root at the end (the same value: the root is monotonic).
  const int count = static_cast<int>(positions.cols());
  double largest = 0.0;
  const bool parallel = count >= detail::grain().parallel_min;
#pragma omp parallel for schedule(static) reduction(max : largest) if (parallel)
  for (int p = 0; p < count; ++p) {
    largest = std::max(largest, (positions.col(p) - built_positions_.col(p)).squaredNorm());
  }
  const double moved = std::sqrt(largest);
  const double punch_moved = std::max(std::abs(die.z_lower - built_die_.z_lower),
                                      std::abs(die.z_upper - built_die_.z_upper));
  return 2.0 * moved > skin_ || moved + punch_moved > skin_;
}

namespace {

// The kinematics of pair contacts c and c + 1 at once, in the two lanes of SSE2: the
// same operations in the same order as the scalar path below (the squared norm summed
// left to right, as Eigen's norm() does), so the same bits, but the square root and the
// three divisions, which bound this loop, go two at a time through the divider.
#if defined(__SSE2__)
void two_pairs(const double* x, const double* radius, const int* first, const int* second, int c,
               Eigen::Vector3d* normal, double* distance, double* gap) {
  const double* xi0 = x + 3 * static_cast<std::ptrdiff_t>(first[c]);
  const double* xi1 = x + 3 * static_cast<std::ptrdiff_t>(first[c + 1]);
  const double* xj0 = x + 3 * static_cast<std::ptrdiff_t>(second[c]);
  const double* xj1 = x + 3 * static_cast<std::ptrdiff_t>(second[c + 1]);
  const __m128d dx = _mm_sub_pd(_mm_set_pd(xi1[0], xi0[0]), _mm_set_pd(xj1[0], xj0[0]));
  const __m128d dy = _mm_sub_pd(_mm_set_pd(xi1[1], xi0[1]), _mm_set_pd(xj1[1], xj0[1]));
  const __m128d dz = _mm_sub_pd(_mm_set_pd(xi1[2], xi0[2]), _mm_set_pd(xj1[2], xj0[2]));
  const __m128d squared =
      _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
  const __m128d r = _mm_sqrt_pd(squared);
  alignas(16) double nx[2], ny[2], nz[2], rr[2];
  _mm_store_pd(nx, _mm_div_pd(dx, r));
  _mm_store_pd(ny, _mm_div_pd(dy, r));
  _mm_store_pd(nz, _mm_div_pd(dz, r));
  _mm_store_pd(rr, r);
  for (int lane = 0; lane < 2; ++lane) {
    normal[c + lane] = Eigen::Vector3d(nx[lane], ny[lane], nz[lane]);
    distance[c + lane] = rr[lane];
    gap[c + lane] = radius[first[c + lane]] + radius[second[c + lane]] - rr[lane];
  }
}
#endif

}  // namespace

void ContactNetwork::update(const Eigen::Matrix3Xd& positions, const Die& die) {
  const int contacts = size();
  normal.resize(contacts);
  distance.resize(contacts);
  gap.resize(contacts);
  auto one_contact = [&](int c) {
    const int i = first[c];
    const Eigen::Vector3d xi = positions.col(i);
    switch (second[c]) {
      case kLowerPunch:
        normal[c] = Eigen::Vector3d::UnitZ();
        distance[c] = 0.0;
        gap[c] = radius[i] - (xi.z() - die.z_lower);
        break;
      case kUpperPunch:
        normal[c] = -Eigen::Vector3d::UnitZ();
        distance[c] = 0.0;
        gap[c] = xi.z() + radius[i] - die.z_upper;
        break;
      case kDieWall: {
        const double r = std::hypot(xi.x(), xi.y());
        normal[c] = r > 0.0 ? Eigen::Vector3d(-xi.x() / r, -xi.y() / r, 0.0)
                            : Eigen::Vector3d(-1.0, 0.0, 0.0);
        distance[c] = r;
        gap[c] = r + radius[i] - die.radius;
        break;
      }
      default: {
        const int j = second[c];
        const Eigen::Vector3d d = xi - positions.col(j);
        const double r = std::sqrt((d.x() * d.x() + d.y() * d.y()) + d.z() * d.z());
        normal[c] = d / r;
        distance[c] = r;
        gap[c] = radius[i] + radius[j] - r;
      }
    }
  };
  // Fixed blocks of two contacts whatever the thread count; a block with a wall contact
  // (a few per cent, at the start of a particle's list) takes the scalar path.
  const int blocks = (contacts + 1) / 2;
#pragma omp parallel for schedule(static) if (contacts >= detail::grain().parallel_min)
  for (int block = 0; block < blocks; ++block) {
    const int c = 2 * block;
#if defined(__SSE2__)
    if (c + 1 < contacts && second[c] >= 0 && second[c + 1] >= 0) {
      two_pairs(positions.data(), radius.data(), first.data(), second.data(), c, normal.data(),
                distance.data(), gap.data());
      continue;
    }
#endif
    one_contact(c);
    if (c + 1 < contacts) one_contact(c + 1);
  }
}

}  // namespace gcm::solver
