#pragma once
#include <numbers>

namespace gcm {

/// Wall ids used wherever a contact partner is a wall instead of a particle.
inline constexpr int kLowerPunch = -1;  ///< plane z = z_lower, outward normal -z
inline constexpr int kUpperPunch = -2;  ///< plane z = z_upper, outward normal +z
inline constexpr int kDieWall = -3;     ///< cylinder r = radius around the z axis

/// True for the wall ids above.
constexpr bool is_wall(int id) {
  return id < 0;
}

/// The rigid cylindrical die (axis z, centred on x = y = 0) and the two flat
/// punches, all in metres.
struct Die {
  double radius = 0.0;   ///< die radius D/2, m
  double z_lower = 0.0;  ///< lower punch plane, m
  double z_upper = 0.0;  ///< upper punch plane, m, > z_lower

  double height() const { return z_upper - z_lower; }
  double punch_area() const { return std::numbers::pi * radius * radius; }
  /// Lateral area of the die wall between the punches, m^2.
  double wall_area() const { return 2.0 * std::numbers::pi * radius * height(); }
  double volume() const { return punch_area() * height(); }
};

/// The die rule of ballistic deposition: the die radius D/2 must be at least this many
/// largest sphere radii R_max (so the die is at least this many largest particle diameters
/// wide), so that a sphere touching the wall cannot also reach across the die. The config
/// (gcm/io/config_io.hpp), gcm-deposit and solver::deposit_ballistic refuse narrower dies.
inline constexpr double kMinDepositionDieRadii = 3.0;

/// The narrowest die radius D/2, m, in which spheres up to `largest_radius` (R_max, m) can be
/// deposited: kMinDepositionDieRadii x R_max.
constexpr double min_deposition_die_radius(double largest_radius) {
  return kMinDepositionDieRadii * largest_radius;
}

/// Checks the die rule: true when a die of radius `die_radius` (D/2, m) is wide enough to
/// deposit spheres up to `largest_radius` (R_max, m), the bound itself included; false when
/// either is NaN. D/2 >= 3 R_max is the same test as D >= 6 R_max bit for bit (scaling by 2
/// is exact).
constexpr bool die_fits_deposition(double die_radius, double largest_radius) {
  return die_radius >= min_deposition_die_radius(largest_radius);
}

}  // namespace gcm
