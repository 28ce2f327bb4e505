// Ballistic deposition with restructuring (docs/physics.md §5); see deposition.hpp.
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
#include "gcm/solver/deposition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/error.hpp"

// Fused multiply-adds would round differently from the separate operations.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

namespace gcm::solver {
namespace {

// ---------------------------------------------------------------------------------
// Small fixed-size vector arithmetic: explicit operation order keeps results
// independent of any library's vectorisation, and it is cheap in Debug builds.

struct V3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

constexpr V3 operator+(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
constexpr V3 operator-(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr V3 operator-(V3 a) {
  return {-a.x, -a.y, -a.z};
}
constexpr V3 operator*(double s, V3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
constexpr double dot(V3 a, V3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(V3 a) {
  return std::sqrt(dot(a, a));
}
inline V3 unit(V3 a) {
  return (1.0 / norm(a)) * a;
}
constexpr V3 kUp{0.0, 0.0, 1.0};

// A unit vector of the plane: the parameter of every curved path.
struct Dir2 {
  double c = 1.0;
  double s = 0.0;
};

inline Dir2 unit(double c, double s) {
  const double n = std::sqrt(c * c + s * s);
  return {c / n, s / n};
}

// Monotone in the angle of (c, s) over [0, 2 pi), mapped to [0, 4); about the angle
// itself near 0, so it resolves positions just after the start of a path.
inline double diamond(Dir2 u) {
  if (u.s >= 0.0) return u.c >= 0.0 ? u.s / (u.c + u.s) : 1.0 - u.c / (u.s - u.c);
  return u.c < 0.0 ? 2.0 - u.s / (-u.c - u.s) : 3.0 + u.c / (u.c - u.s);
}

// Point of the short arc from a to b (angle <= pi/2) at chord fraction w in [0, 1].
inline Dir2 along(Dir2 a, Dir2 b, double w) {
  return unit((1.0 - w) * a.c + w * b.c, (1.0 - w) * a.s + w * b.s);
}

// ---------------------------------------------------------------------------------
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
// Gram determinants below this mean parallel normals: the subset is not used.
constexpr double kMinGram = 1e-12;
// A cone velocity below this is an unstable equilibrium (exactly on top).
constexpr double kBalanced = 1e-12;
// Samples per quarter turn of a curved path, for events without a closed form. The
// sampled functions are smooth trigonometric-like on the scale of a radian.
constexpr int kSamplesPerQuarter = 32;
constexpr int kBisections = 60;
constexpr int kGoldenSteps = 48;
constexpr int kNone = std::numeric_limits<int>::min();

// ---------------------------------------------------------------------------------
// Random numbers with a portable output: the engine is fully specified by the
// standard, the uniform is built from its top 53 bits.

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // A uniform point of the disc of radius r (rejection keeps it trigonometry-free).
  std::array<double, 2> in_disc(double r) {
    for (;;) {
      const double x = 2.0 * uniform() - 1.0;
      const double y = 2.0 * uniform() - 1.0;
      if (x * x + y * y <= 1.0) return {r * x, r * y};
    }
  }
  // A uniform horizontal unit vector.
  V3 horizontal() {
    for (;;) {
      const auto p = in_disc(1.0);
      const double n2 = p[0] * p[0] + p[1] * p[1];
      if (n2 > 1e-4) {
        const double n = std::sqrt(n2);
        return {p[0] / n, p[1] / n, 0.0};
      }
    }
  }
  double sign() { return (engine_() >> 63) != 0 ? 1.0 : -1.0; }

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------------
// Cells over the die cross-section x height, grown upwards as the bed rises; each
// cell is a singly linked list through next_. Traversal order is deterministic.

class CellGrid {
 public:
  CellGrid(double die_radius, double edge, int capacity)
      : origin_(-die_radius), edge_(edge), next_(static_cast<std::size_t>(capacity), -1) {
    side_ = std::max(1, static_cast<int>(std::ceil(2.0 * die_radius / edge)));
  }

  void insert(int id, V3 x) {
    const int iz = layer(x.z);
    if (iz >= layers_) {
      layers_ = iz + 1;
      head_.resize(static_cast<std::size_t>(layers_) * side_ * side_, -1);
    }
    const std::size_t c = index(column(x.x), column(x.y), iz);
    next_[id] = head_[c];
    head_[c] = id;
  }

  // Calls visit(id) for every sphere whose centre may lie in the box [lo, hi].
  template <typename Visit>
  void visit(V3 lo, V3 hi, Visit&& visit_id) const {
    if (layers_ == 0 || hi.z < 0.0) return;
    const int x0 = column(lo.x);
    const int x1 = column(hi.x);
    const int y0 = column(lo.y);
    const int y1 = column(hi.y);
    const int z0 = std::min(layer(lo.z), layers_ - 1);
    const int z1 = std::min(layer(hi.z), layers_ - 1);
    for (int iz = z0; iz <= z1; ++iz) {
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) {
          for (int id = head_[index(ix, iy, iz)]; id >= 0; id = next_[id]) visit_id(id);
        }
      }
    }
  }

  // Visits layer by layer from the top; visit_layer(iz) returns false to stop.
  template <typename VisitLayer, typename Visit>
  void visit_column_downwards(V3 lo, V3 hi, VisitLayer&& keep_going, Visit&& visit_id) const {
    if (layers_ == 0 || hi.z < 0.0) return;
    const int x0 = column(lo.x);
    const int x1 = column(hi.x);
    const int y0 = column(lo.y);
    const int y1 = column(hi.y);
    for (int iz = std::min(layer(hi.z), layers_ - 1); iz >= 0; --iz) {
      if (!keep_going(iz)) return;
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) {
          for (int id = head_[index(ix, iy, iz)]; id >= 0; id = next_[id]) visit_id(id);
        }
      }
    }
  }

  double edge() const { return edge_; }

 private:
  int column(double v) const {
    const double k = std::floor((v - origin_) / edge_);
    return std::clamp(static_cast<int>(std::clamp(k, -1.0, 1e9)), 0, side_ - 1);
  }
  int layer(double z) const {
    const double k = std::floor(z / edge_);
    return static_cast<int>(std::clamp(k, 0.0, 1e9));
  }
  std::size_t index(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * side_ + iy) * side_ + ix;
  }

