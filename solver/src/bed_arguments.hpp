#pragma once
// The argument checks that the bed's measures share (check_bed, measure_bulk): a bed is
// `positions` (3 x n centres, m) with `radii` (n, m) in a die of radius `die_radius` (m).
// Each throws InputError "<caller>: ..." on the first rule broken.
#include <Eigen/Core>
#include <string_view>

namespace gcm::solver::detail {

/// As many centres as radii, and die_radius finite and > 0.
void check_bed_shape(std::string_view caller, const Eigen::Matrix3Xd& positions,
                     const Eigen::VectorXd& radii, double die_radius);

/// Centres finite, radii finite and > 0. For a non-empty bed (minCoeff of no radii is
/// undefined), after check_bed_shape.
void check_bed_values(std::string_view caller, const Eigen::Matrix3Xd& positions,
                      const Eigen::VectorXd& radii);

}  // namespace gcm::solver::detail
