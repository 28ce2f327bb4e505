#pragma once
// The nonlocal law's options: its keys of the config's law section (docs/design.md §3.1),
// which the law parses itself (nonlocal_law.cpp).
#include <string>

namespace gcm {

/// The nonlocal fixed point gNL = A P(g + gNL) at given positions (docs/physics.md §3.5).
struct NonlocalOptions {
  /// Converged when max |gNL_new - gNL| <= tolerance x max(g + gNL) over active contacts. (0, 1e-3]
  double tolerance = 1e-12;
  /// Fixed-point iterations before giving up. >= 1
  int max_iterations = 500;
  /// Anderson acceleration depth (previous iterates kept); 0 = plain relaxed iteration. [0, 20]
  int anderson_depth = 6;
  /// Relaxation of the plain iteration, gNL <- (1-w) gNL + w T(gNL). (0, 1]
  double relaxation = 1.0;
  /// Near-neighbour gap h / R: pairs with a gap below h R are candidates, since gNL may
  /// close the gap (docs/physics.md §3.4, "which pairs"). [0, 1]
  double near_gap = 0.2;
  /// Smallest sin(theta/2) used in the compliance; smaller values are clamped and
  /// counted (theta -> 0 needs interpenetration far beyond the paper's range). (0, 0.5]
  double min_half_angle_sine = 0.05;
  /// gNL beyond this many radii means the iteration diverged: "no nonlocal equilibrium"
  /// (near the existence limit of V4, gNL reaches about 2 R). > 0
  double divergence_radii = 10.0;

  std::string validate() const;
};

}  // namespace gcm
