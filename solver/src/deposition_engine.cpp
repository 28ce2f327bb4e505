#include "deposition_engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "gcm/core/die.hpp"
#include "support_forces.hpp"

namespace gcm::solver::detail {
namespace {

// Where alpha C + beta S + gamma crosses zero along a circle path (see LineRoots).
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

// A diamond-angle key within the start window of a path, at either end of [0, 4).
inline bool near_start(double key) {
  return key < kStartWindow || key > 4.0 - kStartWindow;
}

// Whether a list of support ids holds `id`.
bool contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace

void DepositionEngine::find_touching(V3 x, std::vector<int>& out) const {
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
Cone DepositionEngine::solve_cone(V3 x, const std::vector<int>& touching,
                                  const std::vector<int>& forced) {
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
V3 DepositionEngine::project(V3 x, const Cone& cone) const {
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
bool DepositionEngine::build_path(V3 x, const Cone& cone, Path& path) {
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
Event DepositionEngine::fall_event(const Path& path, const std::vector<int>& touching) const {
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
void DepositionEngine::sample(const Path& path) {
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
bool DepositionEngine::sampled_entry(const Path& path, F&& f, bool touching, bool skip_near_start,
                                     Dir2& hit, bool& force) {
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

Event DepositionEngine::curve_event(const Path& path, const std::vector<int>& touching,
                                    const Cone& cone) {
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

DropOutcome DepositionEngine::drop(double radius, double x, double y, int max_moves) {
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

}  // namespace gcm::solver::detail
