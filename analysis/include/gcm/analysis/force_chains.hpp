#pragma once
// The strong force network of one frame, as segments to draw (the paper's force-chain
// figure): every contact whose normal force exceeds the frame's mean contact force, a
// pair contact from the centre of particle i to the centre of particle j, a wall contact
// from the centre of particle i to its contact point on the wall (the foot of the centre
// on the punch plane, or its radial projection on the die cylinder).
//
//   ForceChains chains = force_chains(frame);
//   for (const ChainSegment& s : chains.segments) draw(s.from, s.to, s.force / chains.mean_force);
//
// The mean is over every contact of the frame, pairs and walls alike (the frame's active
// contacts, all with P > 0); the eps_tol threshold of the statistics does not enter.
#include <array>
#include <limits>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/frame.hpp"

namespace gcm::analysis {

/// One contact of the strong network.
struct ChainSegment {
  std::array<double, 3> from{};  ///< centre of particle i, m
  std::array<double, 3> to{};    ///< centre of particle j or the contact point on the wall, m
  double force = 0.0;            ///< P, N
  int i = 0;                     ///< particle
  int j = 0;                     ///< partner particle, or a wall id (kLowerPunch ...)
};

struct ForceChains {
  /// Index of the frame in the run's frames; -1 when there is none (a run without
  /// frames, or ForceChains not filled in).
  int frame = -1;
  int step = 0;
  double relative_density = std::numeric_limits<double>::quiet_NaN();
  bool converged = false;
  /// The density the frame was chosen for (AnalysisOptions::chains_density).
  double target_density = std::numeric_limits<double>::quiet_NaN();
  /// The densest frame of the run (a target beyond it was not reached).
  double max_density = std::numeric_limits<double>::quiet_NaN();
  Die die{};
  int contacts = 0;  ///< all contacts of the frame
  /// Mean normal force over all contacts of the frame, N; NaN without contacts.
  double mean_force = std::numeric_limits<double>::quiet_NaN();
  std::vector<ChainSegment> segments{};  ///< force > mean_force, in contact order
};

/// The strong network of `frame` (frame, target_density and max_density left for the
/// caller). O(M).
ForceChains force_chains(const Frame& frame);

}  // namespace gcm::analysis
