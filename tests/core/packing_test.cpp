#include "gcm/core/packing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

namespace gcm {
namespace {

// PHYSICS.md section 1: 40,000 spheres of R = 0.125 mm in a 10 mm die have a solid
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

// Spheres at random places in a box 20 diameters wide, numbered in random order (as
// deposition leaves them). After sort_spatially: the same spheres (position, radius and
// material travel together), consecutive spheres close in space (random order: a third
// of the box apart on average, ~7 diameters; a Morton curve through cells of one
// diameter: about 1.5), and sorting again changes nothing.
TEST(Packing, SortSpatiallyKeepsTheSpheresAndBringsNeighboursTogether) {
  constexpr int kCount = 8000;
  constexpr double kRadius = 0.5;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> coordinate(0.0, 20.0);
  Packing packing;
  packing.positions.resize(3, kCount);
  packing.radii.resize(kCount);
  packing.material.resize(kCount);
  packing.materials = {Material{.young_modulus = 1e9, .poisson_ratio = 0.3},
                       Material{.young_modulus = 2e9, .poisson_ratio = 0.3}};
  for (int p = 0; p < kCount; ++p) {
    packing.positions.col(p) << coordinate(random), coordinate(random), coordinate(random);
    packing.radii[p] = kRadius * (1.0 + 0.01 * (p % 7));
    packing.material[p] = p % 2;
  }
  using Sphere = std::tuple<double, double, double, double, int>;
  auto spheres = [](const Packing& q) {
    std::vector<Sphere> all;
    for (int p = 0; p < q.size(); ++p) {
      all.emplace_back(q.positions(0, p), q.positions(1, p), q.positions(2, p), q.radii[p],
                       q.material[p]);
    }
    std::sort(all.begin(), all.end());
    return all;
  };
  auto mean_step = [](const Packing& q) {
    double sum = 0.0;
    for (int p = 1; p < q.size(); ++p) sum += (q.positions.col(p) - q.positions.col(p - 1)).norm();
    return sum / (q.size() - 1);
  };
  const std::vector<Sphere> before = spheres(packing);
  EXPECT_GT(mean_step(packing), 5.0);
  sort_spatially(packing);
  EXPECT_EQ(spheres(packing), before);
  EXPECT_LT(mean_step(packing), 2.5);
  const Packing once = packing;
  sort_spatially(packing);
  EXPECT_EQ(packing.positions, once.positions);
  EXPECT_EQ(packing.material, once.material);
}

}  // namespace
}  // namespace gcm
