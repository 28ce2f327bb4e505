#pragma once
// The jammed window: the frames the paper's post-jamming laws are fitted to.
//
// Rule: a frame is jammed when its punch pressure is at least `threshold` (Pa); the
// window is the tail of the usable (converged) frames, in increasing density, after the
// last usable frame below the threshold. Below jamming the packing carries only the
// solver's residual forces (its floor is 1e-12 E R^2 per particle), so the punch pressure
// jumps by orders of magnitude at rho_c; a threshold of 1e-7 E/(1 - nu^2) sits far above
// the floor and is reached by Hertz contacts about 1e-4 above rho_c. Taking a tail (not
// every frame above the threshold) keeps an unloading or noisy frame below the threshold
// from splitting the window. The density of the last unjammed usable frame is a lower
// bound on rho_c: the coordination fit searches rho_c above it (laws.hpp).
#include <optional>
#include <span>
#include <vector>

namespace gcm::analysis {

struct JammedWindow {
  /// Indices into the series, in increasing density.
  std::vector<int> frames{};
  double threshold = 0.0;  ///< Pa
  /// Density of the last usable frame below the threshold (empty if the series starts
  /// jammed).
  std::optional<double> last_unjammed_density{};
};

/// density, punch_pressure and usable have one entry per frame (any order). O(n log n).
JammedWindow select_jammed(std::span<const double> density, std::span<const double> punch_pressure,
                           std::span<const char> usable, double threshold);

}  // namespace gcm::analysis
