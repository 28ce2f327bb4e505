#include "gcm/analysis/coordination.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gcm/analysis/bulk.hpp"

namespace gcm::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_over(std::span<const int> z, std::span<const char> bulk, int& count) {
  double sum = 0.0;
  count = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (bulk[i] == 0) continue;
    sum += z[i];
    ++count;
  }
  return count > 0 ? sum / count : kNaN;
}

}  // namespace

std::vector<double> normalised_deformations(const ContactSet& contacts, const Packing& packing) {
  std::vector<double> e(static_cast<std::size_t>(contacts.size()));
  for (int c = 0; c < contacts.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    const int i = contacts.i[k], j = contacts.j[k];
    const double scale = is_wall(j) ? 2.0 * packing.radii[i] : packing.radii[i] + packing.radii[j];
    e[k] = (contacts.overlap[k] + contacts.nonlocal[k]) / scale;
  }
  return e;
}

std::vector<int> mechanical_coordination(const ContactSet& contacts,
                                         std::span<const double> deformations, int particles,
                                         double eps_tol) {
  std::vector<int> z(static_cast<std::size_t>(particles), 0);
  for (int c = 0; c < contacts.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    const int j = contacts.j[k];
    if (is_wall(j) || !(deformations[k] > eps_tol)) continue;
    ++z[static_cast<std::size_t>(contacts.i[k])];
    ++z[static_cast<std::size_t>(j)];
  }
  return z;
}

CoordinationStatistics coordination_statistics(std::span<const int> z, std::span<const char> bulk) {
  CoordinationStatistics s;
  s.mean = mean_over(z, bulk, s.bulk_particles);
  if (s.bulk_particles == 0) {
    s.variance = kNaN;
    s.rattler_fraction = kNaN;
    return s;
  }
  double squares = 0.0;
  int largest = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (bulk[i] == 0) continue;
    const double d = z[i] - s.mean;  // two-pass: no cancellation for large counts
    squares += d * d;
    largest = std::max(largest, z[i]);
  }
  s.variance = squares / s.bulk_particles;
  s.histogram.assign(static_cast<std::size_t>(largest) + 1, 0);
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (bulk[i] != 0) ++s.histogram[static_cast<std::size_t>(z[i])];
  }
  s.rattler_fraction = static_cast<double>(s.histogram[0]) / s.bulk_particles;
  return s;
}

CoordinationStatistics coordination(const Frame& frame, double eps_tol, double gap_radii) {
  const Packing& packing = frame.packing;
  const std::vector<double> e = normalised_deformations(frame.contacts, packing);
  const std::vector<int> z = mechanical_coordination(frame.contacts, e, packing.size(), eps_tol);
  const std::vector<char> bulk =
      bulk_mask(boundary_distances(packing, frame.die), gap_radii * mean_radius(packing));
  return coordination_statistics(z, bulk);
}

CoordinationSensitivity coordination_sensitivity(const ContactSet& contacts,
                                                 std::span<const double> deformations,
                                                 std::span<const double> distances, double radius,
                                                 double eps_tol, double gap_radii,
                                                 std::span<const double> eps_values,
                                                 std::span<const double> gap_values) {
  const int particles = static_cast<int>(distances.size());
  CoordinationSensitivity out;
  const std::vector<char> bulk = bulk_mask(distances, gap_radii * radius);
  for (double eps : eps_values) {
    const std::vector<int> z = mechanical_coordination(contacts, deformations, particles, eps);
    SensitivityPoint point{.value = eps};
    point.mean = mean_over(z, bulk, point.bulk_particles);
    out.eps_tol.push_back(point);
  }
  const std::vector<int> z = mechanical_coordination(contacts, deformations, particles, eps_tol);
  for (double gap : gap_values) {
    SensitivityPoint point{.value = gap};
    point.mean = mean_over(z, bulk_mask(distances, gap * radius), point.bulk_particles);
    out.gap.push_back(point);
  }
  return out;
}

}  // namespace gcm::analysis
