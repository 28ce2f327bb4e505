// The die rule of ballistic deposition (gcm/core/die.hpp): D/2 >= 3 R_max, the bound
// itself allowed and NaN refused.
#include "gcm/core/die.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace gcm {
namespace {

TEST(DepositionDie, ThreeLargestRadiiTheBoundIncluded) {
  constexpr double kR = 1.25e-4;  // m
  const double bound = min_deposition_die_radius(kR);
  EXPECT_EQ(bound, 3.0 * kR);
  EXPECT_TRUE(die_fits_deposition(bound, kR));
  EXPECT_FALSE(die_fits_deposition(std::nextafter(bound, 0.0), kR));
  EXPECT_TRUE(die_fits_deposition(std::nextafter(bound, 1.0), kR));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(die_fits_deposition(nan, kR));
  EXPECT_FALSE(die_fits_deposition(bound, nan));
}

// The config and gcm-deposit used to test the diameter, D >= 6 R_max, and their messages
// give the bound as a diameter, 2 x min_deposition_die_radius: both the same bit for bit.
TEST(DepositionDie, TheRadiusRuleIsTheDiameterRuleBitForBit) {
  std::mt19937_64 random(27);
  std::uniform_real_distribution<double> exponent(-6.0, -1.0);
  for (int k = 0; k < 10000; ++k) {
    const double largest = std::pow(10.0, exponent(random));
    const double bound = 6.0 * largest;
    EXPECT_EQ(2.0 * min_deposition_die_radius(largest), bound) << largest;
    for (const double diameter : {bound, std::nextafter(bound, 0.0), std::nextafter(bound, 1.0)}) {
      EXPECT_EQ(die_fits_deposition(0.5 * diameter, largest), diameter >= bound)
          << diameter << " for " << largest;
    }
  }
}

}  // namespace
}  // namespace gcm
