// Coordination number, bulk selection, rattlers, the eps_tol and Gap sweeps and the
// binomial model, on frames whose answers are worked out by hand (hand_frames.hpp).
#include "gcm/analysis/coordination.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "gcm/analysis/binomial.hpp"
#include "gcm/analysis/bulk.hpp"
#include "hand_frames.hpp"

namespace gcm::analysis {
namespace {

using testing::hand_frame;

TEST(Bulk, DistancesAndMaskFollowTheNearestBoundary) {
  const Frame frame = hand_frame();
  EXPECT_DOUBLE_EQ(mean_radius(frame.packing), 8.5 / 8.0);
  const std::vector<double> d = boundary_distances(frame.packing, frame.die);
  const std::vector<double> expected{10, 8, 8, 8, 8, 3, 2.5, 5};
  ASSERT_EQ(d.size(), expected.size());
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_DOUBLE_EQ(d[i], expected[i]) << i;
  // Gap = 3: the particle exactly 3 from the wall is in (>=), the one at 2.5 is not.
  EXPECT_EQ(bulk_mask(d, 3.0), (std::vector<char>{1, 1, 1, 1, 1, 1, 0, 1}));
  // A centre outside the die has a negative distance.
  Frame outside = frame;
  outside.packing.positions.col(7) << 0, 10.5, 10;
  EXPECT_DOUBLE_EQ(boundary_distances(outside.packing, outside.die)[7], -0.5);
}

TEST(Coordination, NormalisedDeformationUsesTheMeanRadiusOfThePair) {
  const Frame frame = hand_frame();
  const std::vector<double> e = normalised_deformations(frame.contacts, frame.packing);
  const std::vector<double> expected{2e-3, 6e-5, 4e-5, 1e-5, 3e-3, 1.25e-4, 6e-5, 1e-2, 1e-3, 1e-5};
  ASSERT_EQ(e.size(), expected.size());
  for (std::size_t c = 0; c < e.size(); ++c) EXPECT_NEAR(e[c], expected[c], 1e-15) << c;
}

TEST(Coordination, CountsMechanicalPairContactsOfBulkParticlesWithRattlers) {
  // Default eps_tol 5e-5, Gap 4 R = 4.25: bulk {0, 1, 2, 3, 4, 7}, Z = {2, 2, 2, 2, 0, 0}.
  const CoordinationStatistics s = coordination(hand_frame(), 5e-5, 4.0);
  EXPECT_EQ(s.bulk_particles, 6);
  EXPECT_DOUBLE_EQ(s.mean, 8.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.variance, 8.0 / 9.0);  // population variance
  EXPECT_DOUBLE_EQ(s.rattler_fraction, 2.0 / 6.0);
  EXPECT_EQ(s.histogram, (std::vector<long>{2, 0, 4}));
}

TEST(Coordination, WallContactsNeverCount) {
  Frame frame = hand_frame();
  const std::vector<double> e = normalised_deformations(frame.contacts, frame.packing);
  const std::vector<int> z = mechanical_coordination(frame.contacts, e, 8, 5e-5);
  EXPECT_EQ(z, (std::vector<int>{2, 2, 2, 2, 0, 1, 1, 0}));  // 1 and 6 touch walls too
}

TEST(Coordination, ThresholdIsStrict) {
  Frame frame = hand_frame();
  // Contact 1 has e = 6e-5: at eps_tol = 6e-5 it is not mechanical (e must exceed it).
  const std::vector<double> e = normalised_deformations(frame.contacts, frame.packing);
  const double at = e[1];
  EXPECT_EQ(mechanical_coordination(frame.contacts, e, 8, at)[2], 1);  // (2,3) only
  EXPECT_EQ(mechanical_coordination(frame.contacts, e, 8, std::nextafter(at, 0.0))[2], 2);
}

TEST(Coordination, EmptyBulkGivesNaNNotZero) {
  const CoordinationStatistics s = coordination(hand_frame(), 5e-5, 100.0);
  EXPECT_EQ(s.bulk_particles, 0);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.variance));
  EXPECT_TRUE(s.histogram.empty());
}

