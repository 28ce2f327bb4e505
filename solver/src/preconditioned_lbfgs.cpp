#include "preconditioned_lbfgs.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <deque>

#include "equilibrium_detail.hpp"
#include "gcm/solver/stop_request.hpp"
#include "reduction.hpp"
#include "sparse_hessian.hpp"

namespace gcm::solver::detail {
namespace {

constexpr int kLineSearchSteps = 12;  // halvings before a line search fails
constexpr double kArmijo = 1e-4;      // sufficient decrease, relative to the slope
// Iterations without progress (max |net force| 10 % lower, or the energy kEnergyProgress
// lower: a rearrangement lowers the energy long before the forces) before handing over.
constexpr int kNoProgressSteps = 200;
constexpr double kEnergyProgress = 1e-3;

// The convex stiffness keeps the normal term of every contact and drops the geometric
// one, so the preconditioner is positive definite once shifted (mechanics.hpp).
constexpr Stiffness kPreconditioner = Stiffness::convex;

class PreconditionedLbfgs {
 public:
  PreconditionedLbfgs(EquilibriumState& state, const ContactLaw& law,
                      const EquilibriumOptions& options, const ProgressCallback& progress,
                      EquilibriumSummary& summary)
      : state_(state),
        law_(law),
        options_(options),
        progress_(progress),
        summary_(summary),
        floor_(force_floor(state.network, options)),
        largest_move_(options.lbfgs_largest_move *
                      (state.network.particle_count() > 0 ? state.network.radius.mean() : 0.0)) {}

  void run() {
    refresh_network(state_, summary_);
    if (!solve_nonlocal()) return;
    evaluate(state_.mechanics);
    summary_.initial_residual = summary_.residual;
    double best_force = summary_.max_net_force, best_energy = state_.mechanics.energy;
    int steps = 0, last_progress = 0, since_factor = 0;
    for (;;) {
      if (ended()) return;
      if (summary_.max_net_force < 0.9 * best_force ||
          state_.mechanics.energy < (1.0 - kEnergyProgress) * best_energy) {
        best_force = std::min(best_force, summary_.max_net_force);
        best_energy = std::min(best_energy, state_.mechanics.energy);
        last_progress = steps;
      }
      if (steps - last_progress >= kNoProgressSteps) {
        finish(Termination::stalled,
               fmt::format("no progress in {} L-BFGS iterations: max net force {:.3e} N > "
                           "{:.3e} N",
                           kNoProgressSteps, summary_.max_net_force, summary_.force_threshold));
        return;
      }
      ++steps;
      ++summary_.iterations;
      if (summary_.factorizations == 0 || since_factor >= options_.preconditioner_refresh) {
        if (!factorize()) return;
        since_factor = 0;
      }
      ++since_factor;
      if (!line_search()) {
        if (summary_.termination == Termination::no_nonlocal_equilibrium) return;
        if (since_factor == 1) {
          finish(Termination::stalled, "line search failed with a fresh preconditioner");
          return;
        }
        // A stale preconditioner or curvature history: both afresh.
        pairs_.clear();
        since_factor = options_.preconditioner_refresh;
      }
      if (progress_) {
        summary_.seconds = seconds_since(start_);
        progress_(summary_);
      }
    }
  }

 private:
  struct Pair {
    Eigen::VectorXd s, y;  // step and gradient change
    double rho;            // 1 / s.y
  };

  void finish(Termination termination, std::string message) {
    summary_.termination = termination;
    summary_.message = std::move(message);
  }

  // Sets the termination when the solve is over (converged, non-finite, interrupted).
  bool ended() {
    if (!std::isfinite(summary_.max_net_force) || !state_.positions.allFinite()) {
      finish(Termination::non_finite, "NaN or Inf in the positions or forces");
    } else if (summary_.max_net_force <= summary_.force_threshold) {
      finish(Termination::converged, fmt::format("max net force {:.3e} N <= {:.3e} N",
                                                 summary_.max_net_force, summary_.force_threshold));
    } else if (stop_requested()) {
      finish(Termination::interrupted,
             fmt::format("stop requested: max net force {:.3e} N > {:.3e} N",
                         summary_.max_net_force, summary_.force_threshold));
    } else {
      return false;
    }
    return true;
  }

  // gNL to law.tolerance at the current positions; false (termination set) when the fixed
  // point has no solution.
  bool solve_nonlocal() {
    const auto t0 = Clock::now();
    const NonlocalSummary result = law_.solve_nonlocal(state_.network, state_.nonlocal);
    summary_.seconds_nonlocal += seconds_since(t0);
    summary_.nonlocal_iterations += result.iterations;
    if (!result.converged) {
      evaluate(state_.mechanics);
      finish(Termination::no_nonlocal_equilibrium, result.message);
    }
    return result.converged;
  }

  // Forces and energy only: the stiffness blocks are built when P is (factorize).
  void evaluate(Mechanics& mechanics) {
    evaluate_mechanics(state_.network, state_.nonlocal, Stiffness::none, mechanics);
    ++summary_.force_evaluations;
    measure_criterion(mechanics, options_.force_tolerance, floor_, summary_);
  }

  bool factorize() {
    const auto t0 = Clock::now();
    evaluate_mechanics(state_.network, state_.nonlocal, kPreconditioner, state_.mechanics);
    ++summary_.force_evaluations;
    local_stiffness(state_.mechanics, scale_);
    ++summary_.factorizations;
    bool positive = true;
    if (options_.preconditioner == Preconditioner::block_jacobi) {
      blocks_ = hessian_diagonal_blocks(state_.network, state_.mechanics);
      for (std::size_t p = 0; p < blocks_.size(); ++p) {
        blocks_[p].diagonal() += options_.preconditioner_shift * scale_.segment<3>(3 * p);
        blocks_[p] = blocks_[p].inverse().eval();
      }
    } else {
      positive = hessian_.factorize(state_.network, state_.mechanics, scale_,
                                    options_.preconditioner_shift);
    }
    summary_.seconds_linear += seconds_since(t0);
    if (!positive) {
      finish(Termination::trust_region_collapsed,
             "the shifted convex stiffness is not positive definite (round-off)");
    }
    return positive;
  }

