#pragma once
// Ballistic deposition with restructuring of the initial bed (docs/physics.md §5):
// the Visscher-Bolsterli / Jullien-Meakin sequential model in the cylindrical die.
//
// Each sphere is dropped at a uniformly random (x, y) with r <= D/2 - R, above the
// bed. Gravity (-z) acts only here: the compaction mechanics later is weightless.
// The sphere moves quasi-statically and without friction along the steepest descent
// of its centre on the set of positions that touch its current supports:
//   - no support: it falls vertically to its first contact;
//   - one sphere: it rolls on it (its centre follows a great circle of the sphere of
//     radius R + R_k around the support) until it touches a second support, or it
//     reaches the support's equator and falls again;
//   - two supports: it rolls in their groove (a circle for two spheres; the
//     intersection of the cylinder r = D/2 - R with a sphere for the die wall and a
//     sphere) until it touches a third, or the force on one support vanishes and it
//     rolls on the other;
//   - three supports: it stops if the vertical through its centre passes inside the
//     triangle of the three contact points, otherwise it rolls off the unstable edge.
// The lower punch (z = 0) alone is a stable support. The die wall is a frictionless
// support like a sphere, with its contact point on the wall. Which supports carry
// force is decided, at every contact event, by projecting gravity on the cone of
// admissible motions (the contact forces are the non-negative multipliers): this is
// the triangle test when the sphere has three supports and the "roll off the edge"
// rule when it fails. Every event is solved to round-off (closed forms for spheres,
// the punch and groove forces on circles; bracketed bisection for the die wall and on
// the wall groove), so contacts are exact to round-off (measured: below 1e-13 R).
// Two supports never hold a sphere: at the lowest point of a groove one force would
// be negative, so the sphere leaves that support first.
//
// Determinism: std::mt19937_64 with uniforms built from its raw bits, and no libm
// transcendental function anywhere (only +, -, *, /, sqrt, which IEEE 754 rounds
// exactly), so a seed gives the same bed bit for bit with GCC or Clang at any -O
// level (verified: GCC 12 -O0/-O2, Clang 14 -O2 and -O3 -march=native), single-
// threaded. GCC builds that fuse a*b+c into FMA instructions (-march=native, even
// with -ffp-contract=off) give other, equally valid beds. (Radii drawn from a
// normal or lognormal law, draw_radii in bed_draws.hpp, also pass through erfc, log
// and exp.)
//
// Polydisperse beds: the spheres may have any radii, deposited in the order given.
// Contact distances are R + R_k, the cell grid has edge 2 R_max (so every possible
// contact lies in the neighbouring cells), the wall is at D/2 - R for each sphere,
// and the event tolerances are in units of R_max (contacts exact to round-off still
// hold far below 1e-9 R_min for size ratios R_max / R_min up to 10 and beyond).
//
// Example:
//   gcm::solver::DepositionOptions options{.die_radius = 5e-3, .seed = 7};
//   Eigen::VectorXd radii = Eigen::VectorXd::Constant(40000, 1.25e-4);
//   Eigen::Matrix3Xd positions;
//   auto summary = gcm::solver::deposit_ballistic(radii, options, positions);
//   if (!summary.ok()) throw std::runtime_error(summary.message);
//   auto check = gcm::solver::check_bed(positions, radii, options.die_radius, 1e-9 * 1.25e-4);
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

// The rest of the deposition's public interface: what to deposit, the bulk measure
// deposit_ballistic reports, and the bed check (included here so that one include serves).
#include "gcm/solver/bed_check.hpp"
#include "gcm/solver/bed_draws.hpp"
#include "gcm/solver/bulk_measure.hpp"

namespace gcm::solver {

/// Knobs of deposit_ballistic; the defaults suit the reference study.
struct DepositionOptions {
  /// Die radius D/2, m. > 0 and >= 3 x the largest sphere radius (so that a sphere
  /// touching the wall cannot also reach across the die; narrower dies are rejected:
  /// gcm::die_fits_deposition, gcm/core/die.hpp).
  double die_radius = 0.0;
  /// Seed of the std::mt19937_64 stream that draws the drop points. Any value.
  std::uint64_t seed = 1;
  /// Path segments (fall, roll, groove) one drop may take before the sphere is
  /// re-dropped at a new random point. >= 1. Real drops need fewer than ~50.
  int max_moves_per_particle = 10000;
  /// Re-drops of one sphere before the deposition gives up (status failed). >= 0.
  int max_redrops_per_particle = 100;

