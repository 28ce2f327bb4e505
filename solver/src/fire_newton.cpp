#include "fire_newton.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <optional>

#include "equilibrium_detail.hpp"
#include "gcm/solver/nonlocal_tangent.hpp"
#include "gcm/solver/stop_request.hpp"
#include "gmres.hpp"
#include "reduction.hpp"

namespace gcm::solver::detail {
namespace {

// Tunable constants of the strategy, each with one line of why; the measurements that
// set them are in bench/RESULTS.md ("fire_newton's constants", round 19).

// Newton steps in a row that were rejected, capped or slow (max |net force| down by less
// than kSlowStep) before a relaxation phase: the staggered nonlocal iteration can creep
// with every step accepted and uncapped.
constexpr int kStallSteps = 5;
constexpr double kSlowStep = 0.9;

// Newton steps without a 10 % lower max |net force|, once the FIRE budget is spent,
// before the solve gives up (Termination::stalled).
constexpr int kNoProgressSteps = 20;

// The harmonic relaxation of an unloaded packing runs in windows of kRelaxationWindow
// FIRE iterations (the law's criterion checked every kCheckEvery) and earns another
// while the last one lowered its energy below kSurrogateProgress x the lowest before:
// a packing that can rearrange sheds its overlaps geometrically, a jammed one levels off.
constexpr int kRelaxationWindow = 5000;
constexpr double kSurrogateProgress = 0.9;
constexpr int kCheckEvery = 10;

// FIRE on the law's energy is charged only for windows without progress (energy down by
// kCreepProgress, or max |net force| down by kCreepForceProgress), so a packing creeping
// through rearrangements at jamming is not cut off.
constexpr double kCreepProgress = 1e-4;
constexpr double kCreepForceProgress = 0.5;

// During FIRE under the nonlocal law gNL is solved to kFixedPointForcing x the relative
// residual, never looser than kFixedPointLoosest: a relative gNL error tau moves the net
// forces by tens of tau mean P.
constexpr double kFixedPointForcing = 1e-3;
constexpr double kFixedPointLoosest = 1e-4;

// ... and only as often as keeps the drift of gNL below kStaleForcing x the relative
// residual (the interval at most doubled, at most kMostFrozen); the criterion and every
// hand-over use gNL solved exactly.
constexpr double kStaleForcing = 0.1;
constexpr int kMostFrozen = 32;

// The Newton model: the exact stiffness on the load-bearing backbone, the convex one at
// particles with fewer than four contacts (Stiffness::backbone): exact everywhere stops
// CG at the first unstable particle, convex everywhere converges only linearly.
constexpr Stiffness kModel = Stiffness::backbone;

// The exact nonlocal Jacobian (nonlocal_tangent.hpp) below this relative residual; above
// it, where the trust region caps the steps anyway, the frozen model's CG is cheaper.
constexpr double kCoupledBelow = 0.1;

// The least Levenberg-Marquardt shift of the coupled model after a poor step (relative
// to the particle stiffness); it grows 4x per poor step and falls 4x per good one.
constexpr double kLeastShift = 1e-3;

// Krylov vectors GMRES keeps before it restarts (memory: that many 3N vectors, 190 MB
// at 40,000 spheres); 40 stagnated for minutes on a 40,000-sphere step.
constexpr int kGmresRestart = 200;

// Inverses of the diagonal blocks of H, made positive definite: an indefinite or
// empty block (a rattler, a particle held by one contact) gets its eigenvalues
// replaced by max(|lambda|, floor).
std::vector<Eigen::Matrix3d> block_jacobi(const ContactNetwork& network,
                                          const Mechanics& mechanics) {
  std::vector<Eigen::Matrix3d> blocks = hessian_diagonal_blocks(network, mechanics);
  double scale = 0.0;
  for (const auto& block : blocks) scale = std::max(scale, block.diagonal().maxCoeff());
  const double floor = scale > 0.0 ? 1e-8 * scale : 1.0;
#pragma omp parallel for schedule(static) if (static_cast <int>(blocks.size()) >= \
                                              detail::grain().parallel_min)
  for (int p = 0; p < static_cast<int>(blocks.size()); ++p) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(blocks[p]);
    const Eigen::Vector3d inverse = eigen.eigenvalues().cwiseAbs().cwiseMax(floor).cwiseInverse();
    blocks[p] = eigen.eigenvectors() * inverse.asDiagonal() * eigen.eigenvectors().transpose();
  }
  return blocks;
}

