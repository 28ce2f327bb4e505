#include "gcm/core/packing.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace gcm {
namespace {

// docs/physics.md §1: 40,000 spheres of R = 0.125 mm in a 10 mm die have a solid
// volume of 327.2492 mm^3; H(rho = 1) = 4.16667 mm and H(0.58) = 7.18391 mm.
TEST(RelativeDensity, ReferenceStudyHeights) {
  Packing packing;
  packing.radii = Eigen::VectorXd::Constant(40000, 0.125e-3);
  const Die die{.radius = 5e-3, .z_lower = 0.0, .z_upper = 1.0};
  EXPECT_NEAR(packing.solid_volume() * 1e9, 327.2492, 5e-4);
  EXPECT_NEAR(die.punch_area() * 1e6, 78.5398, 5e-5);
  EXPECT_NEAR(height_for_density(packing, die, 1.0) * 1e3, 4.16667, 5e-6);
  EXPECT_NEAR(height_for_density(packing, die, 0.58) * 1e3, 7.18391, 5e-6);
  const Die closed{.radius = 5e-3, .z_lower = 1e-3, .z_upper = 1e-3 + 4.16667e-3};
  EXPECT_NEAR(relative_density(packing, closed), 1.0, 1e-6);
}

TEST(Packing, ValidateNamesTheProblem) {
  Packing packing;
  packing.positions = Eigen::Matrix3Xd::Zero(3, 2);
  packing.radii = Eigen::VectorXd::Constant(2, 1.0);
  packing.material = {0, 1};
  packing.materials = {Material{.young_modulus = 1e9, .poisson_ratio = 0.3}};
  EXPECT_NE(packing.validate().find("material index"), std::string::npos);
  packing.material = {0, 0};
  EXPECT_EQ(packing.validate(), "");
  packing.radii[1] = -1.0;
  EXPECT_NE(packing.validate().find("radius"), std::string::npos);
}

}  // namespace
}  // namespace gcm
