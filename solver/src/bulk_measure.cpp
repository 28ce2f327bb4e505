// The bulk solid fraction of a bed (see gcm/solver/bulk_measure.hpp).
#include "gcm/solver/bulk_measure.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "bed_arguments.hpp"
#include "deposition_vector.hpp"
#include "gcm/core/error.hpp"

namespace gcm::solver {
namespace {

using detail::V3;

constexpr double kPi = 3.14159265358979323846;

// Volume of the sphere of radius r centred at height 0 below height h.
double cap_below(double h, double r) {
  if (h <= -r) return 0.0;
  if (h >= r) return 4.0 / 3.0 * kPi * r * r * r;
  const double a = h + r;
  return kPi * a * a * (3.0 * r - a) / 3.0;
}

// Area of the intersection of discs of radii a and b whose centres are d apart.
double lens_area(double a, double b, double d) {
  if (d >= a + b) return 0.0;
  if (d <= std::abs(a - b)) return kPi * std::min(a, b) * std::min(a, b);
  const double ca = std::clamp((d * d + a * a - b * b) / (2.0 * d * a), -1.0, 1.0);
  const double cb = std::clamp((d * d + b * b - a * a) / (2.0 * d * b), -1.0, 1.0);
  const double k = (-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b);
  return a * a * std::acos(ca) + b * b * std::acos(cb) - 0.5 * std::sqrt(std::max(0.0, k));
}

// Volume of the sphere (x, r) inside r_xy <= radius, z0 <= z <= z1: caps in z when it
// lies radially inside or outside, otherwise its horizontal slices' lens areas by
// composite Simpson in the polar angle (z = z_c - r cos t: the slices' radius r sin t
// is smooth in t, so the rule converges fast; 128 panels give about 1e-6).
double volume_inside(V3 x, double r, double radius, double z0, double z1) {
  const double rho = std::sqrt(x.x * x.x + x.y * x.y);
  if (rho - r >= radius) return 0.0;
  if (rho + r <= radius) return cap_below(z1 - x.z, r) - cap_below(z0 - x.z, r);
  const double lo = std::max(z0, x.z - r);
  const double hi = std::min(z1, x.z + r);
  if (hi <= lo) return 0.0;
  const double t0 = std::acos(std::clamp((x.z - lo) / r, -1.0, 1.0));
  const double t1 = std::acos(std::clamp((x.z - hi) / r, -1.0, 1.0));
  constexpr int kPanels = 128;
  const double h = (t1 - t0) / kPanels;
  double sum = 0.0;
  for (int k = 0; k <= kPanels; ++k) {
    const double t = t0 + k * h;
    const double weight = (k == 0 || k == kPanels) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    // dz = r sin t dt.
    sum += weight * lens_area(r * std::sin(t), radius, rho) * r * std::sin(t);
  }
  return sum * h / 3.0;
}

}  // namespace

BulkMeasure measure_bulk(const Eigen::Matrix3Xd& positions, const Eigen::VectorXd& radii,
                         double die_radius, double gap_radii) {
  detail::check_bed_shape("measure_bulk", positions, radii, die_radius);
  if (!std::isfinite(gap_radii) || gap_radii <= 0.0) {
    throw InputError("measure_bulk: gap_radii must be finite and > 0");
  }
  BulkMeasure bulk;
  bulk.packing_fraction = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index n = radii.size();
  if (n == 0) return bulk;
  detail::check_bed_values("measure_bulk", positions, radii);
  const double mean_radius = radii.mean();
  bulk.gap = gap_radii * mean_radius;
  bulk.radius = die_radius - bulk.gap;
  bulk.z_lower = bulk.gap;
  if (bulk.radius <= 0.0) return bulk;
  // Free surface: median of the column tops.
  const double edge = 2.0 * mean_radius;
  const int side = std::max(1, static_cast<int>(std::ceil(2.0 * bulk.radius / edge)));
  std::vector<double> top(static_cast<std::size_t>(side) * static_cast<std::size_t>(side),
                          -std::numeric_limits<double>::infinity());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = positions(0, i);
    const double y = positions(1, i);
    if (x * x + y * y > bulk.radius * bulk.radius) continue;
    const int ix = std::clamp(static_cast<int>((x + bulk.radius) / edge), 0, side - 1);
    const int iy = std::clamp(static_cast<int>((y + bulk.radius) / edge), 0, side - 1);
    double& t = top[static_cast<std::size_t>(iy) * static_cast<std::size_t>(side) +
                    static_cast<std::size_t>(ix)];
    t = std::max(t, positions(2, i) + radii[i]);
  }
  std::vector<double> filled;
  for (double t : top) {
    if (std::isfinite(t)) filled.push_back(t);
  }
  if (filled.empty()) return bulk;
  const auto middle = filled.begin() + static_cast<std::ptrdiff_t>(filled.size() / 2);
  std::nth_element(filled.begin(), middle, filled.end());
  bulk.surface = *middle;
  bulk.z_upper = bulk.surface - bulk.gap;
  if (bulk.z_upper <= bulk.z_lower) return bulk;
  double solid = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const V3 x = detail::to_v3(positions.col(i));
    const double r = radii[i];
    if (x.z + r <= bulk.z_lower || x.z - r >= bulk.z_upper) continue;
    solid += volume_inside(x, r, bulk.radius, bulk.z_lower, bulk.z_upper);
    if (x.x * x.x + x.y * x.y <= bulk.radius * bulk.radius && x.z >= bulk.z_lower &&
        x.z <= bulk.z_upper) {
      ++bulk.centres;
    }
  }
  bulk.packing_fraction = solid / (kPi * bulk.radius * bulk.radius * (bulk.z_upper - bulk.z_lower));
  return bulk;
}

}  // namespace gcm::solver
