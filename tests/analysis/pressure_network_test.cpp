// Pressures, the PP and PW networks and the histograms, against hand computation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "gcm/analysis/bulk.hpp"
#include "gcm/analysis/coordination.hpp"
#include "gcm/analysis/force_network.hpp"
#include "gcm/analysis/frame_analysis.hpp"
#include "gcm/analysis/histogram.hpp"
#include "gcm/analysis/pressure.hpp"
#include "hand_frames.hpp"

namespace gcm::analysis {
namespace {

constexpr double kRelative = 1e-12;

void expect_relative(double actual, double expected) {
  EXPECT_NEAR(actual, expected, kRelative * std::abs(expected)) << "expected " << expected;
}

TEST(Pressure, PunchAndWallAgainstHandComputation) {
  ContactSet c;
  // Reference-like die: D = 10 mm, H = 4.16667 mm; forces in N.
  const Die die{.radius = 5e-3, .z_lower = 1e-4, .z_upper = 1e-4 + 4.16667e-3};
  c.push_back(0, kUpperPunch, 1e-7, 0.0, 0.25, 1e-6);
  c.push_back(1, kUpperPunch, 1e-7, 0.0, 1.0 / 3.0, 1e-6);
  c.push_back(2, kLowerPunch, 1e-7, 0.0, 0.5, 1e-6);
  c.push_back(3, kLowerPunch, 1e-7, 0.0, 0.1, 1e-6);
  c.push_back(4, kDieWall, 1e-7, 0.0, 0.7, 1e-6);
  c.push_back(5, kDieWall, 1e-7, 0.0, 0.2, 1e-6);
  c.push_back(0, 1, 1e-7, 0.0, 9.0, 1e-6);  // pairs carry no wall load
  const Pressures p = pressures(c, die);
  const double area = std::numbers::pi * 0.01 * 0.01 / 4.0;       // pi D^2 / 4
  const double wall_area = std::numbers::pi * 0.01 * 4.16667e-3;  // pi D H
  expect_relative(p.upper_punch_force, 0.25 + 1.0 / 3.0);
  expect_relative(p.upper_punch, (0.25 + 1.0 / 3.0) / area);
  expect_relative(p.lower_punch, 0.6 / area);
  expect_relative(p.punch, 0.5 * (0.25 + 1.0 / 3.0 + 0.6) / area);
  expect_relative(p.relative_difference,
                  (0.25 + 1.0 / 3.0 - 0.6) / (0.5 * (0.25 + 1.0 / 3.0 + 0.6)));
  expect_relative(p.die_wall, 0.9 / wall_area);
  expect_relative(p.height, 4.16667e-3);
  const Pressures none = pressures(ContactSet{}, die);
  EXPECT_EQ(none.punch, 0.0);
  EXPECT_EQ(none.relative_difference, 0.0);
}

TEST(Networks, PpNeedsBothParticlesInTheBulkAndPwEveryMechanicalWallContact) {
  const Frame frame = testing::hand_frame();
  const std::vector<double> e = normalised_deformations(frame.contacts, frame.packing);
  const std::vector<char> bulk =
      bulk_mask(boundary_distances(frame.packing, frame.die), 4.0 * mean_radius(frame.packing));
  const ForceNetworks n = select_networks(frame.contacts, e, bulk, 5e-5);
  // PP: (0,1) 1 N, (0,2) 2 N, (2,3) 3 N; not (1,5) or (3,6) (5, 6 outside), nor the
  // sub-threshold (0,3), (0,4). PW: die wall 7 N, lower punch 6 N; not the 1e-5 contact.
  EXPECT_EQ(n.pp.forces, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(n.pp.radii, (std::vector<double>{0.10, 0.20, 0.30}));
  EXPECT_EQ(n.pw.forces, (std::vector<double>{7.0, 6.0}));
  EXPECT_DOUBLE_EQ(n.pp.mean_force(), 2.0);
  EXPECT_DOUBLE_EQ(n.pp.mean_radius(), 0.2);
  EXPECT_DOUBLE_EQ(n.pw.mean_force(), 6.5);
  EXPECT_TRUE(std::isnan(ForceNetwork{}.mean_force()));
  const std::vector<double> f = normalised(n.pp.forces);
  EXPECT_EQ(f, (std::vector<double>{0.5, 1.0, 1.5}));
}

TEST(Networks, FrameAnalysisCollectsEverything) {
  AnalysisOptions options;
  options.fit_distributions = false;
  const FrameAnalysis a = analyze_frame(testing::hand_frame(), options);
  EXPECT_EQ(a.step, 3);
  EXPECT_DOUBLE_EQ(a.coordination.mean, 8.0 / 6.0);
  EXPECT_EQ(a.pp.count, 3);
  EXPECT_EQ(a.pw.count, 2);
  EXPECT_DOUBLE_EQ(a.pw_pp_ratio, 2.0 / 3.0);
  // Over the whole bed five pairs are mechanical: the bulk's three, (1,5) and (3,6).
  EXPECT_DOUBLE_EQ(a.pw_pp_ratio_bed, 2.0 / 5.0);
  // Eight particles have no 12-neighbourhood: no bond order, nothing crystal-like.
  EXPECT_TRUE(std::isnan(a.structure.mean_bond_order));
  EXPECT_EQ(a.structure.bulk_particles, 6);
  EXPECT_TRUE(std::isnan(a.structure.crystal_fraction));
  EXPECT_DOUBLE_EQ(a.pp.mean_force, 2.0);
  EXPECT_DOUBLE_EQ(a.pw.mean_radius, 0.65);
  // The sub-threshold upper-punch contact still loads the punch.
  EXPECT_DOUBLE_EQ(a.pressure.upper_punch_force, 0.125);
  EXPECT_EQ(a.material_counts, (std::vector<int>{8}));
  // Z-bar 4/3, Var 8/9: p = 1/3, N-bar = 4 exactly.
  ASSERT_TRUE(a.binomial.valid);
  EXPECT_DOUBLE_EQ(a.binomial.p, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.binomial.mean_neighbours, 4.0);
  EXPECT_EQ(a.binomial.trials, 4);
  EXPECT_EQ(a.pp.force_fit.likelihood.status, fitting::FitStatus::invalid_input);
  EXPECT_NE(a.pp.force_fit.likelihood.message.find("switched off"), std::string::npos);
}

TEST(Networks, InconsistentFrameIsABugNotAStatistic) {
  Frame frame = testing::hand_frame();
  frame.contacts.push_back(0, 42, 1e-3, 0.0, 1.0, 0.1);  // no particle 42
  EXPECT_THROW(analyze_frame(frame, AnalysisOptions{}), std::invalid_argument);
}

TEST(Histogram, DensityIntegratesToOneAndBinsAreHalfOpen) {
  const std::vector<double> v{0.0, 0.05, 0.1, 0.15, 0.35, 1.0, 1.0};
  const Histogram h = make_histogram(v, 0.1);
  ASSERT_EQ(h.bins(), 10);  // [0, 1], the value 1.0 in the last (closed) bin
  EXPECT_EQ(h.counts, (std::vector<long>{2, 2, 0, 1, 0, 0, 0, 0, 0, 2}));
  EXPECT_EQ(h.total, 7);
  double integral = 0.0;
  for (double d : h.density) integral += d * h.bin_width;
  EXPECT_NEAR(integral, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(h.density[0], 2.0 / (7 * 0.1));
  EXPECT_DOUBLE_EQ(h.centre(3), 0.35);
}

TEST(Histogram, WideRangesCapTheBinCount) {
  std::vector<double> v(1000);
  std::iota(v.begin(), v.end(), 0.0);
  const Histogram h = make_histogram(v, 0.1, 50);
  EXPECT_EQ(h.bins(), 50);
  EXPECT_DOUBLE_EQ(h.bin_width, 999.0 / 50);
  double integral = 0.0;
  for (double d : h.density) integral += d * h.bin_width;
  EXPECT_NEAR(integral, 1.0, 1e-14);
  EXPECT_EQ(std::accumulate(h.counts.begin(), h.counts.end(), 0L), 1000);
  EXPECT_EQ(make_histogram({}, 0.1).bins(), 0);
}

}  // namespace
}  // namespace gcm::analysis
