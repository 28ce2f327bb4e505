// docs/physics.md §7 V1-V3: Hertz coefficients, two spheres, the nonlocal compliance.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fixtures.hpp"
#include "gcm/solver/hertz.hpp"

namespace gcm::solver {
namespace {

using test::kRadius;
using test::material;

// Tables are given to 8 significant digits: compare to 5e-8 relative.
constexpr double kTableTolerance = 5e-8;
// N/mm^1.5 -> N/m^1.5
const double kPerMm15 = std::pow(1e-3, -1.5);

TEST(Kernels, HertzCoefficientsV1) {
  EXPECT_NEAR(hertz_pair_coefficient(material(0.35), kRadius, material(0.35), kRadius) / kPerMm15,
              1329.5347, 1329.5347 * kTableTolerance);
  EXPECT_NEAR(hertz_pair_coefficient(material(0.45), kRadius, material(0.45), kRadius) / kPerMm15,
              1462.9049, 1462.9049 * kTableTolerance);
  EXPECT_NEAR(hertz_wall_coefficient(material(0.35), kRadius) / kPerMm15, 3760.4919,
              3760.4919 * kTableTolerance);
  EXPECT_NEAR(hertz_wall_coefficient(material(0.45), kRadius) / kPerMm15, 4137.7199,
              4137.7199 * kTableTolerance);
  // Wall = 2 sqrt 2 x pair for equal spheres.
  EXPECT_NEAR(hertz_wall_coefficient(material(0.35), kRadius) /
                  hertz_pair_coefficient(material(0.35), kRadius, material(0.35), kRadius),
              2.0 * std::sqrt(2.0), 1e-12);
}

TEST(Kernels, TwoEqualSpheresV2) {
  const double n = hertz_pair_coefficient(material(0.35), kRadius, material(0.35), kRadius);
  const double reduced = kRadius / 2.0;
  struct Row {
    double overlap_mm, force_n, radius_mm;
  };
  for (const Row row : {Row{1e-5, 4.204358e-5, 7.905694e-4}, Row{0.01, 1.329535, 0.025},
                        Row{0.025, 5.255447, 3.952847e-2}}) {
    const double g = row.overlap_mm * 1e-3;
    EXPECT_NEAR(hertz_force(n, g), row.force_n, row.force_n * 5e-7);  // 7 digits in the table
    EXPECT_NEAR(contact_radius(reduced, g) * 1e3, row.radius_mm, row.radius_mm * 5e-7);
    // P = K a^3 with K = 4E/(3R(1-nu^2)) for equal spheres.
    const double k = 4.0 * test::kYoungModulus / (3.0 * kRadius * (1 - 0.35 * 0.35));
    EXPECT_NEAR(hertz_force(n, g), k * std::pow(contact_radius(reduced, g), 3),
                1e-12 * row.force_n);
  }
  EXPECT_EQ(hertz_force(n, -1e-9), 0.0);
  EXPECT_EQ(hertz_force_derivative(n, 0.0), 0.0);
}

TEST(Kernels, NonlocalComplianceV3) {
  const double angles[] = {60, 75, 90, 120, 150, 180};
  const double expected_mm_per_n[] = {-1.350543e-4, -2.193841e-5, 6.523994e-5,
                                      1.886090e-4,  2.591852e-4,  2.823863e-4};
  for (int k = 0; k < 6; ++k) {
    const double s = std::sin(angles[k] * std::numbers::pi / 360.0);
    const double c = nonlocal_compliance(material(0.35), kRadius, s) * 1e3;  // mm/N
    EXPECT_NEAR(c, expected_mm_per_n[k], std::abs(expected_mm_per_n[k]) * 5e-7) << angles[k];
  }
  // C E R is independent of E and R.
  const Material stiff{.young_modulus = 3.0 * test::kYoungModulus, .poisson_ratio = 0.35};
  EXPECT_NEAR(nonlocal_compliance(stiff, 2.0 * kRadius, 0.7) * 6.0,
              nonlocal_compliance(material(0.35), kRadius, 0.7), 1e-20);
}

// The compliance changes sign at theta* (78.447 deg for nu 0.35, 73.592 deg for 0.45).
TEST(Kernels, ComplianceSignChangeAngle) {
  for (const auto& [nu, degrees] : {std::pair{0.35, 78.447}, std::pair{0.45, 73.592}}) {
    const double below = std::sin((degrees - 0.001) * std::numbers::pi / 360.0);
    const double above = std::sin((degrees + 0.001) * std::numbers::pi / 360.0);
    EXPECT_LT(nonlocal_compliance(material(nu), kRadius, below), 0.0);
    EXPECT_GT(nonlocal_compliance(material(nu), kRadius, above), 0.0);
  }
}

}  // namespace
}  // namespace gcm::solver
