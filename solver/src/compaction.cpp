#include "gcm/solver/compaction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "gcm/core/error.hpp"

namespace gcm::solver {
namespace {

Packing packing_of(const Frame& frame, const std::vector<Material>& materials) {
  Packing packing = frame.packing;
  packing.materials = materials;
  return packing;
}

// gNL warm start from a frame's contacts; both lists are sorted by (i, j).
void warm_start(const Frame& frame, EquilibriumState& state) {
  const ContactNetwork& network = state.network;
  const ContactSet& contacts = frame.contacts;
  state.nonlocal.assign(network.size(), 0.0);
  int k = 0;
  for (int c = 0; c < network.size(); ++c) {
    while (k < contacts.size() &&
           (contacts.i[k] < network.first[c] ||
            (contacts.i[k] == network.first[c] && contacts.j[k] < network.second[c]))) {
      ++k;
    }
    if (k < contacts.size() && contacts.i[k] == network.first[c] &&
        contacts.j[k] == network.second[c]) {
      state.nonlocal[c] = contacts.nonlocal[k];
    }
  }
}

// Affine prediction: stretch z about the lower punch to the new punch separation.
void predict(EquilibriumState& state, double z_upper) {
  const double ratio = (z_upper - state.die.z_lower) / state.die.height();
  state.positions.row(2) =
      ((state.positions.row(2).array() - state.die.z_lower) * ratio + state.die.z_lower).matrix();
  state.die.z_upper = z_upper;
}

// The frame met the absolute force floor `floor` (N): it carried no load, it is below
// jamming.
bool unloaded(const Frame& frame, double floor, const EquilibriumOptions& options) {
  const ContactSet& contacts = frame.contacts;
  double total = 0.0;
  int active = 0;
  for (int k = 0; k < contacts.size(); ++k) {
    if (contacts.force[k] > 0.0) {
      total += contacts.force[k];
      ++active;
    }
  }
  return active == 0 || options.force_tolerance * total / active <= floor;
}

}  // namespace

std::vector<double> punch_schedule(const Packing& packing, const Die& bed_die,
                                   const CompactionOptions& options) {
  const double initial_density = relative_density(packing, bed_die);
  std::vector<double> densities;
  if (options.schedule == Schedule::list) {
    densities = options.densities;
  } else {
    for (int k = 1; k <= options.steps; ++k) {
      densities.push_back(initial_density +
                          (options.final_relative_density - initial_density) * k / options.steps);
    }
  }
  const double final_density = densities.back();
  if (!(final_density > initial_density) || densities.front() <= initial_density) {
    throw InputError(fmt::format(
        "compaction: the densities must exceed the bed's relative density {:.6f} (final {:.6f})",
        initial_density, final_density));
  }
  std::vector<double> heights{bed_die.z_upper};
  const double final_height = height_for_density(packing, bed_die, final_density);
  for (int k = 1; k <= static_cast<int>(densities.size()); ++k) {
    if (options.schedule == Schedule::displacement) {
      const double fraction = static_cast<double>(k) / static_cast<double>(densities.size());
      heights.push_back(bed_die.z_upper +
                        (bed_die.z_lower + final_height - bed_die.z_upper) * fraction);
    } else {
      heights.push_back(bed_die.z_lower + height_for_density(packing, bed_die, densities[k - 1]));
    }
  }
  if (!options.skip.empty()) {
    const auto inside = [&](double z_upper) {
      Die die = bed_die;
      die.z_upper = z_upper;
      const double density = relative_density(packing, die);
      return density > options.skip[0] && density < options.skip[1];
    };
    if (inside(heights.back())) {
      throw InputError(fmt::format("compaction.skip ({}, {}) holds the final density {:.6f}",
                                   options.skip[0], options.skip[1], final_density));
    }
    // The bed's own height (index 0) is never a step.
    heights.erase(std::remove_if(heights.begin() + 1, heights.end(), inside), heights.end());
  }
  return heights;
}

Frame make_frame(const EquilibriumState& state, int step, std::string_view law_name,
                 double residual, bool converged) {
  Frame frame;
  frame.step = step;
  frame.die = state.die;
  frame.law = std::string(law_name);
  frame.residual = residual;
  frame.converged = converged;
  frame.packing.positions = state.positions;
  frame.packing.radii = state.network.radius;
  const ContactNetwork& network = state.network;
  const Mechanics& mechanics = state.mechanics;
  frame.contacts.reserve(mechanics.active_contacts);
  for (int c = 0; c < network.size(); ++c) {
    const double delta = network.gap[c] + state.nonlocal[c];
    if (!(delta > 0.0)) continue;
    frame.contacts.push_back(
        network.first[c], network.second[c], network.gap[c], state.nonlocal[c], mechanics.force[c],
        network.normal_force().contact_radius(network.reduced_radius[c], delta));
  }
  return frame;
}

Frame initial_frame(const Packing& packing, const Die& die, const ContactLaw& law,
                    const EquilibriumOptions& options) {
  EquilibriumState state(packing, die, law, options);
  const NonlocalSummary nonlocal = evaluate_state(state, law);
  const double mean = state.mechanics.mean_contact_force;
  const double residual = mean > 0.0 ? state.mechanics.max_net_force() / mean : 0.0;
  const bool converged = nonlocal.converged && state.mechanics.max_net_force() <=
                                                   std::max(options.force_tolerance * mean,
                                                            force_floor(state.network, options));
  Frame frame = make_frame(state, 0, law.name(), residual, converged);
  frame.packing.material = packing.material;
  frame.relative_density = relative_density(packing, die);
  return frame;
}

ReachUse reach_use(const ContactNetwork& network, std::span<const double> nonlocal, double reach) {
  if (nonlocal.size() != static_cast<std::size_t>(network.size())) {
    throw std::invalid_argument("reach_use: one gNL per contact expected");
  }
  ReachUse use;
  for (int c = 0; c < network.size(); ++c) {
    const double gap = network.gap[c];
    if (!(gap < 0.0 && gap + nonlocal[c] > 0.0)) continue;
    use.deepest_gap = std::max(use.deepest_gap, -gap);
    if (gap < -reach) ++use.beyond_reach;
  }
  return use;
}

bool compaction_step(const Frame& previous, const std::vector<Material>& materials, double z_upper,
                     const ContactLaw& law, const CompactionOptions& compaction,
                     const EquilibriumOptions& equilibrium, Frame& next, StepReport& report,
                     const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Packing packing = packing_of(previous, materials);
  report = StepReport{};
  report.step = previous.step + 1;
  for (int bisection = 0; bisection <= compaction.max_bisections; ++bisection) {
    const int substeps = 1 << bisection;
    report.substeps = substeps;
    EquilibriumState state(packing, previous.die, law, equilibrium);
    warm_start(previous, state);
    state.unloaded = unloaded(previous, force_floor(state.network, equilibrium), equilibrium);
    report.started_unloaded = state.unloaded;
    EquilibriumSummary total;
    ProgressCallback substep_progress;
    if (progress) {
      substep_progress = [&](const EquilibriumSummary& part) {
        EquilibriumSummary sum = total;
        accumulate(sum, part);
        progress(sum);
      };
    }
    bool ok = true;
    for (int sub = 1; sub <= substeps && ok; ++sub) {
      const double target =
          previous.die.z_upper + (z_upper - previous.die.z_upper) * sub / substeps;
      predict(state, target);
      const EquilibriumSummary summary =
          solve_equilibrium(state, law, equilibrium, substep_progress);
      accumulate(total, summary);
      ok = summary.converged();
    }
    report.equilibrium = total;
    // Bisection would only repeat the interrupted solve.
    if (!ok && total.termination == Termination::interrupted) break;
    if (!ok) continue;
    next = make_frame(state, report.step, law.name(), total.residual, true);
    next.packing.material = previous.packing.material;
    next.relative_density = relative_density(packing, state.die);
    report.upper_punch_force = state.mechanics.upper_punch_force;
    report.lower_punch_force = state.mechanics.lower_punch_force;
    report.die_wall_force = state.mechanics.die_wall_force;
    report.reach = reach_use(state.network, state.nonlocal, law.reach(packing.radii.mean()));
    // One fixed-point solve from the solution, on a copy: the count, not new bits.
    std::vector<double> nonlocal = state.nonlocal;
    report.clamped_angles = law.solve_nonlocal(state.network, nonlocal).clamped_angles;
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return true;
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return false;
}

}  // namespace gcm::solver
