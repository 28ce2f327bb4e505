#pragma once
// The compaction protocol: the upper punch moves down in load steps; each step is a
// static equilibrium started from an affine prediction of the previous frame.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "gcm/core/frame.hpp"
#include "gcm/core/options.hpp"
#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/equilibrium.hpp"

namespace gcm::solver {

/// How near the nonlocal law's cut-off came to mattering (docs/physics.md §3.4, "which pairs"):
/// the active contacts (g + gNL > 0) whose gap g < 0 was closed by gNL alone.
struct ReachUse {
  /// Active contacts with g < -reach: candidates only through the neighbour skin, so their
  /// force would change with it. Non-zero means law.near_gap is too small for the state.
  int beyond_reach = 0;
  double deepest_gap = 0.0;  ///< largest -g of an active contact, m; 0 when none has g < 0
};

/// ReachUse of a network at gNL `nonlocal` (one value per contact) for a law of `reach`
/// (m, ContactLaw::reach). Always zero for a local law. O(M).
ReachUse reach_use(const ContactNetwork& network, std::span<const double> nonlocal, double reach);

/// What one load step did.
struct StepReport {
  int step = 0;                    ///< 1..N
  int substeps = 1;                ///< 1, or 2^k after k bisections of a failed step
  EquilibriumSummary equilibrium;  ///< of the last substep (iterations summed over substeps)
  double upper_punch_force = 0.0;  ///< N
  double lower_punch_force = 0.0;  ///< N
  double die_wall_force = 0.0;     ///< N
  ReachUse reach{};                ///< of the converged state
  /// Entries of the nonlocal compliance whose sin(theta/2) was clamped in the converged
  /// state (law.min_half_angle_sine; docs/physics.md §3.2: clamp and count); 0 for a local law.
  int clamped_angles = 0;
  /// The previous frame met only the absolute force floor (below jamming): the solve
  /// started as EquilibriumState::unloaded.
  bool started_unloaded = false;
  double seconds = 0.0;  ///< wall time of the step
};

/// Upper punch positions z_upper[k], k = 0..N (k = 0: the bed's), m. The lower punch
/// stays. Displacement schedule: uniform in z_upper; density: uniform in rho; list:
/// the given densities (N = their count). Steps inside options.skip are then dropped
/// (N shrinks). Throws InputError when the final density is not above the bed's or
/// lies inside the skipped window. O(N + particles); with skip O(N x particles): each
/// height's relative_density, so the window's edges compare exactly as frames' densities.
std::vector<double> punch_schedule(const Packing& packing, const Die& bed_die,
                                   const CompactionOptions& options);

/// The frame of an equilibrium state: active contacts (g + gNL > 0) with their forces.
Frame make_frame(const EquilibriumState& state, int step, std::string_view law_name,
                 double residual, bool converged);

/// Evaluates forces at the bed's positions without moving anything: frame 0.
Frame initial_frame(const Packing& packing, const Die& die, const ContactLaw& law,
                    const EquilibriumOptions& options);

/// One load step from `previous` (positions, punches, gNL of its contacts: nothing
/// else, so a resumed run repeats an uninterrupted one bit for bit) to the upper punch
/// at `z_upper`. A step that does not converge is retried from `previous` with 2, 4,
/// ... 2^max_bisections sub-steps. On success returns true and sets `next`; otherwise
/// `report.equilibrium` says why. `progress` (optional) sees the step's summary so far
/// during the solves (counts summed over the sub-steps of the current attempt).
bool compaction_step(const Frame& previous, const std::vector<Material>& materials, double z_upper,
                     const ContactLaw& law, const CompactionOptions& compaction,
                     const EquilibriumOptions& equilibrium, Frame& next, StepReport& report,
                     const ProgressCallback& progress = {});

}  // namespace gcm::solver
