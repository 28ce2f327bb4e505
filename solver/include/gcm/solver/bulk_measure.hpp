#pragma once
// The solid fraction of the bulk of a bed, away from its boundaries (docs/physics.md
// §6.1): deposit_ballistic reports it for the beds it makes.
#include <Eigen/Core>

namespace gcm::solver {

/// The bulk of a deposited bed and its solid fraction (measure_bulk).
struct BulkMeasure {
  double gap = 0.0;      ///< distance kept from every boundary, m (gap_radii x mean radius)
  double radius = 0.0;   ///< the region r <= radius, m (die_radius - gap)
  double z_lower = 0.0;  ///< ... and z_lower <= z <= z_upper, m (z_lower = gap)
  double z_upper = 0.0;  ///< surface height - gap, m
  double surface = 0.0;  ///< height of the free surface, m (see measure_bulk)
  int centres = 0;       ///< sphere centres inside the region
  /// Volume of the spheres inside the region (each sphere cut exactly by the planes,
  /// by the cylinder to about 1e-6 of its volume) over the region's volume. NaN when
  /// the region is empty.
  double packing_fraction = 0.0;
};

/// The solid fraction of the bulk of a bed on the lower punch z = 0 in a die of radius
/// die_radius (m): the coaxial cylinder gap_radii (> 0) mean radii away from the die
/// wall, the punch and the free surface (docs/physics.md §6.1's Gap = 4R, with the
/// mean radius as in the analysis). The free surface of a ballistic bed is rough over
/// a few diameters, so its highest sphere says little about where the dense bed ends:
/// its height is the median, over the square columns of side 2 x mean radius inside
/// the region's radius, of the highest sphere surface with its centre in the column.
/// Spheres must not overlap (their volumes are added). Throws InputError when the
/// sizes disagree or an argument is out of range. O(N).
BulkMeasure measure_bulk(const Eigen::Matrix3Xd& positions, const Eigen::VectorXd& radii,
                         double die_radius, double gap_radii = 4.0);

}  // namespace gcm::solver
