// Ballistic deposition with restructuring (docs/physics.md §5); see deposition.hpp and,
// for the geometry of a drop, deposition_engine.hpp.
#include "gcm/solver/deposition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "deposition_engine.hpp"
#include "deposition_vector.hpp"
#include "gcm/core/die.hpp"
#include "gcm/core/error.hpp"

namespace gcm::solver {
namespace {

std::string check_radii(const Eigen::VectorXd& radii, double die_radius) {
  for (Eigen::Index i = 0; i < radii.size(); ++i) {
    if (!std::isfinite(radii[i]) || radii[i] <= 0.0) {
      return fmt::format("radii[{}] must be finite and > 0 (got {})", i, radii[i]);
    }
  }
  if (radii.size() > 0 && !die_fits_deposition(die_radius, radii.maxCoeff())) {
    return fmt::format(
        "die_radius must be >= {} x the largest radius (got {} m for a largest radius of {} m)",
        kMinDepositionDieRadii, die_radius, radii.maxCoeff());
  }
  return {};
}

}  // namespace

std::string DepositionOptions::validate() const {
  if (!std::isfinite(die_radius) || die_radius <= 0.0) {
    return fmt::format("die_radius must be finite and > 0 (got {})", die_radius);
  }
  if (max_moves_per_particle < 1) {
    return fmt::format("max_moves_per_particle must be >= 1 (got {})", max_moves_per_particle);
  }
  if (max_redrops_per_particle < 0) {
    return fmt::format("max_redrops_per_particle must be >= 0 (got {})", max_redrops_per_particle);
  }
  return {};
}

std::string to_string(DepositionStatus status) {
  switch (status) {
    case DepositionStatus::complete:
      return "complete";
    case DepositionStatus::invalid_input:
      return "invalid_input";
    case DepositionStatus::failed:
      return "failed";
  }
  return "unknown";
}

std::string DepositionSummary::brief_report() const {
  return fmt::format(
      "deposition {}: {}/{} spheres, {} moves (max {} per sphere), {} re-drops, bed height "
      "{:.6g} m, packing fraction {:.4f} overall, {:.4f} bulk, {:.3f} s{}{}",
      to_string(status), particles, particles_requested, total_moves, max_moves, redrops,
      bed_height, packing_fraction, bulk_packing_fraction, seconds, message.empty() ? "" : ": ",
      message);
}

DepositionSummary deposit_ballistic(const Eigen::VectorXd& radii, const DepositionOptions& options,
                                    Eigen::Matrix3Xd& positions) {
  const auto clock_start = std::chrono::steady_clock::now();
  DepositionSummary summary;
  summary.particles_requested = static_cast<int>(radii.size());
  std::string problem = options.validate();
  if (problem.empty()) problem = check_radii(radii, options.die_radius);
  if (problem.empty() && radii.size() > std::numeric_limits<int>::max() / 2) {
    problem = "too many radii";
  }
  if (!problem.empty()) {
    summary.status = DepositionStatus::invalid_input;
    summary.message = problem;
    positions.resize(3, 0);
    return summary;
  }
  const int count = static_cast<int>(radii.size());
  const double max_radius = count > 0 ? radii.maxCoeff() : 1.0;
  detail::DepositionEngine engine(options.die_radius, max_radius, count, options.seed);
  positions.resize(3, count);
  summary.status = DepositionStatus::complete;
  double solid = 0.0;
  for (int i = 0; i < count; ++i) {
    const double radius = radii[i];
    int redrops = 0;
    int moves = 0;
    detail::DropOutcome outcome;
    for (;;) {
      const auto xy = engine.random().in_disc(options.die_radius - radius);
      outcome = engine.drop(radius, xy[0], xy[1], options.max_moves_per_particle);
      moves += outcome.moves;
      if (outcome.stable) break;
      ++redrops;
      if (redrops > options.max_redrops_per_particle) break;
    }
    summary.total_moves += moves;
    summary.max_moves = std::max(summary.max_moves, moves);
    summary.redrops += redrops;
    if (redrops > 0) ++summary.particles_redropped;
    if (!outcome.stable) {
      summary.status = DepositionStatus::failed;
      summary.message =
          fmt::format("sphere {} found no stable position in {} drops of {} moves each", i, redrops,
                      options.max_moves_per_particle);
      break;
    }
    engine.add(outcome.x, radius);
    positions.col(i) = Eigen::Vector3d(outcome.x.x, outcome.x.y, outcome.x.z);
    solid += radius * radius * radius;
    ++summary.particles;
    if (outcome.supports[0] == kLowerPunch) ++summary.on_punch;
    for (int k = 0; k < outcome.support_count; ++k) {
      if (outcome.supports[k] == kDieWall) ++summary.on_die_wall;
    }
  }
  positions.conservativeResize(3, summary.particles);
  summary.bed_height = engine.top();
  if (summary.bed_height > 0.0) {
    summary.packing_fraction =
        (4.0 / 3.0) * solid / (options.die_radius * options.die_radius * summary.bed_height);
  }
  if (summary.ok() && summary.redrops > 0) {
    summary.message = fmt::format("{} spheres needed a re-drop", summary.particles_redropped);
  }
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  summary.bulk_packing_fraction =
      measure_bulk(positions, radii.head(summary.particles), options.die_radius).packing_fraction;
  return summary;
}

DropResult drop_sphere(const Eigen::Matrix3Xd& bed, const Eigen::VectorXd& bed_radii,
                       double die_radius, double radius, const Eigen::Vector2d& drop_xy,
                       int max_moves, std::uint64_t seed) {
  if (bed.cols() != bed_radii.size()) {
    throw InputError("drop_sphere: bed has " + std::to_string(bed.cols()) + " centres but " +
                     std::to_string(bed_radii.size()) + " radii");
  }
  if (!std::isfinite(die_radius) || die_radius <= 0.0) {
    throw InputError("drop_sphere: die_radius must be finite and > 0");
  }
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw InputError("drop_sphere: radius must be finite and > 0");
  }
  Eigen::VectorXd all(bed_radii.size() + 1);
  all << bed_radii, radius;
  if (const std::string problem = check_radii(all, die_radius); !problem.empty()) {
    throw InputError("drop_sphere: " + problem);
  }
  if (!bed.allFinite()) throw InputError("drop_sphere: bed centres must be finite");
  if (!drop_xy.allFinite() || drop_xy.norm() > die_radius - radius) {
    throw InputError("drop_sphere: drop_xy must lie within die_radius - radius of the axis");
  }
  if (max_moves < 1) throw InputError("drop_sphere: max_moves must be >= 1");
  const int count = static_cast<int>(bed.cols());
  detail::DepositionEngine engine(die_radius, all.maxCoeff(), count, seed);
  for (int k = 0; k < count; ++k) engine.add(detail::to_v3(bed.col(k)), bed_radii[k]);
  const detail::DropOutcome outcome = engine.drop(radius, drop_xy.x(), drop_xy.y(), max_moves);
  DropResult result;
  result.position = Eigen::Vector3d(outcome.x.x, outcome.x.y, outcome.x.z);
  result.supports.assign(outcome.supports.begin(),
                         outcome.supports.begin() + outcome.support_count);
  result.moves = outcome.moves;
  result.stable = outcome.stable;
  return result;
}

}  // namespace gcm::solver
