#include "gcm/solver/equilibrium.hpp"

#include <fmt/format.h>
#include <omp.h>

#include "equilibrium_detail.hpp"
#include "fire_newton.hpp"
#include "preconditioned_lbfgs.hpp"

namespace gcm::solver {
namespace {

using detail::Clock;
using detail::refresh_network;
using detail::seconds_since;
using detail::solve_by_fire_newton;

double mean_young_modulus(const ContactNetwork& network) {
  double sum = 0.0;
  for (const auto& material : network.material) sum += material.young_modulus;
  return network.material.empty() ? 0.0 : sum / static_cast<double>(network.material.size());
}

}  // namespace

std::string to_string(Termination termination) {
  switch (termination) {
    case Termination::converged:
      return "converged";
    case Termination::max_iterations:
      return "max_iterations";
    case Termination::no_nonlocal_equilibrium:
      return "no_nonlocal_equilibrium";
    case Termination::non_finite:
      return "non_finite";
    case Termination::trust_region_collapsed:
      return "trust_region_collapsed";
    case Termination::stalled:
      return "stalled";
    case Termination::interrupted:
      return "interrupted";
  }
  return "?";
}

std::string EquilibriumSummary::brief_report() const {
  return fmt::format(
      "{}: {} Newton ({} rejected), {} CG ({} coupled-model inner), {} fixed-point "
      "iterations, residual {:.3e} (from {:.3e}), {:.3f} s",
      to_string(termination), iterations, rejected_steps, linear_iterations, tangent_iterations,
      nonlocal_iterations, residual, initial_residual, seconds);
}

EquilibriumState::EquilibriumState(const Packing& packing, const Die& die_, const ContactLaw& law,
                                   const EquilibriumOptions& options)
    : positions(packing.positions),
      die(die_),
      network(packing, law.reach(packing.radii.mean()),
              options.neighbour_skin * packing.radii.mean(), law.normal_force()) {
  network.rebuild(positions, die);
  nonlocal.assign(network.size(), 0.0);
}

double force_floor(const ContactNetwork& network, const EquilibriumOptions& options) {
  const double radius = detail::mean_radius(network);
  return options.absolute_force_floor * mean_young_modulus(network) * radius * radius;
}

NonlocalSummary evaluate_state(EquilibriumState& state, const ContactLaw& law) {
  EquilibriumSummary ignored;
  refresh_network(state, ignored);
  NonlocalSummary nonlocal = law.solve_nonlocal(state.network, state.nonlocal);
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::exact, state.mechanics);
  return nonlocal;
}

void accumulate(EquilibriumSummary& total, const EquilibriumSummary& part) {
  const EquilibriumSummary sum = total;
  total = part;
  total.iterations += sum.iterations;
  total.rejected_steps += sum.rejected_steps;
  total.force_evaluations += sum.force_evaluations;
  total.factorizations += sum.factorizations;
  total.linear_iterations += sum.linear_iterations;
  total.nonlocal_iterations += sum.nonlocal_iterations;
  total.tangent_iterations += sum.tangent_iterations;
  total.tangent_failures += sum.tangent_failures;
  total.neighbour_rebuilds += sum.neighbour_rebuilds;
  total.relaxation_phases += sum.relaxation_phases;
  total.relaxation_iterations += sum.relaxation_iterations;
  total.seconds += sum.seconds;
  total.seconds_linear += sum.seconds_linear;
  total.seconds_nonlocal += sum.seconds_nonlocal;
}

EquilibriumSummary solve_equilibrium(EquilibriumState& state, const ContactLaw& law,
                                     const EquilibriumOptions& options,
                                     const ProgressCallback& progress) {
  // Below jamming the packing sheds its overlaps by rearranging, which FIRE on the
  // harmonic surrogate does best (bench/RESULTS.md, round 18).
  if (options.strategy == EquilibriumStrategy::fire_newton || state.unloaded) {
    return solve_by_fire_newton(state, law, options, progress);
  }
  const auto start = Clock::now();
  EquilibriumSummary first;
  first.threads_requested = options.threads;
  if (options.threads > 0) omp_set_num_threads(options.threads);
  first.threads_used = omp_get_max_threads();
  detail::solve_by_preconditioned_lbfgs(state, law, options, progress, first);
  first.seconds = seconds_since(start);
  if (first.termination != Termination::stalled &&
      first.termination != Termination::trust_region_collapsed) {
    return first;
  }
  // Where L-BFGS stalls (or its preconditioner cannot be factorised), FIRE-Newton goes on
  // from its last point.
  const auto continued = [&](const EquilibriumSummary& so_far) {
    if (!progress) return;
    EquilibriumSummary sum = first;
    accumulate(sum, so_far);
    progress(sum);
  };
  EquilibriumSummary summary = first;
  accumulate(summary, solve_by_fire_newton(state, law, options, continued));
  summary.initial_residual = first.initial_residual;
  return summary;
}

}  // namespace gcm::solver
