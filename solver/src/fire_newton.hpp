#pragma once
// EquilibriumStrategy::fire_newton: trust-region Newton with block-Jacobi truncated CG
// (GMRES on the exact nonlocal Jacobian near equilibrium), FIRE relaxation where Newton
// stalls, the harmonic surrogate for unloaded packings (gcm/solver/equilibrium.hpp).
#include "gcm/solver/equilibrium.hpp"

namespace gcm::solver::detail {

/// The fire_newton strategy on `state`; a complete summary (threads, criterion, counts).
EquilibriumSummary solve_by_fire_newton(EquilibriumState& state, const ContactLaw& law,
                                        const EquilibriumOptions& options,
                                        const ProgressCallback& progress);

}  // namespace gcm::solver::detail
