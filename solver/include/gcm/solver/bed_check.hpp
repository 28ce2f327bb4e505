#pragma once
// The independent check of a bed under gravity (docs/physics.md §5): no overlaps,
// nothing outside the die, every sphere on the punch or on three supports that hold it.
#include <Eigen/Core>
#include <string>

namespace gcm::solver {

/// The independent verdict of check_bed on a bed under gravity -z.
struct StabilityReport {
  int particles = 0;
  int overlapping_pairs = 0;      ///< pairs with R_i + R_j - |x_i - x_j| > tolerance
  double max_overlap = 0.0;       ///< largest pair overlap, m (0 if none)
  int outside_die = 0;            ///< spheres with r + R > die_radius + tolerance
  double max_wall_overlap = 0.0;  ///< largest r + R - die_radius, m (0 if none)
  int below_punch = 0;            ///< spheres with z - R < -tolerance
  int on_punch = 0;               ///< spheres with |z - R| <= tolerance: stable by themselves
  int on_die_wall = 0;            ///< stable spheres whose only stable triples include the wall
  int unstable = 0;               ///< neither on the punch nor on a stable triple of supports
  int first_unstable = -1;        ///< index of the first unstable sphere, -1 if none
  double bed_height = 0.0;        ///< highest sphere surface, m
  double packing_fraction = 0.0;  ///< sum of sphere volumes / (pi die_radius^2 bed_height)
  bool ok = false;                ///< no overlap, nothing outside, nothing unstable
  std::string message;            ///< what failed, naming the first offending sphere
};

/// Checks a bed independently of how it was made: no pair overlap and no sphere
/// beyond the die wall or below the punch (z = 0) by more than `tolerance` (m, >= 0);
/// every sphere rests on the punch (|z - R| <= tolerance) or has three supports
/// (spheres or the die wall touching within tolerance) whose contact points form a
/// triangle crossed by the vertical ray down from its centre. That ray test is the
/// condition that gravity is a non-negative combination of the three contact normals
/// n_k (unit, from contact point to centre): e_z = sum lambda_k n_k, lambda_k >= -1e-9.
/// Cost: O(N) with a cell grid (plus the triples of each sphere's touching contacts).
/// Throws gcm::InputError when the sizes disagree or die_radius <= 0.
StabilityReport check_bed(const Eigen::Matrix3Xd& positions, const Eigen::VectorXd& radii,
                          double die_radius, double tolerance);

}  // namespace gcm::solver
