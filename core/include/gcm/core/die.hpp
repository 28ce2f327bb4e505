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

}  // namespace gcm