void apply_blocks(const std::vector<Eigen::Matrix3d>& blocks, const Eigen::VectorXd& v,
                  Eigen::VectorXd& y) {
  y.resize(v.size());
#pragma omp parallel for schedule(static) if (static_cast <int>(blocks.size()) >= \
                                              detail::grain().parallel_min)
  for (int p = 0; p < static_cast<int>(blocks.size()); ++p) {
    y.segment<3>(3 * p) = blocks[p] * v.segment<3>(3 * p);
  }
}

struct CgResult {
  Eigen::VectorXd step;
  int iterations = 0;
  bool converged = false;  // reached the linear tolerance: an inexact Newton step
  bool steepest = false;   // negative curvature at once: the preconditioned gradient
};

// Truncated preconditioned CG for H s = rhs (block Jacobi). On negative curvature
// it returns the iterate so far, which already decreases the model more than the
// Cauchy point; following an unstable mode instead (a particle sliding off a single
// contact) mostly walks particles into their neighbours. Negative curvature at the
// first iteration leaves the preconditioned gradient, a descent direction to be
// scaled by the caller. `product(v, y)` sets y = H v (the frozen or the coupled model).
template <typename Product>
CgResult truncated_cg(const ContactNetwork& network, const Mechanics& mechanics, Product&& product,
                      const Eigen::VectorXd& rhs, double relative_tolerance, int max_iterations) {
  const auto preconditioner = block_jacobi(network, mechanics);
  CgResult result;
  Eigen::VectorXd& s = result.step;
  s.setZero(rhs.size());
  Eigen::VectorXd r = rhs, z, p, hp;
  apply_blocks(preconditioner, r, z);
  p = z;
  double rz = detail::dot(r, z);
  const double target = relative_tolerance * std::sqrt(detail::dot(rhs, rhs));
  for (int k = 0; k < max_iterations; ++k) {
    result.iterations = k + 1;
    product(p, hp);
    const double curvature = detail::dot(p, hp);
    if (curvature <= 0.0) {
      if (k == 0) {
        s = p;
        result.steepest = true;
      }
      return result;
    }
    const double alpha = rz / curvature;
    s += alpha * p;
    r -= alpha * hp;
    if (std::sqrt(detail::dot(r, r)) <= target) {
      result.converged = true;
      return result;
    }
    apply_blocks(preconditioner, r, z);
    const double rz_next = detail::dot(r, z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  return result;
}

// Runs body(i) for every i in [0, count), split over the threads: each i is its own
// operation (an entry of a vector, a particle), so the split does not change a bit.
template <typename Body>
void for_each_index(Eigen::Index count, Body&& body) {
#pragma omp parallel for schedule(static) if (count >= detail::grain().parallel_min)
  for (Eigen::Index i = 0; i < count; ++i) body(i);
}

// How many FIRE iterations gNL may stay frozen after a solve that followed `interval`
// frozen ones: the drift of gNL over them (relative to the largest overlap) scaled
// linearly to kStaleForcing x `residual`, at most doubled and within [1, kMostFrozen];
// `current` when a rebuild renumbered the contacts (no drift to measure). For Hertz gNL
// never drifts: the interval grows to kMostFrozen. O(M).
int next_refresh_interval(const EquilibriumState& state, const std::vector<double>& before,
                          int interval, int current, double residual) {
  if (before.size() != state.nonlocal.size()) return current;
  double drift = 0.0, largest = 0.0;
  for (std::size_t c = 0; c < before.size(); ++c) {
    drift = std::max(drift, std::abs(state.nonlocal[c] - before[c]));
    largest = std::max(largest, state.network.gap[c] + state.nonlocal[c]);
  }
  const double relative = largest > 0.0 ? drift / largest : 0.0;
  const double allowed = 2.0 * interval;
  const double next =
      relative > 0.0 ? std::min(allowed, interval * kStaleForcing * residual / relative) : allowed;
  return std::clamp(static_cast<int>(next), 1, kMostFrozen);
}
// FIRE (Bitzek et al. 2006, with the FIRE 2.0 corrections of Guenole et al. 2020) with
// masses that are each particle's own stiffness, so the time step is a fraction of the
// local period whatever the units and loads.
class FireIntegrator {
 public:
  explicit FireIntegrator(Eigen::Index size) : velocity_(Eigen::VectorXd::Zero(size)) {}

  // One step of the positions (3N entries, particle-major) under `force` with the masses
  // `mass`, which a restart re-estimates from `mechanics`.
  void advance(const Eigen::Map<const Eigen::VectorXd>& force, const Mechanics& mechanics,
               Eigen::VectorXd& mass, double* position) {
    const double power = detail::dot(force, velocity_);
    if (power >= 0.0) {
      if (++positive_ > kDelay) {
        dt_ = std::min(1.1 * dt_, kMaxStep);
        alpha_ *= 0.99;
      }
    } else {
      // Uphill: back half a step, stop, and re-estimate the masses, which follow the
      // stiffness down as the overlaps relax (Hertz: sqrt(delta)).
      positive_ = 0;
      local_stiffness(mechanics, mass);
      dt_ = std::max(0.5 * dt_, kMinStep);
      alpha_ = kAlpha;
      const double back = 0.5 * dt_;
      for_each_index(velocity_.size(), [&](Eigen::Index a) {
        position[a] -= back * velocity_[a];
        velocity_[a] = 0.0;
      });
    }
    for_each_index(velocity_.size(),
                   [&](Eigen::Index a) { velocity_[a] += dt_ * (force[a] / mass[a]); });
    if (power >= 0.0) {
      const double force_norm = std::sqrt(detail::dot(force, force));
      if (force_norm > 0.0) {
        const double keep = 1.0 - alpha_;
        const double mix = alpha_ * std::sqrt(detail::dot(velocity_, velocity_)) / force_norm;
        for_each_index(velocity_.size(), [&](Eigen::Index a) {
          velocity_[a] = keep * velocity_[a] + mix * force[a];
        });
      }
    }
    for_each_index(velocity_.size(), [&](Eigen::Index a) { position[a] += dt_ * velocity_[a]; });
  }

 private:
  // Time steps in units of the local period. With these masses the largest eigenvalue
  // of M^-1 H is about 2 (Gershgorin), so velocity Verlet is stable below dt = 1.41;
  // 1.0 keeps a margin (bench/RESULTS.md: 23 % fewer iterations than 0.5 on the demo).
  static constexpr double kStep = 0.1, kMaxStep = 1.0, kMinStep = 0.005, kAlpha = 0.25;
  static constexpr int kDelay = 20;
  double dt_ = kStep, alpha_ = kAlpha;
  int positive_ = 0;
  Eigen::VectorXd velocity_;
};

// The fire_newton strategy of one solve: the named steps of solve() share the state,
// the summary so far and the trust region.
class FireNewton {
 public:
  FireNewton(EquilibriumState& state, const ContactLaw& law, const EquilibriumOptions& options,
             const ProgressCallback& progress);
  EquilibriumSummary solve();

 private:
  // A trust-region step: the displacement, whether the trust radius shortened it, and
  // the decrease its model predicts.
  struct TrustStep {
    Eigen::VectorXd step;
    bool capped = false;
    double predicted = 0.0;
    double move = 0.0;  // largest displacement of one particle, m
  };

  NonlocalSummary solve_nonlocal(double tolerance = 0.0);
  void report_progress();
  EquilibriumSummary finish(Termination termination, std::string message);
  // The criterion is always the law's forces, whatever a phase minimises.
  void measure_of(const Mechanics& mechanics);
  void measure() { measure_of(state_.mechanics); }
  // gNL at the current positions, then the Newton model there; false (and the reason in
  // failure_) when the fixed point has no solution.
  bool refresh_nonlocal_and_model();
  // FIRE relaxation on `potential`; false on non-finite forces or no nonlocal equilibrium.
  bool relax(Potential potential);
  // The harmonic relaxation of an unloaded packing; a summary when the solve must end.
  std::optional<EquilibriumSummary> remove_overlaps();
  // The summary when the solve ends before another Newton step, else nothing.
  std::optional<EquilibriumSummary> termination();
  // One trust-region Newton step; a summary when the solve must end.
  std::optional<EquilibriumSummary> newton_step();
  // y = H v of the step's model: the coupled nonlocal Jacobian while it holds, else the
  // frozen-gNL Hessian.
  void apply_model(const Eigen::VectorXd& v, Eigen::VectorXd& y);
  CgResult newton_direction(const Eigen::VectorXd& force, double forcing);
  TrustStep limit_to_trust(const CgResult& direction, const Eigen::VectorXd& force);
  // The decrease the model predicts for `step` (hs_ = H step): of the energy for the
  // frozen model; of the merit |F|^2 / 2 for the coupled one, whose forces derive from
  // no energy, with the linear model F - H s.
  double model_decrease(const Eigen::VectorXd& force, const Eigen::VectorXd& step) const;
  // Moves to the trial point and returns actual / predicted decrease (-1 if unusable).
  double trial_ratio(const Eigen::VectorXd& force, const TrustStep& step);
  // Keeps or undoes the trial; a summary when the solve must end.
  std::optional<EquilibriumSummary> accept_or_reject(const Eigen::VectorXd& force,
                                                     const TrustStep& step, double ratio,
                                                     double force_before_step);
  // A relaxation phase after kStallSteps poor steps, or the end of a collapsed trust region.
  std::optional<EquilibriumSummary> after_step();

  EquilibriumState& state_;
  const ContactLaw& law_;
  const EquilibriumOptions& options_;
  const ProgressCallback& progress_;
  const Clock::time_point start_ = Clock::now();
  EquilibriumSummary summary_;
  double radius_ = 0.0, floor_ = 0.0, max_trust_ = 0.0, trust_ = 0.0;
  double initial_force_ = 0.0;
  // FIRE iterations left before a stalled Newton gives up (relax() refunds windows).
  int relaxation_budget_ = 0;
  // Each phase aims 10x lower than the last: if Newton keeps stalling, FIRE alone
  // finishes the solve.
  double relaxation_target_ = 0.0;
  Mechanics law_mechanics_;
  std::string failure_;
  // The Newton loop's state.
  Mechanics trial_;
  NonlocalTangent tangent_;
  bool coupled_ = false;  // this step's model is the coupled one
  double shift_ = 0.0;    // Levenberg-Marquardt shift of the coupled model
  Eigen::Matrix3Xd trial_positions_;
  Eigen::VectorXd hs_;
  std::vector<double> nonlocal_before_;
  int stalled_ = 0;
  double best_force_ = INFINITY;
  int last_progress_ = 0;
};

FireNewton::FireNewton(EquilibriumState& state, const ContactLaw& law,
                       const EquilibriumOptions& options, const ProgressCallback& progress)
    : state_(state), law_(law), options_(options), progress_(progress) {
  summary_.threads_requested = options.threads;
  if (options.threads > 0) omp_set_num_threads(options.threads);
  summary_.threads_used = omp_get_max_threads();
  radius_ = mean_radius(state.network);
  floor_ = force_floor(state.network, options);
  max_trust_ = radius_;
  trust_ = options.trust_radius * radius_;
  relaxation_budget_ = options.relaxation_iterations;
  relaxation_target_ = options.relaxation_target;
}

EquilibriumSummary FireNewton::solve() {
  refresh_network(state_, summary_);
  if (!refresh_nonlocal_and_model()) {
    return finish(Termination::no_nonlocal_equilibrium, failure_);
  }
  summary_.initial_residual = summary_.residual;
  initial_force_ = std::max(summary_.max_net_force, 1e-300);
  if (auto ended = remove_overlaps()) return *ended;
  for (;;) {
    if (auto ended = termination()) return *ended;
    if (auto ended = newton_step()) return *ended;
  }
}

NonlocalSummary FireNewton::solve_nonlocal(double tolerance) {
  const auto t0 = Clock::now();
  NonlocalSummary result = law_.solve_nonlocal(state_.network, state_.nonlocal, tolerance);
  summary_.seconds_nonlocal += seconds_since(t0);
  summary_.nonlocal_iterations += result.iterations;
  return result;
}

void FireNewton::report_progress() {
  if (!progress_) return;
  summary_.seconds = seconds_since(start_);
  progress_(summary_);
}

EquilibriumSummary FireNewton::finish(Termination termination, std::string message) {
  // One evaluation per Newton trial and per FIRE iteration.
  summary_.force_evaluations = summary_.iterations + summary_.relaxation_iterations;
  summary_.termination = termination;
  summary_.message = std::move(message);
  summary_.seconds = seconds_since(start_);
  return summary_;
}

void FireNewton::measure_of(const Mechanics& mechanics) {
  detail::measure_criterion(mechanics, options_.force_tolerance, floor_, summary_);
}

bool FireNewton::refresh_nonlocal_and_model() {
  if (NonlocalSummary nonlocal = solve_nonlocal(); !nonlocal.converged) {
    evaluate_mechanics(state_.network, state_.nonlocal, Stiffness::none, state_.mechanics);
    measure();
    failure_ = nonlocal.message;
    return false;
  }
  evaluate_mechanics(state_.network, state_.nonlocal, kModel, state_.mechanics);
  measure();
  return true;
}

bool FireNewton::relax(Potential potential) {
  const bool surrogate = potential == Potential::harmonic;
  // The surrogate's first window draws on the FIRE budget; the windows it earns by its
  // progress do not.
  int budget = surrogate ? std::min(kRelaxationWindow, relaxation_budget_) : relaxation_budget_;
  bool first_window = true;
  double lowest_energy = INFINITY, lowest_before_window = state_.mechanics.energy;
  // The law's windows: progress in energy or in max |net force| refunds the window.
  double lowest_force = summary_.max_net_force, lowest_force_before_window = lowest_force;
  int window_iterations = 0;
  // FIRE iterations since gNL was last solved, and how many to wait before the next.
  int frozen_for = 0, refresh_interval = 1;
  std::vector<double> nonlocal_before;
  Eigen::VectorXd mass;
  local_stiffness(state_.mechanics, mass);
  FireIntegrator fire(3 * state_.network.particle_count());
  // The positions as one vector of 3N entries (nothing resizes them during a phase).
  double* const position = state_.positions.data();
  // The law's forces at gNL to `tolerance`; false when gNL or the forces fail.
  auto evaluate_law = [&](double tolerance) {
    if (!solve_nonlocal(tolerance).converged) return false;
    evaluate_mechanics(state_.network, state_.nonlocal, Stiffness::none, state_.mechanics);
    measure();
    return std::isfinite(summary_.max_net_force);
  };
  auto relaxed = [&]() {
    return summary_.max_net_force <=
           std::max(summary_.force_threshold, relaxation_target_ * summary_.mean_contact_force);
  };
  // A stop request ends the phase where it is; the Newton loop then reports it.
  while (budget > 0 && !stop_requested()) {
    --budget;
    if (!surrogate || first_window) --relaxation_budget_;
    if (++summary_.relaxation_iterations % kProgressEvery == 0) report_progress();
    fire.advance(flat(state_.mechanics.net_force), state_.mechanics, mass, position);
    const int rebuilds_before = summary_.neighbour_rebuilds;
    refresh_network(state_, summary_);
    if (surrogate) {
      // gNL stays frozen; the law's criterion is checked every kCheckEvery steps.
      evaluate_mechanics(state_.network, state_.nonlocal, Stiffness::none, state_.mechanics,
                         potential);
      local_stiffness(state_.mechanics, mass, /*raise=*/true);
      if (!std::isfinite(state_.mechanics.max_net_force())) return false;
      lowest_energy = std::min(lowest_energy, state_.mechanics.energy);
      // Another window while the last one removed overlaps.
      if (budget == 0 && lowest_energy < kSurrogateProgress * lowest_before_window) {
        budget = kRelaxationWindow;
        first_window = false;
        lowest_before_window = lowest_energy;
      }
      if (summary_.relaxation_iterations % kCheckEvery == 0) {
        evaluate_mechanics(state_.network, state_.nonlocal, Stiffness::none, law_mechanics_);
        measure_of(law_mechanics_);
        if (summary_.max_net_force <= summary_.force_threshold) break;
      }
      continue;
    }
    // gNL only as exact as the forces it feeds (an inexact evaluation, like inexact
    // Newton's forcing term), exact before the phase may end; a rebuild gives new
    // contacts gNL = 0, so it is solved at once.
    if (++frozen_for >= refresh_interval || summary_.neighbour_rebuilds != rebuilds_before) {
      const double residual_before = summary_.residual;
      nonlocal_before = state_.nonlocal;
      if (!evaluate_law(std::min(kFixedPointForcing * residual_before, kFixedPointLoosest))) {
        return false;
      }
      refresh_interval = next_refresh_interval(state_, nonlocal_before, frozen_for,
                                               refresh_interval, residual_before);
      frozen_for = 0;
    } else {
      evaluate_mechanics(state_.network, state_.nonlocal, Stiffness::none, state_.mechanics);
      measure();
      if (!std::isfinite(summary_.max_net_force)) return false;
    }
    local_stiffness(state_.mechanics, mass, /*raise=*/true);
    if (relaxed()) {
      if (!evaluate_law(0.0)) return false;
      if (relaxed()) break;
    }
    lowest_energy = std::min(lowest_energy, state_.mechanics.energy);
    lowest_force = std::min(lowest_force, summary_.max_net_force);
    if (++window_iterations == kRelaxationWindow) {
      if (lowest_energy < (1.0 - kCreepProgress) * lowest_before_window ||
          lowest_force < kCreepForceProgress * lowest_force_before_window) {
        relaxation_budget_ += kRelaxationWindow;
        budget += kRelaxationWindow;
      }
      window_iterations = 0;
      lowest_before_window = lowest_energy;
      lowest_force_before_window = lowest_force;
    }
  }
  // After the surrogate the caller refreshes gNL and evaluates the model itself.
  if (surrogate) return true;
  relaxation_target_ *= 0.1;
  // The budget may have ended on a loose gNL: the model and criterion need the exact one
  // (one fixed-point iteration when the phase ended relaxed, already exact).
  if (!solve_nonlocal().converged) return false;
  evaluate_mechanics(state_.network, state_.nonlocal, kModel, state_.mechanics);
  measure();
  return true;
}

std::optional<EquilibriumSummary> FireNewton::remove_overlaps() {
  if (!state_.unloaded || summary_.max_net_force <= summary_.force_threshold) return {};
  // Below jamming the harmonic surrogate (mechanics.hpp, Potential) sheds the overlaps
  // the move created about twice as fast as the Hertz energy, whose stiffness vanishes
  // at contact; a packing without overlaps is the Hertz equilibrium there.
  evaluate_mechanics(state_.network, state_.nonlocal, Stiffness::none, state_.mechanics,
                     Potential::harmonic);
  if (!relax(Potential::harmonic)) {
    return finish(Termination::non_finite, "NaN or Inf in the positions or forces");
  }
  // gNL was frozen: the criterion holds only at the refreshed gNL.
  if (!refresh_nonlocal_and_model()) {
    return finish(Termination::no_nonlocal_equilibrium, failure_);
  }
  return {};
}

std::optional<EquilibriumSummary> FireNewton::termination() {
  if (!std::isfinite(summary_.max_net_force) || !state_.positions.allFinite()) {
    return finish(Termination::non_finite, "NaN or Inf in the positions or forces");
  }
  if (summary_.max_net_force <= summary_.force_threshold) {
    return finish(Termination::converged,
                  fmt::format("max net force {:.3e} N <= {:.3e} N", summary_.max_net_force,
                              summary_.force_threshold));
  }
  if (stop_requested()) {
    return finish(Termination::interrupted,
                  fmt::format("stop requested: max net force {:.3e} N > {:.3e} N",
                              summary_.max_net_force, summary_.force_threshold));
  }
  // With the FIRE budget spent nothing else can rescue a stalled Newton: give up after
  // kNoProgressSteps steps that did not lower the residual by 10 %.
  if (summary_.max_net_force < 0.9 * best_force_) {
    best_force_ = summary_.max_net_force;
    last_progress_ = summary_.iterations;
  }
  if (relaxation_budget_ <= 0 && summary_.iterations - last_progress_ >= kNoProgressSteps) {
    return finish(Termination::stalled,
                  fmt::format("no progress in {} Newton steps after the FIRE budget ({} "
                              "iterations) was spent: max net force {:.3e} N > {:.3e} N",
                              kNoProgressSteps, options_.relaxation_iterations,
                              summary_.max_net_force, summary_.force_threshold));
  }
  if (summary_.iterations >= options_.max_iterations) {
    return finish(
        Termination::max_iterations,
        fmt::format("no equilibrium after {} Newton steps: max net force {:.3e} N > "
                    "{:.3e} N",
                    summary_.iterations, summary_.max_net_force, summary_.force_threshold));
  }
  return {};
}

std::optional<EquilibriumSummary> FireNewton::newton_step() {
  ++summary_.iterations;
  const double force_before_step = summary_.max_net_force;
  const Eigen::VectorXd force = flat(state_.mechanics.net_force);
  // Inexact Newton: the linear tolerance tightens as the residual falls.
  const double forcing =
      std::min(options_.linear_tolerance, std::sqrt(summary_.max_net_force / initial_force_));
  const auto t0 = Clock::now();
  const CgResult direction = newton_direction(force, forcing);
  summary_.seconds_linear += seconds_since(t0);
  summary_.linear_iterations += direction.iterations;
  const TrustStep step = limit_to_trust(direction, force);
  const double ratio = trial_ratio(force, step);
  if (auto ended = accept_or_reject(force, step, ratio, force_before_step)) return ended;
  report_progress();
  return after_step();
}

void FireNewton::apply_model(const Eigen::VectorXd& v, Eigen::VectorXd& y) {
  if (coupled_) {
    const NonlocalTangent::Summary inner = tangent_.apply(state_.network, state_.mechanics, v, y);
    summary_.tangent_iterations += inner.iterations;
    if (inner.ok) return;
    coupled_ = false;
    ++summary_.tangent_failures;
  }
  apply_hessian(state_.network, state_.mechanics, v, y);
}

CgResult FireNewton::newton_direction(const Eigen::VectorXd& force, double forcing) {
  // The coupled model where the law has one and its linearised fixed point is stable;
  // where it is not (I - S indefinite), this step falls back to frozen gNL.
  coupled_ = options_.coupled_tangent && summary_.residual < kCoupledBelow &&
             tangent_.build(state_.network, state_.mechanics, law_);
  const int failures_before = summary_.tangent_failures;
  auto product = [&](const Eigen::VectorXd& v, Eigen::VectorXd& y) { apply_model(v, y); };
  const double tolerance = std::max(forcing, 1e-12);
  CgResult cg;
  if (coupled_) {
    // The exact Jacobian is not symmetric: GMRES, block-Jacobi preconditioned.
    const auto preconditioner = block_jacobi(state_.network, state_.mechanics);
    auto precondition = [&](const Eigen::VectorXd& v, Eigen::VectorXd& z) {
      apply_blocks(preconditioner, v, z);
    };
    // Levenberg-Marquardt: H + shift K_p, K_p the particle stiffness, damps the soft
    // modes along which a plain Newton step ran off at 40,000 spheres.
    auto shifted = [&](const Eigen::VectorXd& v, Eigen::VectorXd& y) {
      product(v, y);
      if (shift_ == 0.0) return;
      const Eigen::VectorXd& stiffness = state_.mechanics.particle_stiffness;
      for_each_index(v.size(), [&](Eigen::Index a) { y[a] += shift_ * stiffness[a / 3] * v[a]; });
    };
    detail::GmresResult krylov = detail::gmres(shifted, precondition, force, tolerance,
                                               options_.max_linear_iterations, kGmresRestart);
    cg.step = std::move(krylov.solution);
    cg.iterations = krylov.iterations;
    cg.converged = krylov.converged;
  } else {
    cg = truncated_cg(state_.network, state_.mechanics, product, force, tolerance,
                      options_.max_linear_iterations);
  }
  if (summary_.tangent_failures > failures_before) {
    // A failure inside the CG mixed the two models: solve again with the frozen one.
    summary_.linear_iterations += cg.iterations;
    cg = truncated_cg(state_.network, state_.mechanics, product, force, tolerance,
                      options_.max_linear_iterations);
  }
  return cg;
}

FireNewton::TrustStep FireNewton::limit_to_trust(const CgResult& direction,
                                                 const Eigen::VectorXd& force) {
  // The trust region bounds the displacement of each particle, not the norm of the whole
  // step (a 2-norm radius shrinks every particle's share as 1/sqrt(N)). The steepest-
  // descent direction is scaled as a whole; a Newton step has its large moves shortened
  // one by one, unless that spoils the descent.
  TrustStep limited;
  limited.step = direction.step;
  const double unscaled_move = largest_move(limited.step);
  auto scale_to_trust = [&]() {
    limited.step = direction.step * (trust_ / unscaled_move);
    limited.capped = true;
  };
  if (direction.steepest && unscaled_move > 0.0) {
    scale_to_trust();
  } else {
    limited.capped = cap_moves(limited.step, trust_);
  }
  apply_model(limited.step, hs_);
  limited.predicted = model_decrease(force, limited.step);
  if (limited.capped && !(limited.predicted > 0.0) && unscaled_move > 0.0) {
    scale_to_trust();
    apply_model(limited.step, hs_);
    limited.predicted = model_decrease(force, limited.step);
  }
  limited.move = largest_move(limited.step);
  return limited;
}

double FireNewton::model_decrease(const Eigen::VectorXd& force, const Eigen::VectorXd& step) const {
  if (!coupled_) return detail::dot(force, step) - 0.5 * detail::dot(step, hs_);
  const Eigen::VectorXd model_residual = force - hs_;
  return 0.5 * (detail::dot(force, force) - detail::dot(model_residual, model_residual));
}

double FireNewton::trial_ratio(const Eigen::VectorXd& force, const TrustStep& step) {
  // The trial point: at frozen gNL for the staggered model, at gNL solved there for the
  // coupled one (its model predicts the forces with gNL following).
  trial_positions_ = state_.positions;
  Eigen::Map<Eigen::VectorXd>(trial_positions_.data(), trial_positions_.size()) += step.step;
  std::swap(state_.positions, trial_positions_);
  refresh_network(state_, summary_);
  bool trial_solved = true;
  if (coupled_) {
    nonlocal_before_ = state_.nonlocal;
    trial_solved = solve_nonlocal().converged;
  }
  evaluate_mechanics(state_.network, state_.nonlocal, Stiffness::none, trial_);
  const double energy_now = state_.mechanics.energy;
  double actual = energy_now - trial_.energy;
  // Near convergence the energy difference drowns in round-off: use the trapezoidal
  // work of the forces along the step instead (exact for quadratics).
  if (coupled_) {
    actual = 0.5 * (detail::dot(force, force) -
                    detail::dot(flat(trial_.net_force), flat(trial_.net_force)));
  } else if (std::abs(step.predicted) < 1e-10 * std::abs(energy_now)) {
    actual = 0.5 * (detail::dot(force, step.step) + detail::dot(flat(trial_.net_force), step.step));
  }
  return step.predicted > 0.0 && trial_solved ? actual / step.predicted : -1.0;
}

std::optional<EquilibriumSummary> FireNewton::accept_or_reject(const Eigen::VectorXd& force,
                                                               const TrustStep& step, double ratio,
                                                               double force_before_step) {
  if (coupled_)
    shift_ = ratio < 0.25   ? std::max(4.0 * shift_, kLeastShift)
             : ratio > 0.75 ? (shift_ > 4.0 * kLeastShift ? 0.25 * shift_ : 0.0)
                            : shift_;
  if (ratio < 0.25) {
    trust_ = 0.25 * step.move;
  } else if (ratio > 0.75 && step.capped) {
    trust_ = std::min(2.0 * trust_, max_trust_);
  }
  // After an accepted step: capped or slow steps, one after another, mean Newton is far
  // from its quadratic regime; count them like rejections.
  auto count_accepted = [&]() {
    measure();
    const bool slow = summary_.max_net_force > kSlowStep * force_before_step;
    stalled_ = step.capped || slow ? stalled_ + 1 : 0;
  };
  bool accepted = ratio > 1e-4 && std::isfinite(trial_.energy);
  if (accepted && coupled_) {
    std::swap(state_.mechanics, trial_);
    evaluate_mechanics(state_.network, state_.nonlocal, kModel, state_.mechanics);
    count_accepted();
  } else if (coupled_) {
    // Back to the gNL of the restored positions (the refresh below carries it over a
    // rebuild of the network).
    state_.nonlocal.swap(nonlocal_before_);
  } else if (accepted) {
    const double force_before = std::sqrt(detail::dot(force, force));
    const double force_trial =
        std::sqrt(detail::dot(flat(trial_.net_force), flat(trial_.net_force)));
    nonlocal_before_ = state_.nonlocal;
    std::swap(state_.mechanics, trial_);
    if (NonlocalSummary nonlocal = solve_nonlocal(); !nonlocal.converged) {
      measure();
      return finish(Termination::no_nonlocal_equilibrium, nonlocal.message);
    }
    evaluate_mechanics(state_.network, state_.nonlocal, kModel, state_.mechanics);
    const Eigen::VectorXd refreshed = flat(state_.mechanics.net_force);
    const double force_after = std::sqrt(detail::dot(refreshed, refreshed));
    // The step is taken at frozen gNL; when refreshing gNL undoes more than the step
    // gained, the staggered iteration is overshooting (its Jacobian lacks dgNL/dx): the
    // step is rejected like one the energy refused. Never for Hertz.
    if (force_after > force_before && force_after > force_trial) {
      accepted = false;
      trust_ = std::min(trust_, 0.25 * step.move);
      state_.nonlocal.swap(nonlocal_before_);
    } else {
      count_accepted();
    }
  }
  if (!accepted) {
    ++summary_.rejected_steps;
    std::swap(state_.positions, trial_positions_);
    refresh_network(state_, summary_);
    // The trial may have rebuilt the network: re-evaluate at the restored positions.
    evaluate_mechanics(state_.network, state_.nonlocal, kModel, state_.mechanics);
    ++stalled_;
  }
  return {};
}

std::optional<EquilibriumSummary> FireNewton::after_step() {
  if (stalled_ >= kStallSteps && relaxation_budget_ > 0) {
    ++summary_.relaxation_phases;
    if (!relax(Potential::law)) {
      return finish(std::isfinite(summary_.max_net_force) ? Termination::no_nonlocal_equilibrium
                                                          : Termination::non_finite,
                    "relaxation failed: no nonlocal equilibrium or non-finite forces");
    }
    stalled_ = 0;
    trust_ = options_.trust_radius * radius_;
  } else if (trust_ < 1e-12 * radius_) {
    return finish(Termination::trust_region_collapsed,
                  fmt::format("trust radius below 1e-12 R with max net force {:.3e} N",
                              summary_.max_net_force));
  }
  return {};
}

}  // namespace

EquilibriumSummary solve_by_fire_newton(EquilibriumState& state, const ContactLaw& law,
                                        const EquilibriumOptions& options,
                                        const ProgressCallback& progress) {
  return FireNewton(state, law, options, progress).solve();
}

}  // namespace gcm::solver::detail
