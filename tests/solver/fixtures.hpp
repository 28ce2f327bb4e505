#pragma once
// Small packings for solver tests, in the reference units (R = 0.125 mm, E = 7 GPa).
#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/packing.hpp"

namespace gcm::test {

inline constexpr double kRadius = 1.25e-4;      // m
inline constexpr double kYoungModulus = 7.0e9;  // Pa

inline Material material(double poisson_ratio) {
  return Material{.young_modulus = kYoungModulus, .poisson_ratio = poisson_ratio};
}

inline Packing packing_of(const Eigen::Matrix3Xd& positions, double poisson_ratio,
                          double radius = kRadius) {
  Packing packing;
  packing.positions = positions;
  packing.radii = Eigen::VectorXd::Constant(positions.cols(), radius);
  packing.material.assign(positions.cols(), 0);
  packing.materials = {material(poisson_ratio)};
  return packing;
}

// A jittered simple-cubic arrangement of spheres inside a die of radius die_radius,
// layer spacing `spacing` (in radii), from z = R upward: a loose bed (rho about
// 0.45 for spacing 2.1) that passes through jamming when compacted. Seeded.
inline Packing loose_lattice(int layers, double die_radius, double spacing, double jitter,
                             double poisson_ratio, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::Vector3d> centres;
  const double step = spacing * kRadius;
  const int span = static_cast<int>(die_radius / step) + 1;
  for (int layer = 0; layer < layers; ++layer) {
    for (int a = -span; a <= span; ++a) {
      for (int b = -span; b <= span; ++b) {
        Eigen::Vector3d x(a * step, b * step, kRadius * 1.05 + layer * step);
        x += jitter * kRadius * Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
        if (std::hypot(x.x(), x.y()) + kRadius < die_radius * (1 - 1e-9)) centres.push_back(x);
      }
    }
  }
  Eigen::Matrix3Xd positions(3, static_cast<Eigen::Index>(centres.size()));
  for (std::size_t k = 0; k < centres.size(); ++k)
    positions.col(static_cast<Eigen::Index>(k)) = centres[k];
  return packing_of(positions, poisson_ratio);
}

// The die of a bed: punches at the lowest and highest sphere surfaces.
inline Die die_around(const Packing& packing, double die_radius) {
  const double low = (packing.positions.row(2).transpose() - packing.radii).minCoeff();
  const double high = (packing.positions.row(2).transpose() + packing.radii).maxCoeff();
  return Die{.radius = die_radius, .z_lower = low, .z_upper = high};
}

}  // namespace gcm::test