  double origin_;
  double edge_;
  int side_ = 1;
  int layers_ = 0;
  std::vector<int> head_;
  std::vector<int> next_;
};

// ---------------------------------------------------------------------------------
// Cone projection: which supports carry the weight.

struct Cone {
  int count = 0;  // active supports
  std::array<int, 3> id{kNone, kNone, kNone};
  std::array<double, 3> lambda{};  // contact forces per unit weight
  V3 velocity;                     // projected gravity, |v| <= 1
  bool valid = false;              // false: no admissible subset (forced ones kept)
};

// Solves the symmetric system G lambda = rhs of size m <= 3; false if near-singular.
bool solve_gram(int m, const std::array<V3, 3>& n, std::array<double, 3>& lambda) {
  if (m == 0) return true;
  if (m == 1) {
    lambda[0] = n[0].z;
    return true;
  }
  if (m == 2) {
    const double g = dot(n[0], n[1]);
    const double det = 1.0 - g * g;
    if (det < kMinGram) return false;
    lambda[0] = (n[0].z - g * n[1].z) / det;
    lambda[1] = (n[1].z - g * n[0].z) / det;
    return true;
  }
  // Three normals: e_z = N lambda with N = [n0 n1 n2], by Cramer's rule.
  const V3 c12 = cross(n[1], n[2]);
  const double det = dot(n[0], c12);
  if (det * det < kMinGram) return false;
  lambda[0] = dot(kUp, c12) / det;
  lambda[1] = dot(kUp, cross(n[2], n[0])) / det;
  lambda[2] = dot(kUp, cross(n[0], n[1])) / det;
  return true;
}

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

LineRoots roots(const Line& f) {
  LineRoots r;
  const double m2 = f.alpha * f.alpha + f.beta * f.beta;
  if (!(m2 > 0.0)) return r;
  const double disc = m2 - f.gamma * f.gamma;
  if (disc < 0.0) return r;
  const double d = std::sqrt(disc);
  r.exist = true;
  r.enter = unit(-f.gamma * f.alpha - d * f.beta, -f.gamma * f.beta + d * f.alpha);
  r.exit = unit(-f.gamma * f.alpha + d * f.beta, -f.gamma * f.beta - d * f.alpha);
  return r;
}

inline bool near_start(double key) {
  return key < kStartWindow || key > 4.0 - kStartWindow;
}

// ---------------------------------------------------------------------------------
// The deposition engine: deposited spheres, their grid, and one drop at a time.

struct DropOutcome {
  V3 x;
  std::array<int, 3> supports{kNone, kNone, kNone};
  int support_count = 0;
  int moves = 0;
  bool stable = false;
};

class Engine {
 public:
  Engine(double die_radius, double max_radius, int capacity, std::uint64_t seed)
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

