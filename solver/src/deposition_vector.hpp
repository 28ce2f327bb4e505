#pragma once
// Small fixed-size vectors of the deposition and the bed check: V3 in space, Dir2 the
// unit vector that parameterises a curved path. An explicit operation order and only
// +, -, *, / and sqrt keep results independent of any library's vectorisation and of
// the maths library (deposition.hpp: determinism), and it is cheap in Debug builds.
#include <Eigen/Core>
#include <cmath>

// Fused multiply-adds would round differently from the separate operations: contraction
// is off for the rest of every file that includes this one.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

namespace gcm::solver::detail {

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

inline V3 to_v3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace gcm::solver::detail
