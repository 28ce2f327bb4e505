#pragma once
// Punch and die-wall pressures (docs/physics.md §6.2), evaluated in the deformed
// configuration (the current punch separation H):
//
//   upper / lower punch  sum of P over the contacts with that punch / (pi D^2 / 4)
//   die wall             sum of P over the contacts with the die wall / (pi D H)
//
// Every contact of the frame counts (the frame holds those with g + gNL > 0): the
// pressure is the load the walls carry, not a statistic of "mechanical" contacts. At
// equilibrium the two punch forces are equal; their relative difference checks it.
#include "gcm/core/contact_set.hpp"
#include "gcm/core/die.hpp"

namespace gcm::analysis {

struct Pressures {
  double upper_punch = 0.0;  ///< Pa
  double lower_punch = 0.0;  ///< Pa
  /// (upper + lower) / 2, Pa: the punch pressure the laws are fitted to.
  double punch = 0.0;
  /// (upper - lower) / punch; 0 when both are 0.
  double relative_difference = 0.0;
  double die_wall = 0.0;           ///< Pa
  double upper_punch_force = 0.0;  ///< N
  double lower_punch_force = 0.0;  ///< N
  double die_wall_force = 0.0;     ///< N
  double height = 0.0;             ///< punch separation H, m
};

/// Pressures of one frame. O(M).
Pressures pressures(const ContactSet& contacts, const Die& die);

}  // namespace gcm::analysis
