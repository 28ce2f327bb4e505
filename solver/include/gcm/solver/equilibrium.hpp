#pragma once
// Static equilibrium of a packing in a die: sum of contact forces on every particle
// = 0, with the nonlocal terms solved alongside (paper, Algorithms 1 and 2).
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/options.hpp"
#include "gcm/core/packing.hpp"
#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/contact_network.hpp"
#include "gcm/solver/mechanics.hpp"

namespace gcm::solver {

/// How a solve ended; each value documents its criterion.
enum class Termination {
  converged,                ///< max |net force| <= max(force_tolerance x mean P, floor)
  max_iterations,           ///< EquilibriumOptions::max_iterations Newton steps without it
  no_nonlocal_equilibrium,  ///< the nonlocal fixed point has no solution at some iterate
  non_finite,               ///< NaN or Inf in positions or forces
  trust_region_collapsed,   ///< the trust radius fell below 1e-12 R: no descent possible
  stalled,      ///< FIRE budget spent, then 20 Newton steps without a 10 % lower residual
  interrupted,  ///< stop_requested() (stop_request.hpp) before the criterion was met
};
std::string to_string(Termination termination);

/// What a solve did and how well (returned by every solve; nothing hides in state).
struct EquilibriumSummary {
  Termination termination = Termination::max_iterations;
  std::string message;          ///< human-readable reason
  int iterations = 0;           ///< accepted + rejected Newton steps
  int rejected_steps = 0;       ///< trust-region rejections
  int force_evaluations = 0;    ///< evaluations of the forces (FIRE iterations included)
  int factorizations = 0;       ///< sparse Cholesky factorisations (preconditioned_lbfgs)
  int linear_iterations = 0;    ///< conjugate-gradient iterations, all steps
  int nonlocal_iterations = 0;  ///< fixed-point iterations, all calls
  int tangent_iterations = 0;   ///< inner CG iterations of the coupled model (nonlocal_tangent.hpp)
  int tangent_failures = 0;     ///< Newton steps that fell back to frozen gNL (I - S indefinite)
  int neighbour_rebuilds = 0;   ///< candidate-list rebuilds
  int relaxation_phases = 0;    ///< FIRE phases started after Newton stalled
  int relaxation_iterations = 0;    ///< FIRE iterations, all phases
  double initial_residual = 0.0;    ///< max |net force| / mean P at the start
  double residual = 0.0;            ///< max |net force| / mean P at the end (inf if no contact)
  double max_net_force = 0.0;       ///< N
  double mean_contact_force = 0.0;  ///< N
  double force_threshold = 0.0;     ///< N: the criterion in force units
  bool floor_criterion = false;     ///< converged through the absolute floor (unloaded packing)
  double seconds = 0.0;             ///< wall time of the solve
  double seconds_nonlocal = 0.0;    ///< ... of which in the nonlocal fixed point
  double seconds_linear = 0.0;      ///< ... of which in the linear solves
  int threads_requested = 0;        ///< EquilibriumOptions::threads (0 = all)
  int threads_used = 1;             ///< OpenMP threads actually used

  bool converged() const { return termination == Termination::converged; }
  /// One line: termination, iterations, residual, time.
  std::string brief_report() const;
};

/// `total` becomes `part` (its termination, criterion and residuals) with the counts and
/// seconds of both summed: a solve that went on from where `total`'s ended (a later
/// substep, or a strategy handing over).
void accumulate(EquilibriumSummary& total, const EquilibriumSummary& part);

/// The unknowns and their contact network: positions, punch positions, gNL per
/// candidate contact, and the mechanics at the last evaluation.
struct EquilibriumState {
  /// Network reach and skin follow the law and options; gNL starts at 0.
  EquilibriumState(const Packing& packing, const Die& die, const ContactLaw& law,
                   const EquilibriumOptions& options);

  Eigen::Matrix3Xd positions;  ///< m
  Die die;                     ///< punch positions are prescribed (displacement control)
  ContactNetwork network;
  std::vector<double> nonlocal;  ///< gNL per network contact, m
  Mechanics mechanics;           ///< at positions and nonlocal after a solve
  /// True when the packing carried no load before the last change of its boundary
  /// (the previous equilibrium met the absolute force floor): the solve then starts by
  /// removing overlaps on the harmonic surrogate. An optimisation only.
  bool unloaded = false;
};

/// Called during a solve with the summary so far (counts, residual, seconds): after
/// every Newton step and every kProgressEvery FIRE iterations. For progress display; it
/// must not touch the state.
using ProgressCallback = std::function<void(const EquilibriumSummary&)>;
inline constexpr int kProgressEvery = 1000;

/// Solves the state's equilibrium by options.strategy (gcm/core/options.hpp).
///
/// fire_newton: trust-region Newton on the frozen-gNL energy with gNL refreshed after
/// every accepted step (the paper's sequential strategy). The step solves H s = F by
/// preconditioned conjugate gradients (block Jacobi), truncated on negative curvature,
/// with a per-particle trust region, so rattlers, floppy modes and the indefinite
/// geometric stiffness never break it. Where Newton stalls (rearrangements at jamming)
/// FIRE relaxation takes over until Newton's model holds again. A state marked
/// `unloaded` first relaxes its overlaps on the harmonic surrogate (Potential).
/// Cost: O(M) per CG or FIRE iteration.
///
/// preconditioned_lbfgs: a loaded state is solved by L-BFGS with a sparse Cholesky
/// factor of the convex stiffness as its preconditioner (preconditioned_lbfgs.hpp), and
/// by fire_newton from where that stalls; an unloaded one by fire_newton. Cost per
/// iteration: a force evaluation and two triangular solves (O(N^(4/3)) for a 3D network),
/// and a factorisation (O(N^2)) every options.preconditioner_refresh iterations.
///
/// Deterministic for any thread count.
EquilibriumSummary solve_equilibrium(EquilibriumState& state, const ContactLaw& law,
                                     const EquilibriumOptions& options,
                                     const ProgressCallback& progress = {});

/// The absolute floor of the equilibrium criterion, N: options.absolute_force_floor x
/// the mean Young's modulus x the squared mean radius of the network's particles.
double force_floor(const ContactNetwork& network, const EquilibriumOptions& options);

/// Re-evaluates gNL and the mechanics at the state's positions (no motion): used to
/// report forces of a given configuration. Returns the fixed point's summary.
NonlocalSummary evaluate_state(EquilibriumState& state, const ContactLaw& law);

}  // namespace gcm::solver