  Random& random() { return random_; }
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
  Random random_;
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

bool contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

void Engine::find_touching(V3 x, std::vector<int>& out) const {
  out.clear();
  const double tol = kTouch * scale_;
  const double r = reach() + tol;
  grid_.visit(x - V3{r, r, r}, x + V3{r, r, r}, [&](int id) {
    if (residual(id, x) <= tol) out.push_back(id);
  });
  if (residual(kDieWall, x) <= tol) out.push_back(kDieWall);
  if (residual(kLowerPunch, x) <= tol) out.push_back(kLowerPunch);
}

// Projection of gravity on the cone of admissible velocities, by trying the subsets
// of the supports from the smallest (the answer is unique; the first subset meeting
// the optimality conditions is it). Forced supports (found to be entered at the start
// of a path: second-order contact) are kept in every subset.
Cone Engine::solve_cone(V3 x, const std::vector<int>& touching, const std::vector<int>& forced) {
  const int used = static_cast<int>(touching.size());
  std::vector<V3>& normals = normals_;
  normals.resize(touching.size());
  for (int k = 0; k < used; ++k) normals[k] = normal(touching[k], x);
  Cone best;
  for (int size = 0; size <= std::min(3, used); ++size) {
    std::array<int, 3> pick{0, 1, 2};
    // Enumerate the combinations pick[0] < ... < pick[size-1] of [0, used).
    for (;;) {
      bool has_forced = true;
      for (int f : forced) {
        bool in = false;
        for (int k = 0; k < size; ++k) in = in || touching[pick[k]] == f;
        has_forced = has_forced && in;
      }
      std::array<V3, 3> n{};
      for (int k = 0; k < size; ++k) n[k] = normals[pick[k]];
      std::array<double, 3> lambda{};
      if (has_forced && solve_gram(size, n, lambda)) {
        bool admissible = true;
        for (int k = 0; k < size; ++k) {
          if (lambda[k] < -kMultiplierTol && !contains(forced, touching[pick[k]])) {
            admissible = false;
          }
        }
        V3 v = -kUp;
        for (int k = 0; k < size; ++k) v = v + lambda[k] * n[k];
        if (size == 3) v = V3{};  // exact: three independent normals span space
        for (int j = 0; j < used && admissible; ++j) {
          bool in = false;
          for (int k = 0; k < size; ++k) in = in || pick[k] == j;
          if (!in && dot(normals[j], v) < -kVelocityTol) admissible = false;
        }
        if (admissible) {
          best.count = size;
          for (int k = 0; k < size; ++k) {
            best.id[k] = touching[pick[k]];
            best.lambda[k] = lambda[k];
          }
          best.velocity = v;
          best.valid = true;
          return best;
        }
      }
      // Next combination.
      int k = size - 1;
      while (k >= 0 && pick[k] == used - size + k) --k;
      if (k < 0) break;
      ++pick[k];
      for (int j = k + 1; j < size; ++j) pick[j] = pick[j - 1] + 1;
    }
  }
  return best;
}

// Gauss-Newton onto the active supports: they hold exactly (to round-off) afterwards.
V3 Engine::project(V3 x, const Cone& cone) const {
  const int m = cone.count;
  if (m == 0) return x;
  for (int iteration = 0; iteration < 4; ++iteration) {
    std::array<V3, 3> n{};
    std::array<double, 3> r{};
    double worst = 0.0;
    for (int k = 0; k < m; ++k) {
      n[k] = normal(cone.id[k], x);
      r[k] = residual(cone.id[k], x);
      worst = std::max(worst, std::abs(r[k]));
    }
    if (worst == 0.0) break;
    // x <- x - N^T (N N^T)^-1 r.
    if (m == 1) {
      x = x - r[0] * n[0];
    } else if (m == 2) {
      const double g = dot(n[0], n[1]);
      const double det = 1.0 - g * g;
      if (det < kMinGram) break;
      const double y0 = (r[0] - g * r[1]) / det;
      const double y1 = (r[1] - g * r[0]) / det;
      x = x - y0 * n[0] - y1 * n[1];
    } else {
      // Solve N^T dx = -r (three equations): dx = -(r0 (n1 x n2) + ...) / det.
      const double det = dot(n[0], cross(n[1], n[2]));
      if (det * det < kMinGram) break;
      const V3 dx = (1.0 / det) * (r[0] * cross(n[1], n[2]) + r[1] * cross(n[2], n[0]) +
                                   r[2] * cross(n[0], n[1]));
      x = x - dx;
    }
  }
  return x;
}

// Builds the path of the active supports from x; false for a degenerate geometry.
bool Engine::build_path(V3 x, const Cone& cone, Path& path) {
  path = Path{};
  path.start = x;
  const V3 v = cone.velocity;
  const bool balanced = norm(v) < kBalanced;
  int spheres = 0;
  bool wall = false;
  std::array<int, 3> sphere_ids{};
  for (int k = 0; k < cone.count; ++k) {
    if (cone.id[k] == kDieWall) {
      wall = true;
    } else if (cone.id[k] >= 0) {
      sphere_ids[spheres++] = cone.id[k];
    }
  }
  if (spheres == 0) {  // free fall, possibly sliding down the wall
    path.kind = PathKind::fall;
    return true;
  }
  if (spheres == 1 && !wall) {  // roll on one sphere along a great circle
    const V3 c = centres_[sphere_ids[0]];
    path.kind = PathKind::circle;
    path.p = c;
    path.a = x - c;
    path.radius = norm(path.a);
    const V3 n = (1.0 / path.radius) * path.a;
    V3 dir = balanced ? random_.horizontal() : v;
    dir = dir - dot(dir, n) * n;
    if (norm(dir) == 0.0) return false;
    path.b = path.radius * unit(dir);
    // End: the support's equator, where the contact force n_z vanishes.
    const LineRoots eq = roots(Line{path.a.z, path.b.z, 0.0});
    if (!eq.exist) return false;
    path.end = eq.enter;
    path.end_key = diamond(path.end);
    return true;
  }
  if (spheres == 2 && !wall) {  // groove of two spheres: a circle
    const int i = sphere_ids[0];
    const int j = sphere_ids[1];
    const V3 ci = centres_[i];
    const V3 axis_full = centres_[j] - ci;
    const double length = norm(axis_full);
    const V3 axis = (1.0 / length) * axis_full;
    const double di = radius_ + radii_[i];
    const double dj = radius_ + radii_[j];
    const double s = (di * di - dj * dj + length * length) / (2.0 * length);
    const double rho2 = di * di - s * s;
    if (!(rho2 > 0.0)) return false;
    const double rho = std::sqrt(rho2);
    const V3 q = ci + s * axis;
    V3 m = x - q;
    m = m - dot(m, axis) * axis;
    if (norm(m) == 0.0) return false;
    const V3 e1 = unit(m);
    V3 e2 = cross(axis, e1);
    const double along_v = dot(e2, v);
    if (balanced || along_v == 0.0) {
      e2 = random_.sign() * e2;
    } else if (along_v < 0.0) {
      e2 = -e2;
    }
    path.kind = PathKind::circle;
    path.p = q;
    path.a = rho * e1;
    path.b = rho * e2;
    path.radius = rho;
    // End: the lowest point of the circle (never reached with both forces positive).
    const double hz = std::sqrt(e1.z * e1.z + e2.z * e2.z);
    if (hz > 1e-15) {
      path.end = Dir2{-e1.z / hz, -e2.z / hz};
    } else {
      path.end = Dir2{-1.0, 0.0};  // horizontal circle: no descent, half a turn at most
    }
    path.end_key = diamond(path.end);
    // Forces: lambda_i ~ a_z rho + (L - s) m_z, lambda_j ~ s m_z - a_z rho, with the
    // radial unit m = C e1 + S e2 (balance of e_z projected on the normal plane).
    path.releases = 2;
    path.release_id = {i, j};
    path.release[0] = Line{(length - s) * e1.z, (length - s) * e2.z, axis.z * rho};
    path.release[1] = Line{s * e1.z, s * e2.z, -axis.z * rho};
    return true;
  }
  if (spheres == 1 && wall) {  // groove of the die wall and one sphere
    const int k = sphere_ids[0];
    const V3 c = centres_[k];
    const double d = radius_ + radii_[k];
    const double rho_c = std::sqrt(c.x * c.x + c.y * c.y);
    if (!(rho_c > 0.0)) return false;
    const double k2 = d * d - (wall_ - rho_c) * (wall_ - rho_c);
    if (!(k2 > 0.0)) return false;
    path.kind = PathKind::wall_groove;
    path.c = c;
    path.sphere = k;
    path.w = wall_;
    path.kk = std::sqrt(k2);
    path.q = std::min(1.0, path.kk / (2.0 * std::sqrt(wall_ * rho_c)));
    path.ch_x = c.x / rho_c;
    path.ch_y = c.y / rho_c;
    // Start: azimuth beta0 from c, half-angle sine, and the ellipse parameter.
    const double r = std::sqrt(x.x * x.x + x.y * x.y);
    const double cos_b = (x.x * path.ch_x + x.y * path.ch_y) / r;
    const double sin_b = (-x.x * path.ch_y + x.y * path.ch_x) / r;
    const double half_cos = std::sqrt(std::max(0.0, 0.5 * (1.0 + cos_b)));
    if (!(half_cos > 0.0)) return false;
    const double half_sin = sin_b / (2.0 * half_cos);
    path.u0 = unit((x.z - c.z) / path.kk, half_sin / path.q);
    // Direction: the motion along the curve that agrees with the cone velocity.
    // d/dtau of (C, S) is (-S, C); the azimuth moves at d beta = 2 q C / cos(beta/2).
    const double d_beta = 2.0 * path.q * path.u0.c / half_cos;
    const V3 tangent_b{-sin_b * path.ch_x - cos_b * path.ch_y,
                       -sin_b * path.ch_y + cos_b * path.ch_x, 0.0};
    const V3 tangent = (wall_ * d_beta) * tangent_b + V3{0.0, 0.0, -path.kk * path.u0.s};
    const double along_v = dot(tangent, v);
    path.sigma = (balanced || along_v == 0.0) ? random_.sign() : (along_v > 0.0 ? 1.0 : -1.0);
    const double rise = path.sigma * path.u0.s;  // > 0 when C decreases (descending)
    if (path.u0.c > 0.0 && rise >= 0.0) {
      path.end = Dir2{rise, path.u0.c};  // the sphere's equator (C = 0)
    } else {
      path.end = Dir2{-path.u0.c, rise};  // the lowest point (C = -1)
    }
    if (path.end.s == 0.0 && path.end.c >= 1.0) return false;
    path.end_key = diamond(path.end);
    return true;
  }
  return false;
}

// First contact of the vertical fall: closed form per sphere, scanned from the top.
Event Engine::fall_event(const Path& path, const std::vector<int>& touching) const {
  const V3 x0 = path.start;
  Event best;
  best.kind = EventKind::contact;
  best.id = kLowerPunch;
  best.t = x0.z - radius_;
  best.key = best.t;
  const double window = kStartWindow * scale_;
  const double r = reach();
  const double edge = grid_.edge();
  grid_.visit_column_downwards(
      x0 - V3{r, r, 0.0}, x0 + V3{r, r, r},
      [&](int iz) {
        // Spheres of layer iz and below touch at heights < (iz + 1) edge + reach.
        if (best.kind == EventKind::force) return false;
        return x0.z - best.t < (iz + 1) * edge + r;
      },
      [&](int id) {
        if (best.kind == EventKind::force) return;
        const V3 c = centres_[id];
        const double d = radius_ + radii_[id];
        const double dx = x0.x - c.x;
        const double dy = x0.y - c.y;
        const double h2 = dx * dx + dy * dy;
        if (h2 >= d * d) return;
        const double s = std::sqrt(d * d - h2);
        const double t_in = (x0.z - c.z) - s;
        const double t_out = (x0.z - c.z) + s;
        if (contains(touching, id)) {
          const bool in0 = std::abs(t_in) < window;
          const bool out0 = std::abs(t_out) < window;
          if (in0 && !out0) {  // sitting on it and falling into it: it must carry
            best.kind = EventKind::force;
            best.id = id;
            return;
          }
          if (in0 || t_in < 0.0) return;
        } else if (t_in < 0.0) {
          return;
        }
        if (t_in < best.t) {
          best.t = t_in;
          best.key = t_in;
          best.id = id;
        }
      });
  return best;
}

// Sample points of a curved path from its start to its end.
void Engine::sample(const Path& path) {
  samples_.clear();
  const std::array<Dir2, 4> quarter{Dir2{1, 0}, Dir2{0, 1}, Dir2{-1, 0}, Dir2{0, -1}};
  samples_.push_back(quarter[0]);
  for (int k = 0; k < 4; ++k) {
    const Dir2 from = quarter[k];
    const bool last = path.end_key <= k + 1.0 || k == 3;
    const Dir2 to = last ? path.end : quarter[(k + 1) % 4];
    for (int i = 1; i <= kSamplesPerQuarter; ++i) {
      samples_.push_back(along(from, to, static_cast<double>(i) / kSamplesPerQuarter));
    }
    if (last) break;
  }
  sample_points_.resize(samples_.size());
  for (std::size_t i = 0; i < samples_.size(); ++i) sample_points_[i] = path.point(samples_[i]);
}

// First point where f (a function of the position) goes from > 0 to <= 0 along the
// samples, refined by bisection to the last point with f > 0. A sampled local minimum
// above zero is refined by golden section so that a graze between samples is caught.
// touching: f ~ 0 at the start, which is skipped; if f is already negative at the
// first sample the constraint is entered at the start (force). skip_near_start drops
// roots inside the start window.
template <typename F>
bool Engine::sampled_entry(const Path& path, F&& f, bool touching, bool skip_near_start, Dir2& hit,
                           bool& force) {
  force = false;
  const std::size_t n = samples_.size();
  values_.resize(n);
  for (std::size_t i = 0; i < n; ++i) values_[i] = f(sample_points_[i]);
  const double tol = kTouch * scale_;
  if (touching && values_[1] < -tol) {
    force = true;
    return false;
  }
  auto value_at = [&](Dir2 u) { return f(path.point(u)); };
  auto bisect = [&](Dir2 lo, Dir2 hi) {  // f(lo) > 0 >= f(hi), short arc
    double w_lo = 0.0;
    double w_hi = 1.0;
    for (int it = 0; it < kBisections; ++it) {
      const double w = 0.5 * (w_lo + w_hi);
      if (value_at(along(lo, hi, w)) > 0.0) {
        w_lo = w;
      } else {
        w_hi = w;
      }
    }
    return along(lo, hi, w_lo);
  };
  const std::size_t first = touching ? 1 : 0;
  for (std::size_t i = first; i + 1 < n; ++i) {
    Dir2 found;
    bool have = false;
    if (values_[i] > 0.0 && values_[i + 1] <= 0.0) {
      found = bisect(samples_[i], samples_[i + 1]);
      have = true;
    } else if (i > first && values_[i] > 0.0 && values_[i + 1] > 0.0 &&
               values_[i] < values_[i - 1] && values_[i] <= values_[i + 1]) {
      // Golden section for the minimum on the arc (samples i-1, i+1).
      const Dir2 a = samples_[i - 1];
      const Dir2 b = samples_[i + 1];
      constexpr double kGolden = 0.6180339887498949;
      double lo = 0.0;
      double hi = 1.0;
      double w1 = hi - kGolden * (hi - lo);
      double w2 = lo + kGolden * (hi - lo);
      double f1 = value_at(along(a, b, w1));
      double f2 = value_at(along(a, b, w2));
      for (int it = 0; it < kGoldenSteps && std::min(f1, f2) > 0.0; ++it) {
        if (f1 < f2) {
          hi = w2;
          w2 = w1;
          f2 = f1;
          w1 = hi - kGolden * (hi - lo);
          f1 = value_at(along(a, b, w1));
        } else {
          lo = w1;
          w1 = w2;
          f1 = f2;
          w2 = lo + kGolden * (hi - lo);
          f2 = value_at(along(a, b, w2));
        }
      }
      if (std::min(f1, f2) <= 0.0) {
        const Dir2 inside = along(a, b, f1 <= 0.0 ? w1 : w2);
        found = bisect(a, inside);
        have = true;
      }
    }
    if (have) {
      if (skip_near_start && diamond(found) < kStartWindow) continue;
      hit = found;
      return true;
    }
  }
  return false;
}

Event Engine::curve_event(const Path& path, const std::vector<int>& touching, const Cone& cone) {
  Event best;
  best.kind = EventKind::end;
  best.u = path.end;
  best.key = path.end_key;
  auto offer = [&](EventKind kind, int id, Dir2 u) {
    const double key = diamond(u);
    if (key < best.key) {
      best.kind = kind;
      best.id = id;
      best.u = u;
      best.key = key;
    }
  };
  auto active = [&](int id) {
    for (int k = 0; k < cone.count; ++k) {
      if (cone.id[k] == id) return true;
    }
    return false;
  };
  const double r = reach();
  const bool sampled = path.kind == PathKind::wall_groove;
  // Everything the path can touch lies within reach of the circle (or of the sphere
  // the wall groove runs on).
  const V3 centre = sampled ? path.c : path.p;
  const double extent = (sampled ? radius_ + radii_[path.sphere] : path.radius) + r;
  if (sampled) sample(path);
  candidates_.clear();
  grid_.visit(centre - V3{extent, extent, extent}, centre + V3{extent, extent, extent},
              [&](int id) {
                if (!active(id)) candidates_.push_back(id);
              });
  for (int id : candidates_) {
    const V3 ck = centres_[id];
    const double dk = radius_ + radii_[id];
    const bool is_touching = contains(touching, id);
    if (!sampled) {
      // |x - c_k|^2 - d_k^2 on the circle.
      const V3 wv = path.p - ck;
      const Line f{2.0 * dot(path.a, wv), 2.0 * dot(path.b, wv),
                   dot(wv, wv) + path.radius * path.radius - dk * dk};
      const LineRoots rt = roots(f);
      if (!rt.exist) continue;
      const double key_in = diamond(rt.enter);
      if (is_touching) {
        const bool in0 = near_start(key_in);
        const bool out0 = near_start(diamond(rt.exit));
        if (in0 && !out0) {
          best.kind = EventKind::force;
          best.id = id;
          return best;
        }
        if (in0) continue;  // grazing at the start
      }
      if (key_in <= path.end_key) offer(EventKind::contact, id, rt.enter);
    } else {
      // Cheap rejection: the groove stays on the sphere |x - c| = d.
      if (norm(ck - path.c) > radius_ + radii_[path.sphere] + dk) continue;
      Dir2 hit;
      bool force = false;
      const auto f = [&](V3 x) { return norm(x - ck) - dk; };
      if (sampled_entry(path, f, is_touching, false, hit, force)) {
        offer(EventKind::contact, id, hit);
      } else if (force) {
        best.kind = EventKind::force;
        best.id = id;
        return best;
      }
    }
  }
  // Lower punch.
  if (!sampled) {
    if (path.p.z - path.radius < radius_ + kTouch * scale_) {
      const LineRoots rt = roots(Line{path.a.z, path.b.z, path.p.z - radius_});
      if (rt.exist && diamond(rt.enter) <= path.end_key) {
        offer(EventKind::contact, kLowerPunch, rt.enter);
      }
    }
  } else if (path.c.z - path.kk < radius_ + kTouch * scale_) {
    Dir2 hit;
    bool force = false;
    if (sampled_entry(
            path, [&](V3 x) { return x.z - radius_; }, false, false, hit, force)) {
      offer(EventKind::contact, kLowerPunch, hit);
    }
  }
  // Die wall, on circle paths that come near it.
  if (!sampled) {
    const double pr = std::sqrt(path.p.x * path.p.x + path.p.y * path.p.y);
    if (pr + path.radius > wall_ - kTouch * scale_) {
      sample(path);
      Dir2 hit;
      bool force = false;
      const auto f = [&](V3 x) { return wall_ - std::sqrt(x.x * x.x + x.y * x.y); };
      if (sampled_entry(path, f, contains(touching, kDieWall), false, hit, force)) {
        offer(EventKind::contact, kDieWall, hit);
      } else if (force) {
        best.kind = EventKind::force;
        best.id = kDieWall;
        return best;
      }
    }
  }
  // Vanishing groove forces.
  for (int k = 0; k < path.releases; ++k) {
    const Line& f = path.release[k];
    if (!(f.alpha + f.gamma > 0.0)) continue;  // no force at the start (forced support)
    const LineRoots rt = roots(f);
    if (!rt.exist) continue;
    const double key = diamond(rt.enter);
    if (key >= kStartWindow && key <= path.end_key)
      offer(EventKind::release, path.release_id[k], rt.enter);
  }
  if (sampled) {
    // The wall carries force while the sphere is radially inside: e_r . (x - c) > 0.
    const V3 c = path.c;
    const auto f = [&](V3 x) {
      const double rr = std::sqrt(x.x * x.x + x.y * x.y);
      return (x.x * (x.x - c.x) + x.y * (x.y - c.y)) / rr;
    };
    if (f(path.start) > 0.0) {
      Dir2 hit;
      bool force = false;
      if (sampled_entry(path, f, false, true, hit, force)) offer(EventKind::release, kDieWall, hit);
    }
  }
  return best;
}

DropOutcome Engine::drop(double radius, double x, double y, int max_moves) {
  radius_ = radius;
  wall_ = die_radius_ - radius;
  DropOutcome out;
  V3 pos{x, y, top_ + radius};  // above every deposited sphere
  std::vector<int> touching;
  std::vector<int> forced;
  for (;;) {
    find_touching(pos, touching);
    out.x = pos;
    if (contains(touching, kLowerPunch)) {
      out.x.z = radius;
      out.supports[0] = kLowerPunch;
      out.support_count = 1;
      out.stable = true;
      return out;
    }
    const Cone cone = solve_cone(pos, touching, forced);
    if (!cone.valid) return out;
    pos = project(pos, cone);
    out.x = pos;
    if (cone.count == 3) {
      bool stable = true;
      for (double l : cone.lambda) stable = stable && l >= -kMultiplierTol;
      if (!stable) return out;  // a forced support would pull: no admissible motion
      out.supports = cone.id;
      out.support_count = 3;
      out.stable = true;
      return out;
    }
    if (out.moves >= max_moves) return out;
    ++out.moves;
    Path path;
    if (!build_path(pos, cone, path)) return out;
    const Event event = path.kind == PathKind::fall ? fall_event(path, touching)
                                                    : curve_event(path, touching, cone);
    if (event.kind == EventKind::force) {
      // Entered at second order at the start: retry with it as a support.
      if (contains(forced, event.id) || forced.size() >= 2) return out;
      forced.push_back(event.id);
      continue;
    }
    forced.clear();
    if (event.kind == EventKind::none) return out;
    pos = path.kind == PathKind::fall ? path.start - V3{0.0, 0.0, event.t} : path.point(event.u);
  }
}

V3 to_v3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

std::string check_radii(const Eigen::VectorXd& radii, double die_radius) {
  for (Eigen::Index i = 0; i < radii.size(); ++i) {
    if (!std::isfinite(radii[i]) || radii[i] <= 0.0) {
      return fmt::format("radii[{}] must be finite and > 0 (got {})", i, radii[i]);
    }
  }
  if (radii.size() > 0 && die_radius < 3.0 * radii.maxCoeff()) {
    return fmt::format(
        "die_radius must be >= 3 x the largest radius (got {} m for a largest radius of {} m)",
        die_radius, radii.maxCoeff());
  }
  return {};
}

// ---------------------------------------------------------------------------------
// Radii and materials of a generated bed.

// Stream constants (odd, arbitrary): the materials' is the one gcm-simulate has always
// used, so existing beds keep their materials.
constexpr std::uint64_t kMaterialStream = 0x9E3779B97F4A7C15ull;
constexpr std::uint64_t kRadiusStream = 0xC2B2AE3D27D4EB4Full;

// Indices of `count` items with exact counts for the fractions (cumulative rounding,
// the last row takes the rest), then a Fisher-Yates shuffle on raw 64-bit draws (the
// modulo bias, below 1e-13 for any bed, is kept: it is part of the beds' definition).
std::vector<int> shuffled_counts(const std::vector<double>& fractions, int count,
                                 std::uint64_t stream_seed) {
  std::vector<int> index;
  index.reserve(static_cast<std::size_t>(std::max(count, 0)));
  double cumulative = 0.0;
  int assigned = 0;
  for (std::size_t m = 0; m < fractions.size(); ++m) {
    cumulative += fractions[m];
    const int until = m + 1 == fractions.size()
                          ? count
                          : std::min(count, static_cast<int>(std::lround(cumulative * count)));
    for (; assigned < until; ++assigned) index.push_back(static_cast<int>(m));
  }
  std::mt19937_64 random(stream_seed);
  for (int k = count - 1; k > 0; --k) {
    const auto pick = static_cast<int>(random() % static_cast<std::uint64_t>(k + 1));
    std::swap(index[k], index[pick]);
  }
  return index;
}

// ---------------------------------------------------------------------------------
// The bulk measure.

constexpr double kPi = 3.14159265358979323846;

// Volume of the sphere of radius r centred at height 0 below height h.
double cap_below(double h, double r) {
  if (h <= -r) return 0.0;
  if (h >= r) return 4.0 / 3.0 * kPi * r * r * r;
  const double a = h + r;
  return kPi * a * a * (3.0 * r - a) / 3.0;
}

// Area of the intersection of discs of radii a and b whose centres are d apart.
double lens_area(double a, double b, double d) {
  if (d >= a + b) return 0.0;
  if (d <= std::abs(a - b)) return kPi * std::min(a, b) * std::min(a, b);
  const double ca = std::clamp((d * d + a * a - b * b) / (2.0 * d * a), -1.0, 1.0);
  const double cb = std::clamp((d * d + b * b - a * a) / (2.0 * d * b), -1.0, 1.0);
  const double k = (-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b);
  return a * a * std::acos(ca) + b * b * std::acos(cb) - 0.5 * std::sqrt(std::max(0.0, k));
}

// Volume of the sphere (x, r) inside r_xy <= radius, z0 <= z <= z1: caps in z when it
// lies radially inside or outside, otherwise its horizontal slices' lens areas by
// composite Simpson in the polar angle (z = z_c - r cos t: the slices' radius r sin t
// is smooth in t, so the rule converges fast; 128 panels give about 1e-6).
double volume_inside(V3 x, double r, double radius, double z0, double z1) {
  const double rho = std::sqrt(x.x * x.x + x.y * x.y);
  if (rho - r >= radius) return 0.0;
  if (rho + r <= radius) return cap_below(z1 - x.z, r) - cap_below(z0 - x.z, r);
  const double lo = std::max(z0, x.z - r);
  const double hi = std::min(z1, x.z + r);
  if (hi <= lo) return 0.0;
  const double t0 = std::acos(std::clamp((x.z - lo) / r, -1.0, 1.0));
  const double t1 = std::acos(std::clamp((x.z - hi) / r, -1.0, 1.0));
  constexpr int kPanels = 128;
  const double h = (t1 - t0) / kPanels;
  double sum = 0.0;
  for (int k = 0; k <= kPanels; ++k) {
    const double t = t0 + k * h;
    const double weight = (k == 0 || k == kPanels) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    // dz = r sin t dt.
    sum += weight * lens_area(r * std::sin(t), radius, rho) * r * std::sin(t);
  }
  return sum * h / 3.0;
}

}  // namespace

// ---------------------------------------------------------------------------------

Eigen::VectorXd draw_radii(const RadiusDistribution& distribution, int count, std::uint64_t seed) {
  if (const std::string problem = distribution.validate(); !problem.empty()) {
    throw InputError("draw_radii: radius distribution: " + problem);
  }
  if (count < 0) throw InputError("draw_radii: count must be >= 0");
  Eigen::VectorXd radii(count);
  switch (distribution.type) {
    case RadiusDistributionType::monodisperse:
      radii.setConstant(distribution.radius);
      return radii;
    case RadiusDistributionType::table: {
      std::vector<double> fractions;
      for (const RadiusFraction& row : distribution.table) fractions.push_back(row.fraction);
      const std::vector<int> row = shuffled_counts(fractions, count, seed ^ kRadiusStream);
      for (int i = 0; i < count; ++i) radii[i] = distribution.table[row[i]].radius;
      return radii;
    }
    default: {
      std::mt19937_64 random(seed ^ kRadiusStream);
      for (int i = 0; i < count; ++i) {
        const double u = (static_cast<double>(random() >> 11) + 0.5) * 0x1.0p-53;
        radii[i] = distribution.quantile(u);
      }
      return radii;
    }
  }
}

std::vector<int> draw_materials(const std::vector<double>& fractions, int count,
                                std::uint64_t seed) {
  if (fractions.empty()) throw InputError("draw_materials: no fractions");
  for (double f : fractions) {
    if (!(std::isfinite(f) && f > 0.0)) {
      throw InputError("draw_materials: fractions must be finite and > 0");
    }
  }
  if (count < 0) throw InputError("draw_materials: count must be >= 0");
  return shuffled_counts(fractions, count, seed ^ kMaterialStream);
}

BulkMeasure measure_bulk(const Eigen::Matrix3Xd& positions, const Eigen::VectorXd& radii,
                         double die_radius, double gap_radii) {
  if (positions.cols() != radii.size()) {
    throw InputError("measure_bulk: " + std::to_string(positions.cols()) + " centres but " +
                     std::to_string(radii.size()) + " radii");
  }
  if (!std::isfinite(die_radius) || die_radius <= 0.0) {
    throw InputError("measure_bulk: die_radius must be finite and > 0");
  }
  if (!std::isfinite(gap_radii) || gap_radii <= 0.0) {
    throw InputError("measure_bulk: gap_radii must be finite and > 0");
  }
  BulkMeasure bulk;
  bulk.packing_fraction = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index n = radii.size();
  if (n == 0) return bulk;
  if (!positions.allFinite() || !radii.allFinite() || radii.minCoeff() <= 0.0) {
    throw InputError("measure_bulk: centres must be finite and radii finite and > 0");
  }
  const double mean_radius = radii.mean();
  bulk.gap = gap_radii * mean_radius;
  bulk.radius = die_radius - bulk.gap;
  bulk.z_lower = bulk.gap;
  if (bulk.radius <= 0.0) return bulk;
  // Free surface: median of the column tops.
  const double edge = 2.0 * mean_radius;
  const int side = std::max(1, static_cast<int>(std::ceil(2.0 * bulk.radius / edge)));
  std::vector<double> top(static_cast<std::size_t>(side) * static_cast<std::size_t>(side),
                          -std::numeric_limits<double>::infinity());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = positions(0, i);
    const double y = positions(1, i);
    if (x * x + y * y > bulk.radius * bulk.radius) continue;
    const int ix = std::clamp(static_cast<int>((x + bulk.radius) / edge), 0, side - 1);
    const int iy = std::clamp(static_cast<int>((y + bulk.radius) / edge), 0, side - 1);
    double& t = top[static_cast<std::size_t>(iy) * static_cast<std::size_t>(side) +
                    static_cast<std::size_t>(ix)];
    t = std::max(t, positions(2, i) + radii[i]);
  }
  std::vector<double> filled;
  for (double t : top) {
    if (std::isfinite(t)) filled.push_back(t);
  }
  if (filled.empty()) return bulk;
  const auto middle = filled.begin() + static_cast<std::ptrdiff_t>(filled.size() / 2);
  std::nth_element(filled.begin(), middle, filled.end());
  bulk.surface = *middle;
  bulk.z_upper = bulk.surface - bulk.gap;
  if (bulk.z_upper <= bulk.z_lower) return bulk;
  double solid = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const V3 x = to_v3(positions.col(i));
    const double r = radii[i];
    if (x.z + r <= bulk.z_lower || x.z - r >= bulk.z_upper) continue;
    solid += volume_inside(x, r, bulk.radius, bulk.z_lower, bulk.z_upper);
    if (x.x * x.x + x.y * x.y <= bulk.radius * bulk.radius && x.z >= bulk.z_lower &&
        x.z <= bulk.z_upper) {
      ++bulk.centres;
    }
  }
  bulk.packing_fraction = solid / (kPi * bulk.radius * bulk.radius * (bulk.z_upper - bulk.z_lower));
  return bulk;
}

