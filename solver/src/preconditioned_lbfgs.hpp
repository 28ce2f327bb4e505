#pragma once
// EquilibriumStrategy::preconditioned_lbfgs: L-BFGS on the energy with the contact
// network's convex stiffness as the initial inverse Hessian (Packwood et al. 2016).
#include "gcm/solver/equilibrium.hpp"

namespace gcm::solver::detail {

/// Minimises the energy by L-BFGS (Nocedal & Wright, algorithm 7.4) whose initial
/// inverse Hessian is P^-1, P = the convex stiffness (Stiffness::convex) +
/// options.preconditioner_shift x each particle's stiffness, applied by its sparse
/// Cholesky factor; P is refactorised every options.preconditioner_refresh iterations
/// and after a failed line search. Each particle moves at most options.lbfgs_largest_move
/// radii per iteration. Backtracking Armijo line search on the energy (on the
/// trapezoidal work of the forces where the energy difference is below round-off).
/// Under a nonlocal law gNL is re-solved to law.tolerance after every step (the
/// staggered scheme). Sets summary.termination: converged, stalled (no progress in 200
/// iterations, or a line search failed with a fresh preconditioner: the caller hands
/// over), or an end the caller reports. Cost per iteration: one force evaluation (more
/// when the line search backtracks) and one pair of triangular solves.
void solve_by_preconditioned_lbfgs(EquilibriumState& state, const ContactLaw& law,
                                   const EquilibriumOptions& options,
                                   const ProgressCallback& progress, EquilibriumSummary& summary);

}  // namespace gcm::solver::detail
