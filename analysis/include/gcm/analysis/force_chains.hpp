#pragma once
// The strong force network of one frame, as segments to draw (the paper's force-chain
// figure): every contact whose normal force exceeds `ratio` times the frame's mean pair
// force (the paper draws f / f_av > 2.5, f_av the mean particle-particle force), a
// pair contact from the centre of particle i to the centre of particle j, a wall contact
// from the centre of particle i to its contact point on the wall (the foot of the centre
// on the punch plane, or its radial projection on the die cylinder).
//
//   ForceChains chains = force_chains(frame, 2.5);
//   for (const ChainSegment& s : chains.segments) draw(s.from, s.to, s.force / chains.mean_force);
//
// The mean is over the frame's particle-particle contacts (its active contacts, all with
// P > 0); wall contacts are drawn by the same threshold. The eps_tol threshold of the
// statistics does not enter.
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
  /// Mean normal force over the frame's pair contacts, N; NaN without any.
  double mean_force = std::numeric_limits<double>::quiet_NaN();
  double ratio = 0.0;                    ///< the threshold, in mean_force
  std::vector<ChainSegment> segments{};  ///< force > ratio x mean_force, in contact order
};

/// The strong network of `frame`: contacts above ratio x the mean pair force (ratio > 0;
/// frame, target_density and max_density left for the caller). O(M).
ForceChains force_chains(const Frame& frame, double ratio);

}  // namespace gcm::analysis