std::string DepositionOptions::validate() const {
  if (!std::isfinite(die_radius) || die_radius <= 0.0) {
    return fmt::format("die_radius must be finite and > 0 (got {})", die_radius);
  }
  if (max_moves_per_particle < 1) {
    return fmt::format("max_moves_per_particle must be >= 1 (got {})", max_moves_per_particle);
  }
  if (max_redrops_per_particle < 0) {
    return fmt::format("max_redrops_per_particle must be >= 0 (got {})", max_redrops_per_particle);
  }
  return {};
}

std::string to_string(DepositionStatus status) {
  switch (status) {
    case DepositionStatus::complete:
      return "complete";
    case DepositionStatus::invalid_input:
      return "invalid_input";
    case DepositionStatus::failed:
      return "failed";
  }
  return "unknown";
}

std::string DepositionSummary::brief_report() const {
  return fmt::format(
      "deposition {}: {}/{} spheres, {} moves (max {} per sphere), {} re-drops, bed height "
      "{:.6g} m, packing fraction {:.4f} overall, {:.4f} bulk, {:.3f} s{}{}",
      to_string(status), particles, particles_requested, total_moves, max_moves, redrops,
      bed_height, packing_fraction, bulk_packing_fraction, seconds, message.empty() ? "" : ": ",
      message);
}