  /// Empty when valid, otherwise the field and the violated constraint.
  std::string validate() const;
};

/// How a deposition ended; each value documents its criterion.
enum class DepositionStatus {
  complete,       ///< every sphere was deposited and is stable
  invalid_input,  ///< options or radii failed validation (see message); nothing done
  failed,         ///< one sphere exceeded max_redrops_per_particle re-drops
};
std::string to_string(DepositionStatus status);

/// What deposit_ballistic did: counts, the resulting bed's height and density, time.
struct DepositionSummary {
  DepositionStatus status = DepositionStatus::invalid_input;
  std::string message;           ///< human-readable outcome
  int particles_requested = 0;   ///< radii.size()
  int particles = 0;             ///< spheres deposited (= requested when complete)
  std::int64_t total_moves = 0;  ///< path segments of all drops, re-drops included
  int max_moves = 0;             ///< most path segments one sphere needed (all its drops)
  int redrops = 0;               ///< drops abandoned after max_moves_per_particle
  int particles_redropped = 0;   ///< spheres that needed at least one re-drop
  int on_punch = 0;              ///< spheres resting on the lower punch
  int on_die_wall = 0;           ///< spheres whose three supports include the die wall
  double bed_height = 0.0;       ///< highest sphere surface above the lower punch, m
  /// Overall solid fraction: sum (4/3) pi R^3 / (pi (D/2)^2 bed_height).
  double packing_fraction = 0.0;
  /// Solid fraction of the bulk, 4 mean radii from the wall, the punch and the free
  /// surface (measure_bulk); NaN when the bed is too small to have a bulk.
  double bulk_packing_fraction = 0.0;
  double seconds = 0.0;  ///< wall time of the deposition (the bulk measure excluded)

  bool ok() const { return status == DepositionStatus::complete; }
  /// One line: status, particles, moves, re-drops, height, packing fractions, time.
  std::string brief_report() const;
};

/// Deposits radii.size() spheres one after the other, in that order, into the die
/// of radius options.die_radius with the lower punch at z = 0 (docs/physics.md §5).
/// radii: m, each finite and > 0 (monodisperse or drawn by the caller). positions is
/// resized to 3 x summary.particles: the centres, m, of the deposited spheres (all of
/// them when ok()). Invalid input is reported as status invalid_input, not thrown.
/// Cost: O(N) time and memory for beds of bounded aspect (uniform cell grid of edge
/// 2 max R over the die cross-section x height; each contact event inspects O(1)
/// cells); about 0.5 s for the 40,000-sphere reference bed (Release, one core).
DepositionSummary deposit_ballistic(const Eigen::VectorXd& radii, const DepositionOptions& options,
                                    Eigen::Matrix3Xd& positions);

/// The end of one drop (drop_sphere).
struct DropResult {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< final centre, m
  /// The supports it came to rest on: bed indices, kLowerPunch or kDieWall
  /// (gcm/core/die.hpp). One entry (kLowerPunch) or three.
  std::vector<int> supports;
  int moves = 0;        ///< path segments taken
  bool stable = false;  ///< false: max_moves was exhausted (position is where it stopped)
};

/// Drops one sphere of radius `radius` (m, > 0) at drop_xy (m, |drop_xy| <= die_radius
/// - radius) onto the fixed spheres `bed` (3 x M centres, m) with radii `bed_radii`,
/// in a die of radius die_radius (m, >= 3 x every radius) with the punch at z = 0.
/// The bed need not be stable; its spheres must not overlap the sphere's start above
/// them. `seed` only breaks exact ties (a sphere dropped exactly on top of another).
/// Throws gcm::InputError for invalid arguments. O(M) to build the cell grid.
/// This is the engine of deposit_ballistic, exposed for hand-made cases.
DropResult drop_sphere(const Eigen::Matrix3Xd& bed, const Eigen::VectorXd& bed_radii,
                       double die_radius, double radius, const Eigen::Vector2d& drop_xy,
                       int max_moves = 10000, std::uint64_t seed = 1);

}  // namespace gcm::solver
