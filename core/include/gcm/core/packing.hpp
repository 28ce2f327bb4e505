#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/material.hpp"

namespace gcm {

/// Spheres: centres, radii and a material index each. Sizes agree: positions is
/// 3 x N, radii and material have N entries, material[i] < materials.size().
struct Packing {
  Eigen::Matrix3Xd positions;       ///< centres, m
  Eigen::VectorXd radii;            ///< radii, m, > 0
  std::vector<int> material;        ///< index into materials, per particle
  std::vector<Material> materials;  ///< at least one

  int size() const { return static_cast<int>(radii.size()); }
  /// Sum of undeformed sphere volumes (4/3) pi R^3, m^3. O(N).
  double solid_volume() const;
  const Material& material_of(int particle) const { return materials[material[particle]]; }
  /// Empty when consistent, otherwise what is wrong (sizes, indices, non-finite values).
  std::string validate() const;
};

/// rho = solid volume / (punch area x punch separation), docs/physics.md §1
/// (undeformed volumes, so rho = 1 is not zero porosity).
double relative_density(const Packing& packing, const Die& die);

/// Punch separation H that gives relative density rho: H = V_s / (A rho), m.
double height_for_density(const Packing& packing, const Die& die, double relative_density);

}  // namespace gcm