DepositionSummary deposit_ballistic(const Eigen::VectorXd& radii, const DepositionOptions& options,
                                    Eigen::Matrix3Xd& positions) {
  const auto clock_start = std::chrono::steady_clock::now();
  DepositionSummary summary;
  summary.particles_requested = static_cast<int>(radii.size());
  std::string problem = options.validate();
  if (problem.empty()) problem = check_radii(radii, options.die_radius);
  if (problem.empty() && radii.size() > std::numeric_limits<int>::max() / 2) {
    problem = "too many radii";
  }
  if (!problem.empty()) {
    summary.status = DepositionStatus::invalid_input;
    summary.message = problem;
    positions.resize(3, 0);
    return summary;
  }
  const int count = static_cast<int>(radii.size());
  const double max_radius = count > 0 ? radii.maxCoeff() : 1.0;
  Engine engine(options.die_radius, max_radius, count, options.seed);
  positions.resize(3, count);
  summary.status = DepositionStatus::complete;
  double solid = 0.0;
  for (int i = 0; i < count; ++i) {
    const double radius = radii[i];
    int redrops = 0;
    int moves = 0;
    DropOutcome outcome;
    for (;;) {
      const auto xy = engine.random().in_disc(options.die_radius - radius);
      outcome = engine.drop(radius, xy[0], xy[1], options.max_moves_per_particle);
      moves += outcome.moves;
      if (outcome.stable) break;
      ++redrops;
      if (redrops > options.max_redrops_per_particle) break;
    }
    summary.total_moves += moves;
    summary.max_moves = std::max(summary.max_moves, moves);
    summary.redrops += redrops;
    if (redrops > 0) ++summary.particles_redropped;
    if (!outcome.stable) {
      summary.status = DepositionStatus::failed;
      summary.message =
          fmt::format("sphere {} found no stable position in {} drops of {} moves each", i, redrops,
                      options.max_moves_per_particle);
      break;
    }
    engine.add(outcome.x, radius);
    positions.col(i) = Eigen::Vector3d(outcome.x.x, outcome.x.y, outcome.x.z);
    solid += radius * radius * radius;
    ++summary.particles;
    if (outcome.supports[0] == kLowerPunch) ++summary.on_punch;
    for (int k = 0; k < outcome.support_count; ++k) {
      if (outcome.supports[k] == kDieWall) ++summary.on_die_wall;
    }
  }
  positions.conservativeResize(3, summary.particles);
  summary.bed_height = engine.top();
  if (summary.bed_height > 0.0) {
    summary.packing_fraction =
        (4.0 / 3.0) * solid / (options.die_radius * options.die_radius * summary.bed_height);
  }
  if (summary.ok() && summary.redrops > 0) {
    summary.message = fmt::format("{} spheres needed a re-drop", summary.particles_redropped);
  }
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  summary.bulk_packing_fraction =
      measure_bulk(positions, radii.head(summary.particles), options.die_radius).packing_fraction;
  return summary;
}

