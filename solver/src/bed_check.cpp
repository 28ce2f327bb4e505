// The stability check of a bed (see gcm/solver/bed_check.hpp).
#include "gcm/solver/bed_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "bed_arguments.hpp"
#include "cell_grid.hpp"
#include "deposition_vector.hpp"
#include "gcm/core/die.hpp"
#include "gcm/core/error.hpp"
#include "support_forces.hpp"

namespace gcm::solver {

using detail::CellGrid;
using detail::V3;

StabilityReport check_bed(const Eigen::Matrix3Xd& positions, const Eigen::VectorXd& radii,
                          double die_radius, double tolerance) {
  detail::check_bed_shape("check_bed", positions, radii, die_radius);
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    throw InputError("check_bed: tolerance must be finite and >= 0");
  }
  StabilityReport report;
  const int count = static_cast<int>(radii.size());
  report.particles = count;
  if (count == 0) {
    report.ok = true;
    return report;
  }
  detail::check_bed_values("check_bed", positions, radii);
  constexpr double kConeTol = 1e-9;
  const double max_radius = radii.maxCoeff();
  const double reach = 2.0 * max_radius + tolerance;
  CellGrid grid(die_radius, reach, count);
  std::vector<V3> x(static_cast<std::size_t>(count));
  double solid = 0.0;
  for (int i = 0; i < count; ++i) {
    x[i] = detail::to_v3(positions.col(i));
    grid.insert(i, x[i]);
    report.bed_height = std::max(report.bed_height, x[i].z + radii[i]);
    solid += radii[i] * radii[i] * radii[i];
  }
  report.packing_fraction =
      report.bed_height > 0.0 ? (4.0 / 3.0) * solid / (die_radius * die_radius * report.bed_height)
                              : 0.0;
  std::vector<V3> normals;
  std::vector<int> partners;
  std::string first_problem;
  auto note = [&](const std::string& what) {
    if (first_problem.empty()) first_problem = what;
  };
  for (int i = 0; i < count; ++i) {
    const V3 xi = x[i];
    const double ri = radii[i];
    normals.clear();
    partners.clear();
    grid.visit(xi - V3{reach, reach, reach}, xi + V3{reach, reach, reach}, [&](int j) {
      if (j == i) return;
      const double dist = norm(xi - x[j]);
      const double overlap = ri + radii[j] - dist;
      if (overlap > tolerance && j > i) {
        ++report.overlapping_pairs;
        note(fmt::format("spheres {} and {} overlap by {:.3g} m", i, j, overlap));
      }
      if (j > i) report.max_overlap = std::max(report.max_overlap, overlap);
      if (std::abs(overlap) <= tolerance) {
        normals.push_back((1.0 / dist) * (xi - x[j]));
        partners.push_back(j);
      }
    });
    const double r = std::sqrt(xi.x * xi.x + xi.y * xi.y);
    const double wall_overlap = r + ri - die_radius;
    report.max_wall_overlap = std::max(report.max_wall_overlap, wall_overlap);
    if (wall_overlap > tolerance) {
      ++report.outside_die;
      note(fmt::format("sphere {} crosses the die wall by {:.3g} m", i, wall_overlap));
    }
    if (std::abs(wall_overlap) <= tolerance && r > 0.0) {
      normals.push_back(V3{-xi.x / r, -xi.y / r, 0.0});
      partners.push_back(kDieWall);
    }
    const double punch_gap = xi.z - ri;
    if (punch_gap < -tolerance) {
      ++report.below_punch;
      note(fmt::format("sphere {} is below the lower punch by {:.3g} m", i, -punch_gap));
    }
    if (std::abs(punch_gap) <= tolerance) {
      ++report.on_punch;
      continue;
    }
    // Some triple of touching supports with e_z in the cone of their normals.
    bool stable = false;
    bool without_wall = false;
    const int m = static_cast<int>(normals.size());
    for (int a = 0; a < m && !without_wall; ++a) {
      for (int b = a + 1; b < m && !without_wall; ++b) {
        for (int c = b + 1; c < m && !without_wall; ++c) {
          const std::array<V3, 3> n{normals[a], normals[b], normals[c]};
          std::array<double, 3> lambda{};
          if (!detail::solve_gram(3, n, lambda)) continue;
          if (std::min({lambda[0], lambda[1], lambda[2]}) < -kConeTol) continue;
          stable = true;
          without_wall =
              partners[a] != kDieWall && partners[b] != kDieWall && partners[c] != kDieWall;
        }
      }
    }
    if (!stable) {
      ++report.unstable;
      if (report.first_unstable < 0) report.first_unstable = i;
      note(fmt::format("sphere {} has {} touching supports and no stable triple", i, m));
    } else if (!without_wall) {
      ++report.on_die_wall;
    }
  }
  report.max_overlap = std::max(0.0, report.max_overlap);
  report.max_wall_overlap = std::max(0.0, report.max_wall_overlap);
  report.ok = report.overlapping_pairs == 0 && report.outside_die == 0 && report.below_punch == 0 &&
              report.unstable == 0;
  report.message = report.ok ? "stable bed" : first_problem;
  return report;
}

}  // namespace gcm::solver
