#include "gcm/core/options.hpp"

#include <cmath>

#include "gcm/core/config.hpp"
#include "gcm/core/error.hpp"

namespace gcm {
namespace {

bool in_open_closed(double value, double low, double high) {
  return std::isfinite(value) && value > low && value <= high;
}

}  // namespace

std::string EquilibriumOptions::validate() const {
  if (!in_open_closed(force_tolerance, 0.0, 1e-2)) return "force_tolerance must be in (0, 1e-2]";
  if (!std::isfinite(absolute_force_floor) || absolute_force_floor < 0.0 ||
      absolute_force_floor > 1e-6) {
    return "absolute_force_floor must be in [0, 1e-6]";
  }
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!std::isfinite(linear_tolerance) || linear_tolerance <= 0.0 || linear_tolerance >= 1.0) {
    return "linear_tolerance must be in (0, 1)";
  }
  if (max_linear_iterations < 1) return "max_linear_iterations must be >= 1";
  if (!in_open_closed(trust_radius, 0.0, 1.0)) return "trust_radius must be in (0, 1]";
  if (!in_open_closed(neighbour_skin, 0.0, 2.0)) return "neighbour_skin must be in (0, 2]";
  if (relaxation_iterations < 0 || relaxation_iterations > 10000000) {
    return "relaxation_iterations must be in [0, 1e7]";
  }
  if (!std::isfinite(relaxation_target) || relaxation_target <= 0.0 || relaxation_target >= 1.0) {
    return "relaxation_target must be in (0, 1)";
  }
  if (!in_open_closed(preconditioner_shift, 0.0, 1e3)) {
    return "preconditioner_shift must be in (0, 1e3]";
  }
  if (preconditioner_refresh < 1) return "preconditioner_refresh must be >= 1";
  if (lbfgs_memory < 1 || lbfgs_memory > 100) return "lbfgs_memory must be in [1, 100]";
  if (!in_open_closed(lbfgs_largest_move, 0.0, 1.0)) {
    return "lbfgs_largest_move must be in (0, 1]";
  }
  if (threads < 0 || threads > 1024) return "threads must be in [0, 1024]";
  return {};
}

std::string CompactionOptions::validate() const {
  if (steps < 1) return "steps must be >= 1";
  if (!in_open_closed(final_relative_density, 0.0, 2.0)) {
    return "final_relative_density must be in (0, 2]";
  }
  if (schedule == Schedule::list) {
    if (densities.empty()) return "densities must list at least one density for schedule 'list'";
    for (std::size_t k = 0; k < densities.size(); ++k) {
      if (!in_open_closed(densities[k], 0.0, 2.0)) return "densities must be in (0, 2]";
      if (k > 0 && densities[k] <= densities[k - 1]) return "densities must increase";
    }
  }
  if (max_bisections < 0 || max_bisections > 20) return "max_bisections must be in [0, 20]";
  if (!skip.empty()) {
    if (skip.size() != 2) return "skip must be [low, high]: two relative densities";
    if (!(skip[0] > 0.0 && skip[0] < skip[1] && skip[1] <= 2.0)) {
      return "skip must be [low, high] with 0 < low < high <= 2";
    }
  }
  return {};
}

std::string to_string(EquilibriumStrategy strategy) {
  switch (strategy) {
    case EquilibriumStrategy::fire_newton:
      return "fire_newton";
    case EquilibriumStrategy::preconditioned_lbfgs:
      return "preconditioned_lbfgs";
  }
  return "?";
}

EquilibriumStrategy equilibrium_strategy_from_string(const std::string& name) {
  if (name == "fire_newton") return EquilibriumStrategy::fire_newton;
  if (name == "preconditioned_lbfgs") return EquilibriumStrategy::preconditioned_lbfgs;
  throw InputError("unknown strategy '" + name + "' (allowed: fire_newton, preconditioned_lbfgs)");
}

std::string to_string(Preconditioner preconditioner) {
  switch (preconditioner) {
    case Preconditioner::cholesky:
      return "cholesky";
    case Preconditioner::incomplete_cholesky:
      return "incomplete_cholesky";
    case Preconditioner::block_jacobi:
      return "block_jacobi";
  }
  return "?";
}

Preconditioner preconditioner_from_string(const std::string& name) {
  if (name == "cholesky") return Preconditioner::cholesky;
  if (name == "incomplete_cholesky") return Preconditioner::incomplete_cholesky;
  if (name == "block_jacobi") return Preconditioner::block_jacobi;
  throw InputError("unknown preconditioner '" + name +
                   "' (allowed: cholesky, incomplete_cholesky, block_jacobi)");
}

std::string to_string(Schedule schedule) {
  switch (schedule) {
    case Schedule::displacement:
      return "displacement";
    case Schedule::density:
      return "density";
    case Schedule::list:
      return "list";
  }
  return "?";
}

Schedule schedule_from_string(const std::string& name) {
  if (name == "displacement") return Schedule::displacement;
  if (name == "density") return Schedule::density;
  if (name == "list") return Schedule::list;
  throw InputError("unknown schedule '" + name + "' (allowed: displacement, density, list)");
}

std::string to_string(BedMethod method) {
  return method == BedMethod::ballistic ? "ballistic" : "file";
}

BedMethod bed_method_from_string(const std::string& name) {
  if (name == "ballistic") return BedMethod::ballistic;
  if (name == "file") return BedMethod::file;
  throw InputError("unknown bed method '" + name + "' (allowed: ballistic, file)");
}

}  // namespace gcm