TEST(Coordination, SensitivityToEpsTolAndGap) {
  const Frame frame = hand_frame();
  const std::vector<double> e = normalised_deformations(frame.contacts, frame.packing);
  const std::vector<double> d = boundary_distances(frame.packing, frame.die);
  const std::vector<double> eps{1e-3, 5e-4, 1e-4, 5e-5};
  const std::vector<double> gaps{1, 2, 3, 4};
  const CoordinationSensitivity s = coordination_sensitivity(
      frame.contacts, e, d, mean_radius(frame.packing), 5e-5, 4.0, eps, gaps);
  ASSERT_EQ(s.eps_tol.size(), 4u);
  ASSERT_EQ(s.gap.size(), 4u);
  // eps_tol sweep at Gap 4.25 (bulk {0,1,2,3,4,7}).
  EXPECT_DOUBLE_EQ(s.eps_tol[0].mean, 3.0 / 6.0);  // (0,1), (1,5)
  EXPECT_DOUBLE_EQ(s.eps_tol[1].mean, 3.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.eps_tol[2].mean, 5.0 / 6.0);  // + (2,3)
  EXPECT_DOUBLE_EQ(s.eps_tol[3].mean, 8.0 / 6.0);  // + (0,2), (3,6)
  EXPECT_EQ(s.eps_tol[3].bulk_particles, 6);
  // Gap sweep at eps_tol 5e-5: Gap 1.0625 and 2.125 take in 5 (Z 1) and 6 (Z 1).
  EXPECT_DOUBLE_EQ(s.gap[0].mean, 10.0 / 8.0);
  EXPECT_EQ(s.gap[0].bulk_particles, 8);
  EXPECT_DOUBLE_EQ(s.gap[1].mean, 10.0 / 8.0);
  EXPECT_DOUBLE_EQ(s.gap[2].mean, 8.0 / 6.0);  // 3.1875 > 3 leaves 5 out
  EXPECT_EQ(s.gap[2].bulk_particles, 6);
  EXPECT_DOUBLE_EQ(s.gap[3].mean, 8.0 / 6.0);
}

TEST(Binomial, V9) {
  const BinomialModel b = binomial_model(6.0, 1.64);
  ASSERT_TRUE(b.valid);
  EXPECT_NEAR(b.p, 0.7267, 5e-5);
  EXPECT_DOUBLE_EQ(b.p, 1.0 - 1.64 / 6.0);
  EXPECT_NEAR(b.mean_neighbours, 8.2569, 5e-5);
  EXPECT_DOUBLE_EQ(b.mean_neighbours, 6.0 / (1.0 - 1.64 / 6.0));
  EXPECT_EQ(b.trials, 9);
  ASSERT_EQ(b.pmf.size(), 10u);
  EXPECT_NEAR(std::accumulate(b.pmf.begin(), b.pmf.end(), 0.0), 1.0, 1e-14);
  // C(9, 6) p^6 (1-p)^3 by hand.
  EXPECT_NEAR(b.pmf[6], 84.0 * std::pow(b.p, 6) * std::pow(1.0 - b.p, 3), 1e-14);
  // The rounded model's mean is ceil(N) p > Z-bar: the bias the unrounded N avoids.
  double mean = 0.0;
  for (std::size_t z = 0; z < b.pmf.size(); ++z) mean += static_cast<double>(z) * b.pmf[z];
  EXPECT_NEAR(mean, 9.0 * b.p, 1e-12);
  EXPECT_GT(mean, 6.0);
}

TEST(Binomial, DegenerateAndInvalidMoments) {
  const BinomialModel exact = binomial_model(6.0, 0.0);  // every particle has Z = 6
  ASSERT_TRUE(exact.valid);
  EXPECT_DOUBLE_EQ(exact.p, 1.0);
  EXPECT_EQ(exact.trials, 6);
  EXPECT_DOUBLE_EQ(exact.pmf[6], 1.0);
  EXPECT_FALSE(binomial_model(6.0, 6.0).valid);  // Var >= mean: no p in (0, 1]
  EXPECT_FALSE(binomial_model(0.0, 0.0).valid);
  EXPECT_FALSE(binomial_model(std::nan(""), 1.0).valid);
  EXPECT_DOUBLE_EQ(binomial_pmf(5, 0.3, 6), 0.0);
  EXPECT_NEAR(binomial_pmf(400, 0.5, 200), 0.03986930196379293,
              1e-13);  // no overflow of C(400, 200)
}

}  // namespace
}  // namespace gcm::analysis
