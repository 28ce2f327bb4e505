#pragma once
// Options of the numerical solvers. They live in core because both the solver
// (which consumes them) and io (which reads them from a config and writes the
// resolved config) need them, and io may not depend on the solver. The in-class
// defaults are the documented defaults of gcm-simulate.
#include <cstdint>
#include <string>
#include <vector>

namespace gcm {

/// How a load step's equilibrium is found (gcm/solver/equilibrium.hpp).
enum class EquilibriumStrategy {
  /// Trust-region Newton with block-Jacobi truncated CG, FIRE relaxation where it stalls.
  fire_newton,
  /// Loaded packings: L-BFGS preconditioned by a sparse Cholesky factor of the convex
  /// contact stiffness, handing over to fire_newton if it stalls; unloaded ones (below
  /// jamming): fire_newton.
  preconditioned_lbfgs,
};
std::string to_string(EquilibriumStrategy strategy);
/// Throws InputError naming the allowed values.
EquilibriumStrategy equilibrium_strategy_from_string(const std::string& name);

/// How preconditioned_lbfgs applies the inverse of its shifted convex stiffness P.
enum class Preconditioner {
  cholesky,             ///< exact: a sparse Cholesky factor (CHOLMOD, supernodal)
  incomplete_cholesky,  ///< approximate: Eigen's incomplete Cholesky (ICT) of P
  block_jacobi,         ///< approximate: the inverses of P's 3x3 diagonal blocks
};
std::string to_string(Preconditioner preconditioner);
/// Throws InputError naming the allowed values.
Preconditioner preconditioner_from_string(const std::string& name);

/// Static equilibrium by Newton on the sparse stiffness (docs/physics.md §4.2, §4.3).
/// Forces are relative to the mean contact force and lengths to the mean radius, so that
/// one setting serves every bed size, material and load.
struct EquilibriumOptions {
  /// The solver's strategy (each enumerator says what it suits).
  EquilibriumStrategy strategy = EquilibriumStrategy::fire_newton;
  /// Converged when every particle's net force <= force_tolerance x mean contact force:
  /// a relative criterion, met alike at every load. Dimensionless, (0, 1e-2].
  double force_tolerance = 1e-9;
  /// ... or <= absolute_force_floor x E R^2 (mean E and R): an unloaded packing has no
  /// contact force to be relative to. Dimensionless, [0, 1e-6].
  double absolute_force_floor = 1e-12;
  /// Newton iterations before giving up, a bound on a solve that cannot converge. >= 1
  int max_iterations = 200;
  /// Largest relative residual of the inner linear solve (inexact Newton forcing term):
  /// an exact solve far from equilibrium is wasted, so it is tightened as the residual
  /// falls. Dimensionless, (0, 1).
  double linear_tolerance = 1e-2;
  /// Conjugate-gradient iterations per Newton step, a bound on one inner solve. >= 1
  int max_linear_iterations = 5000;
  /// Initial trust radius, the largest displacement of any one particle in a Newton
  /// step, because the Newton model holds only while the contacts stay as they are; it
  /// adapts up to 1 mean radius. Mean radii, (0, 1].
  double trust_radius = 0.05;
  /// Extra distance beyond the contact cut-off for the neighbour list, which is rebuilt
  /// when a particle moved more than half of it: a larger skin rebuilds less often and
  /// holds more pairs. Radii, (0, 2].
  double neighbour_skin = 0.3;
  /// FIRE relaxation iterations (damped dynamics, Bitzek et al. 2006) run when Newton
  /// stalls, as where contacts open and close in the rearrangements near jamming; only
  /// windows without progress are charged, so a packing that creeps on is not cut off
  /// (docs/physics.md §4.3). Iterations, [0, 1e7].
  int relaxation_iterations = 50000;
  /// FIRE hands back to Newton when max |net force| <= this x mean contact force, where
  /// Newton takes over again. Dimensionless, (0, 1).
  double relaxation_target = 1e-4;
  /// Under a nonlocal law, Newton's model near equilibrium is the exact Jacobian with
  /// dgNL/dx (gcm/solver/nonlocal_tangent.hpp), solved by GMRES, instead of holding gNL
  /// frozen over the step (the paper's staggered scheme), because the frozen model
  /// converges only linearly and can leave a step unsolved (bench/RESULTS.md, "From
  /// options.hpp (moved)"). No effect under Hertz (the same bits).
  bool coupled_tangent = true;
  /// preconditioned_lbfgs: how P^-1 is applied, exact or cheaper and approximate.
  Preconditioner preconditioner = Preconditioner::cholesky;
  /// preconditioned_lbfgs: the preconditioner P is the convex stiffness plus this shift x
  /// each particle's own stiffness (floored at 1e-3 of the mean): it bounds the moves of
  /// particles with fewer contacts than dimensions. Dimensionless, (0, 1e3].
  double preconditioner_shift = 1e-2;
  /// preconditioned_lbfgs: iterations between refactorisations of the preconditioner,
  /// fewer factorisations for a preconditioner that lags the contacts (also refactorised
  /// when a line search fails). >= 1
  int preconditioner_refresh = 50;
  /// preconditioned_lbfgs: correction pairs kept, more curvature for more memory (two 3N
  /// vectors each). [1, 100]
  int lbfgs_memory = 20;
  /// preconditioned_lbfgs: the largest move of one particle per iteration, a
  /// per-particle trust region for floppy particles. Mean radii, (0, 1].
  double lbfgs_largest_move = 0.05;
  /// Worker threads; 0 means all cores. Results do not depend on it (reductions are
  /// deterministic). [0, 1024]
  int threads = 0;

  std::string validate() const;
};

/// How the punch separation is scheduled between load steps.
enum class Schedule { displacement, density, list };
std::string to_string(Schedule schedule);
/// Throws InputError naming the allowed values on an unknown string.
Schedule schedule_from_string(const std::string& name);

/// The compaction protocol: the upper punch moves down in `steps` load steps.
struct CompactionOptions {
  int steps = 125;                             ///< load steps, >= 1
  double final_relative_density = 1.0;         ///< (initial density, 2]
  Schedule schedule = Schedule::displacement;  ///< uniform in punch displacement by default
  std::vector<double> densities;               ///< the schedule when schedule == list, increasing
  int max_bisections = 6;  ///< a failed step is retried with 2, 4, ... sub-steps. [0, 20]
  /// Empty, or {low, high} with 0 < low < high (relative densities): the scheduled steps
  /// whose relative density lies strictly between the two are not solved, so the step
  /// after the last density <= low goes straight to the first >= high, because small
  /// steps across the jamming point can creep for hours where one step crosses it
  /// (bench/RESULTS.md, "From options.hpp (moved)").
  std::vector<double> skip;

  std::string validate() const;
};

}  // namespace gcm