  // r = H_k F by the two-loop recursion (Nocedal & Wright, algorithm 7.4) with H_0 = P^-1:
  // the descent direction, the gradient being -F.
  Eigen::VectorXd direction(const Eigen::VectorXd& force) {
    Eigen::VectorXd q = force;
    std::vector<double> alpha(pairs_.size());
    for (int i = static_cast<int>(pairs_.size()) - 1; i >= 0; --i) {
      alpha[i] = pairs_[i].rho * dot(pairs_[i].s, q);
      q -= alpha[i] * pairs_[i].y;
    }
    Eigen::VectorXd r = precondition(q);
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      r += (alpha[i] - pairs_[i].rho * dot(pairs_[i].y, r)) * pairs_[i].s;
    }
    return r;
  }

  Eigen::VectorXd precondition(const Eigen::VectorXd& v) {
    const auto t0 = Clock::now();
    Eigen::VectorXd z;
    if (options_.preconditioner == Preconditioner::block_jacobi) {
      z.resize(v.size());
      for (std::size_t p = 0; p < blocks_.size(); ++p)
        z.segment<3>(3 * p) = blocks_[p] * v.segment<3>(3 * p);
    } else {
      z = hessian_.solve(v);
    }
    summary_.seconds_linear += seconds_since(t0);
    ++summary_.linear_iterations;
    return z;
  }

  // The energy decrease from the current point to the trial at alpha x d, whose slope
  // there is `slope`: near convergence the energy difference drowns in round-off, so the
  // trapezoidal work of the forces along the step instead (exact for quadratics).
  double decrease(double energy, double alpha, double slope, const Eigen::VectorXd& d) const {
    if (alpha * slope >= 1e-10 * std::abs(energy)) return energy - trial_.energy;
    return 0.5 * alpha * (slope + dot(flat(trial_.net_force), d));
  }

  // Backtracking Armijo search along the L-BFGS direction; true when a step was taken.
  bool line_search() {
    const Eigen::VectorXd force = flat(state_.mechanics.net_force);
    Eigen::VectorXd d = direction(force);
    // Floppy particles (fewer contacts than dimensions) are barely held by P: each
    // particle's move is capped, a per-particle trust region.
    cap_moves(d, largest_move_);
    double slope = dot(force, d);
    if (!(slope > 0.0)) {  // the curvature history is no longer a descent model
      pairs_.clear();
      d = precondition(force);
      cap_moves(d, largest_move_);
      slope = dot(force, d);
    }
    const double energy = state_.mechanics.energy;
    saved_positions_ = state_.positions;
    double alpha = 1.0;
    for (int k = 0; k < kLineSearchSteps; ++k, alpha *= 0.5) {
      state_.positions = saved_positions_;
      Eigen::Map<Eigen::VectorXd>(state_.positions.data(), state_.positions.size()) += alpha * d;
      refresh_network(state_, summary_);
      evaluate(trial_);
      if (!std::isfinite(trial_.energy) ||
          decrease(energy, alpha, slope, d) < kArmijo * alpha * slope) {
        continue;
      }
      remember(alpha * d, force - flat(trial_.net_force));
      std::swap(state_.mechanics, trial_);
      // The staggered scheme: gNL follows the accepted positions.
      if (law_.has_nonlocal_term()) {
        if (!solve_nonlocal()) return false;
        evaluate(state_.mechanics);
      }
      return true;
    }
    ++summary_.rejected_steps;
    state_.positions = saved_positions_;
    refresh_network(state_, summary_);
    evaluate(state_.mechanics);
    return false;
  }

  // Keeps (s, y) when its curvature is positive (Nocedal & Wright 7.2: skipping keeps H_k
  // positive definite where contacts opened or closed along the step).
  void remember(Eigen::VectorXd s, Eigen::VectorXd y) {
    const double sy = dot(s, y);
    if (!(sy > 1e-12 * std::sqrt(dot(s, s) * dot(y, y)))) return;
    if (static_cast<int>(pairs_.size()) == options_.lbfgs_memory) pairs_.pop_front();
    pairs_.push_back({std::move(s), std::move(y), 1.0 / sy});
  }

  EquilibriumState& state_;
  const ContactLaw& law_;
  const EquilibriumOptions& options_;
  const ProgressCallback& progress_;
  EquilibriumSummary& summary_;
  const Clock::time_point start_ = Clock::now();
  const double floor_;         // N
  const double largest_move_;  // m
  SparseHessian hessian_{options_.preconditioner == Preconditioner::incomplete_cholesky};
  std::vector<Eigen::Matrix3d> blocks_;  // block_jacobi: the inverse diagonal blocks of P
  Mechanics trial_;
  Eigen::VectorXd scale_;  // each particle's stiffness, 3 entries each (N/m)
  Eigen::Matrix3Xd saved_positions_;
  std::deque<Pair> pairs_;
};

}  // namespace

void solve_by_preconditioned_lbfgs(EquilibriumState& state, const ContactLaw& law,
                                   const EquilibriumOptions& options,
                                   const ProgressCallback& progress, EquilibriumSummary& summary) {
  PreconditionedLbfgs(state, law, options, progress, summary).run();
}

}  // namespace gcm::solver::detail