DropResult drop_sphere(const Eigen::Matrix3Xd& bed, const Eigen::VectorXd& bed_radii,
                       double die_radius, double radius, const Eigen::Vector2d& drop_xy,
                       int max_moves, std::uint64_t seed) {
  if (bed.cols() != bed_radii.size()) {
    throw InputError("drop_sphere: bed has " + std::to_string(bed.cols()) + " centres but " +
                     std::to_string(bed_radii.size()) + " radii");
  }
  if (!std::isfinite(die_radius) || die_radius <= 0.0) {
    throw InputError("drop_sphere: die_radius must be finite and > 0");
  }
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw InputError("drop_sphere: radius must be finite and > 0");
  }
  Eigen::VectorXd all(bed_radii.size() + 1);
  all << bed_radii, radius;
  if (const std::string problem = check_radii(all, die_radius); !problem.empty()) {
    throw InputError("drop_sphere: " + problem);
  }
  if (!bed.allFinite()) throw InputError("drop_sphere: bed centres must be finite");
  if (!drop_xy.allFinite() || drop_xy.norm() > die_radius - radius) {
    throw InputError("drop_sphere: drop_xy must lie within die_radius - radius of the axis");
  }
  if (max_moves < 1) throw InputError("drop_sphere: max_moves must be >= 1");
  const int count = static_cast<int>(bed.cols());
  Engine engine(die_radius, all.maxCoeff(), count, seed);
  for (int k = 0; k < count; ++k) engine.add(to_v3(bed.col(k)), bed_radii[k]);
  const DropOutcome outcome = engine.drop(radius, drop_xy.x(), drop_xy.y(), max_moves);
  DropResult result;
  result.position = Eigen::Vector3d(outcome.x.x, outcome.x.y, outcome.x.z);
  result.supports.assign(outcome.supports.begin(),
                         outcome.supports.begin() + outcome.support_count);
  result.moves = outcome.moves;
  result.stable = outcome.stable;
  return result;
}

