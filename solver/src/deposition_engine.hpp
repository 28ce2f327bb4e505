#pragma once
// The deposition engine (deposition.hpp, docs/physics.md §5): the deposited spheres,
// their cell grid, and one drop at a time along the steepest descent on its supports.
//
// Geometry. A sphere of radius R has its centre x in the feasible set
//   |x - c_k| >= d_k = R + R_k   (every deposited sphere k),
//   r = |x_xy| <= w = D/2 - R   (die wall),   z >= R   (lower punch).
// A support is a constraint held with equality; its unit normal n_k (pointing into
// the feasible side) is (x - c_k)/d_k, -x_xy/r for the wall, e_z for the punch. The
// quasi-static motion under gravity g = -e_z on supports T is the projection of g on
// the cone {v : n_k . v >= 0, k in T}: v = g + sum lambda_k n_k with lambda_k >= 0
// (the contact forces), lambda_k > 0 only where n_k . v = 0. With three supports
// v = 0 exactly when e_z = sum lambda_k n_k, lambda >= 0, which is the statement that
// the downward vertical through the centre crosses the triangle of contact points
// x - R n_k. The active supports (lambda_k > 0) fix the path until the next event:
//   none            vertical line                       x = x0 - t e_z
//   one sphere      great circle on |x - c| = d          x = c + a C + b S
//   two spheres     circle |x - c_i| = d_i, |x - c_j| = d_j
//   wall + sphere   r = w and |x - c| = d: on the cylinder, with beta the azimuth
//                   from c and u = z - c_z,  4 w rho_c sin^2(beta/2) + u^2 = K^2,
//                   an ellipse in (sin(beta/2), u) parameterised by (C, S).
// (C, S) is a unit vector, (1, 0) at the start of the path, turning positively with
// the motion; positions along a path are ordered by its "diamond angle" (a monotone,
// trigonometry-free stand-in for the angle). On circles every event is a root of
// alpha C + beta S + gamma = 0, solved in closed form: a new contact (|x - c_k|^2 - d_k^2
// is such a function), the punch, and the vanishing of a groove force. The
// wall on a circle and everything on the wall groove are found on dense samples with
// bisection, with a golden-section look at every sampled minimum so that a graze
// between two samples is not missed.
//
// Only sqrt and the four operations are used (no sin, cos, atan2), so results do not
// depend on the maths library: the same seed gives the same bed with any compiler
// that rounds every operation (no fused multiply-add; see deposition.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "cell_grid.hpp"
#include "deposition_vector.hpp"
#include "gcm/core/die.hpp"
#include "portable_random.hpp"

namespace gcm::solver::detail {

// Tolerances. Lengths are in units of the largest radius, the rest is dimensionless.

// Supports are constraints held within this distance: far above round-off (1e-14)
// and far below the 1e-9 R the bed must meet.
constexpr double kTouch = 1e-10;
// A touching constraint whose entry or exit lies within this angle (rad) or distance
// (radii) of the start of a path is at the start; sqrt(round-off) ~ 1e-8 must fit in.
constexpr double kStartWindow = 1e-6;
// Contact forces (per unit weight) and normal velocities below these are zero.
constexpr double kMultiplierTol = 1e-12;
constexpr double kVelocityTol = 1e-12;
// A cone velocity below this is an unstable equilibrium (exactly on top).
constexpr double kBalanced = 1e-12;
// Samples per quarter turn of a curved path, for events without a closed form. The
// sampled functions are smooth trigonometric-like on the scale of a radian.
constexpr int kSamplesPerQuarter = 32;
constexpr int kBisections = 60;
constexpr int kGoldenSteps = 48;
constexpr int kNone = std::numeric_limits<int>::min();

// ---------------------------------------------------------------------------------
// Cone projection: which supports carry the weight.

struct Cone {
  int count = 0;  // active supports
  std::array<int, 3> id{kNone, kNone, kNone};
  std::array<double, 3> lambda{};  // contact forces per unit weight
  V3 velocity;                     // projected gravity, |v| <= 1
  bool valid = false;              // false: no admissible subset (forced ones kept)
};

// ---------------------------------------------------------------------------------
// Paths.

enum class PathKind { fall, circle, wall_groove };

// alpha C + beta S + gamma along a circle path.
struct Line {
  double alpha = 0.0;
  double beta = 0.0;
  double gamma = 0.0;
};

struct Path {
  PathKind kind = PathKind::fall;
  V3 start;
  // circle: x = p + a C + b S, with |a| = |b| = radius and a . b = 0.
  V3 p;
  V3 a;
  V3 b;
  double radius = 0.0;
  // wall_groove: the sphere (centre c, contact distance d) and the ellipse.
  V3 c;
  double ch_x = 1.0;  // unit horizontal direction of c (beta = 0)
  double ch_y = 0.0;
  double kk = 0.0;     // K: half height of the ellipse
  double q = 0.0;      // K / (2 sqrt(w rho_c)) <= 1
  double w = 0.0;      // wall radius of the centre, D/2 - R
  Dir2 u0;             // (C, S) at the start
  double sigma = 1.0;  // direction of motion in the ellipse parameter
  int sphere = kNone;
  // End of the path (curved kinds): the equator or the lowest point.
  Dir2 end;
  double end_key = 0.0;
  // Groove forces on circle paths: the force on support release_id[k] has the sign of
  // release[k] (vanishing force = the sphere leaves that support).
  int releases = 0;
  std::array<Line, 2> release{};
  std::array<int, 2> release_id{kNone, kNone};