StabilityReport check_bed(const Eigen::Matrix3Xd& positions, const Eigen::VectorXd& radii,
                          double die_radius, double tolerance) {
  if (positions.cols() != radii.size()) {
    throw InputError("check_bed: " + std::to_string(positions.cols()) + " centres but " +
                     std::to_string(radii.size()) + " radii");
  }
  if (!std::isfinite(die_radius) || die_radius <= 0.0) {
    throw InputError("check_bed: die_radius must be finite and > 0");
  }
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    throw InputError("check_bed: tolerance must be finite and >= 0");
  }
  StabilityReport report;
  const int count = static_cast<int>(radii.size());
  report.particles = count;
  if (count == 0) {
    report.ok = true;
    return report;
  }
  if (!positions.allFinite() || !radii.allFinite() || radii.minCoeff() <= 0.0) {
    throw InputError("check_bed: centres must be finite and radii finite and > 0");
  }
  constexpr double kConeTol = 1e-9;
  const double max_radius = radii.maxCoeff();
  const double reach = 2.0 * max_radius + tolerance;
  CellGrid grid(die_radius, reach, count);
  std::vector<V3> x(static_cast<std::size_t>(count));
  double solid = 0.0;
  for (int i = 0; i < count; ++i) {
    x[i] = to_v3(positions.col(i));
    grid.insert(i, x[i]);
    report.bed_height = std::max(report.bed_height, x[i].z + radii[i]);
    solid += radii[i] * radii[i] * radii[i];
  }
  report.packing_fraction =
      report.bed_height > 0.0 ? (4.0 / 3.0) * solid / (die_radius * die_radius * report.bed_height)
                              : 0.0;
  std::vector<V3> normals;
  std::vector<int> partners;
  std::string first_problem;
  auto note = [&](const std::string& what) {
    if (first_problem.empty()) first_problem = what;
  };
  for (int i = 0; i < count; ++i) {
    const V3 xi = x[i];
    const double ri = radii[i];
    normals.clear();
    partners.clear();
    grid.visit(xi - V3{reach, reach, reach}, xi + V3{reach, reach, reach}, [&](int j) {
      if (j == i) return;
      const double dist = norm(xi - x[j]);
      const double overlap = ri + radii[j] - dist;
      if (overlap > tolerance && j > i) {
        ++report.overlapping_pairs;
        note(fmt::format("spheres {} and {} overlap by {:.3g} m", i, j, overlap));
      }
      if (j > i) report.max_overlap = std::max(report.max_overlap, overlap);
      if (std::abs(overlap) <= tolerance) {
        normals.push_back((1.0 / dist) * (xi - x[j]));
        partners.push_back(j);
      }
    });
    const double r = std::sqrt(xi.x * xi.x + xi.y * xi.y);
    const double wall_overlap = r + ri - die_radius;
    report.max_wall_overlap = std::max(report.max_wall_overlap, wall_overlap);
    if (wall_overlap > tolerance) {
      ++report.outside_die;
      note(fmt::format("sphere {} crosses the die wall by {:.3g} m", i, wall_overlap));
    }
    if (std::abs(wall_overlap) <= tolerance && r > 0.0) {
      normals.push_back(V3{-xi.x / r, -xi.y / r, 0.0});
      partners.push_back(kDieWall);
    }
    const double punch_gap = xi.z - ri;
    if (punch_gap < -tolerance) {
      ++report.below_punch;
      note(fmt::format("sphere {} is below the lower punch by {:.3g} m", i, -punch_gap));
    }
    if (std::abs(punch_gap) <= tolerance) {
      ++report.on_punch;
      continue;
    }
    // Some triple of touching supports with e_z in the cone of their normals.
    bool stable = false;
    bool without_wall = false;
    const int m = static_cast<int>(normals.size());
    for (int a = 0; a < m && !without_wall; ++a) {
      for (int b = a + 1; b < m && !without_wall; ++b) {
        for (int c = b + 1; c < m && !without_wall; ++c) {
          const std::array<V3, 3> n{normals[a], normals[b], normals[c]};
          std::array<double, 3> lambda{};
          if (!solve_gram(3, n, lambda)) continue;
          if (std::min({lambda[0], lambda[1], lambda[2]}) < -kConeTol) continue;
          stable = true;
          without_wall =
              partners[a] != kDieWall && partners[b] != kDieWall && partners[c] != kDieWall;
        }
      }
    }
    if (!stable) {
      ++report.unstable;
      if (report.first_unstable < 0) report.first_unstable = i;
      note(fmt::format("sphere {} has {} touching supports and no stable triple", i, m));
    } else if (!without_wall) {
      ++report.on_die_wall;
    }
  }
  report.max_overlap = std::max(0.0, report.max_overlap);
  report.max_wall_overlap = std::max(0.0, report.max_wall_overlap);
  report.ok = report.overlapping_pairs == 0 && report.outside_die == 0 && report.below_punch == 0 &&
              report.unstable == 0;
  report.message = report.ok ? "stable bed" : first_problem;
  return report;
}

}  // namespace gcm::solver