  V3 point(Dir2 u) const {
    if (kind == PathKind::circle) return p + u.c * a + u.s * b;
    // Rotate the start (C0, S0) by the path angle, in the direction of motion.
    const double cc = u0.c * u.c - sigma * u0.s * u.s;
    const double ss = u0.s * u.c + sigma * u0.c * u.s;
    const double half_sin = q * ss;  // sin(beta / 2)
    const double half_cos = std::sqrt(std::max(0.0, 1.0 - half_sin * half_sin));
    const double cos_b = 1.0 - 2.0 * half_sin * half_sin;
    const double sin_b = 2.0 * half_sin * half_cos;
    const double ex = cos_b * ch_x - sin_b * ch_y;
    const double ey = cos_b * ch_y + sin_b * ch_x;
    return {w * ex, w * ey, c.z + kk * cc};
  }
};

enum class EventKind { none, contact, release, end, force };

struct Event {
  EventKind kind = EventKind::none;
  double key = std::numeric_limits<double>::infinity();
  int id = kNone;
  Dir2 u;        // curved paths
  double t = 0;  // fall
};

// The entering root (alpha C + beta S + gamma decreasing through 0) and the exit root.
struct LineRoots {
  bool exist = false;
  Dir2 enter;
  Dir2 exit;
};

// ---------------------------------------------------------------------------------
// The deposition engine: deposited spheres, their grid, and one drop at a time.

struct DropOutcome {
  V3 x;
  std::array<int, 3> supports{kNone, kNone, kNone};
  int support_count = 0;
  int moves = 0;
  bool stable = false;
};

class DepositionEngine {
 public:
  DepositionEngine(double die_radius, double max_radius, int capacity, std::uint64_t seed)
      : die_radius_(die_radius),
        scale_(max_radius),
        grid_(die_radius, 2.0 * max_radius, capacity),
        random_(seed) {
    centres_.reserve(static_cast<std::size_t>(capacity));
    radii_.reserve(static_cast<std::size_t>(capacity));
  }

  void add(V3 x, double radius) {
    const int id = static_cast<int>(centres_.size());
    centres_.push_back(x);
    radii_.push_back(radius);
    grid_.insert(id, x);
    top_ = std::max(top_, x.z + radius);
  }

  PortableRandom& random() { return random_; }
  double top() const { return top_; }

  DropOutcome drop(double radius, double x, double y, int max_moves);

 private:
  // Constraint residual (>= 0 feasible, in metres) and unit normal at x.
  double residual(int id, V3 x) const {
    if (id == kLowerPunch) return x.z - radius_;
    if (id == kDieWall) return wall_ - std::sqrt(x.x * x.x + x.y * x.y);
    return norm(x - centres_[id]) - (radius_ + radii_[id]);
  }
  V3 normal(int id, V3 x) const {
    if (id == kLowerPunch) return kUp;
    if (id == kDieWall) {
      const double r = std::sqrt(x.x * x.x + x.y * x.y);
      return {-x.x / r, -x.y / r, 0.0};
    }
    return unit(x - centres_[id]);
  }
  double reach() const { return radius_ + scale_; }  // >= R + R_k for every k

  void find_touching(V3 x, std::vector<int>& out) const;
  Cone solve_cone(V3 x, const std::vector<int>& touching, const std::vector<int>& forced);
  V3 project(V3 x, const Cone& cone) const;
  bool build_path(V3 x, const Cone& cone, Path& path);
  Event fall_event(const Path& path, const std::vector<int>& touching) const;
  Event curve_event(const Path& path, const std::vector<int>& touching, const Cone& cone);
  void sample(const Path& path);
  template <typename F>
  bool sampled_entry(const Path& path, F&& f, bool touching, bool skip_near_start, Dir2& hit,
                     bool& force);

  double die_radius_;
  double scale_;  // largest radius: the length unit of the tolerances
  CellGrid grid_;
  PortableRandom random_;
  std::vector<V3> centres_;
  std::vector<double> radii_;
  double top_ = 0.0;
  // The current drop.
  double radius_ = 0.0;
  double wall_ = 0.0;  // D/2 - R
  // Scratch.
  std::vector<int> candidates_;
  std::vector<Dir2> samples_;
  std::vector<V3> sample_points_;
  std::vector<double> values_;
  std::vector<V3> normals_;
};

}  // namespace gcm::solver::detail
