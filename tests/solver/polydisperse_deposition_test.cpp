// Polydisperse beds and mixtures: radii drawn from each distribution against its
// analytic moments (computed here by quadrature of the density, independently of
// gcm::RadiusDistribution), truncation, tables and materials with exact counts, seed
// determinism, polydisperse deposition checked for overlaps and stability, and the
// bulk packing fraction measure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "gcm/core/config.hpp"
#include "gcm/core/die.hpp"
#include "gcm/core/error.hpp"
#include "gcm/solver/deposition.hpp"

namespace gcm::solver {
namespace {

constexpr double kR = 1.25e-4;        // reference (median) radius, m
constexpr double kContactTol = 1e-9;  // overlaps allowed, in radii of the smaller sphere
constexpr double kPi = std::numbers::pi;
// Sample moments are within this many standard errors of the exact ones. For a
// correct sampler a deviation beyond 5 standard errors has probability below 6e-7 per
// check (normal approximation; n = 200,000 makes it accurate).
constexpr double kStandardErrors = 5.0;
constexpr int kSamples = 200000;

RadiusDistribution uniform(double min, double max) {
  RadiusDistribution d;
  d.type = RadiusDistributionType::uniform;
  d.min = min;
  d.max = max;
  return d;
}

RadiusDistribution normal(double mean, double std_dev, double min, double max) {
  RadiusDistribution d = uniform(min, max);
  d.type = RadiusDistributionType::normal;
  d.mean = mean;
  d.std_dev = std_dev;
  return d;
}

RadiusDistribution lognormal(double median, double sigma, double min, double max) {
  RadiusDistribution d = uniform(min, max);
  d.type = RadiusDistributionType::lognormal;
  d.median = median;
  d.sigma = sigma;
  return d;
}

RadiusDistribution table(std::vector<RadiusFraction> rows) {
  RadiusDistribution d;
  d.type = RadiusDistributionType::table;
  d.table = std::move(rows);
  return d;
}

// ---------------------------------------------------------------------------------
// Exact moments by quadrature of the textbook densities (unnormalised).

std::function<double(double)> density_of(const RadiusDistribution& d) {
  switch (d.type) {
    case RadiusDistributionType::normal:
      return [d](double x) {
        const double z = (x - d.mean) / d.std_dev;
        return std::exp(-0.5 * z * z);
      };
    case RadiusDistributionType::lognormal:
      return [d](double r) {
        const double z = std::log(r / d.median) / d.sigma;
        return std::exp(-0.5 * z * z) / r;
      };
    default:
      return [](double) { return 1.0; };
  }
}

double simpson(const std::function<double(double)>& f, double a, double b) {
  constexpr int kPanels = 20000;
  const double h = (b - a) / kPanels;
  double sum = f(a) + f(b);
  for (int k = 1; k < kPanels; ++k) sum += (k % 2 == 1 ? 4.0 : 2.0) * f(a + k * h);
  return sum * h / 3.0;
}

// Mean, variance and fourth central moment.
struct Moments {
  double mean = 0.0;
  double variance = 0.0;
  double mu4 = 0.0;
};

Moments exact_moments(const RadiusDistribution& d) {
  const auto f = density_of(d);
  const double mass = simpson(f, d.min, d.max);
  Moments m;
  m.mean = simpson([&](double r) { return r * f(r); }, d.min, d.max) / mass;
  m.variance =
      simpson([&](double r) { return (r - m.mean) * (r - m.mean) * f(r); }, d.min, d.max) / mass;
  m.mu4 = simpson([&](double r) { return std::pow(r - m.mean, 4) * f(r); }, d.min, d.max) / mass;
  return m;
}

Moments sample_moments(const Eigen::VectorXd& x) {
  Moments m;
  m.mean = x.mean();
  const Eigen::ArrayXd c = x.array() - m.mean;
  m.variance = (c * c).sum() / static_cast<double>(x.size() - 1);
  m.mu4 = (c * c * c * c).mean();
  return m;
}

// Sample mean and variance within kStandardErrors of the exact values: the standard
// error of the mean is sqrt(var / n), of the sample variance sqrt((mu4 - var^2) / n).
void expect_moments(const RadiusDistribution& d) {
  SCOPED_TRACE(d.describe());
  ASSERT_EQ(d.validate(), "");
  const Eigen::VectorXd radii = draw_radii(d, kSamples, 7);
  const Moments exact = exact_moments(d);
  const Moments sample = sample_moments(radii);
  const double n = kSamples;
  EXPECT_NEAR(sample.mean, exact.mean, kStandardErrors * std::sqrt(exact.variance / n));
  EXPECT_NEAR(sample.variance, exact.variance,
              kStandardErrors * std::sqrt((exact.mu4 - exact.variance * exact.variance) / n));
  // Truncation: nothing outside [min, max], and both ends are reached.
  EXPECT_GE(radii.minCoeff(), d.min);
  EXPECT_LE(radii.maxCoeff(), d.max);
  const double width = d.max - d.min;
  EXPECT_LT(radii.minCoeff() - d.min, 0.02 * width);
  EXPECT_LT(d.max - radii.maxCoeff(), 0.02 * width);
}

TEST(DrawRadii, UniformMomentsAndBounds) {
  expect_moments(uniform(0.8 * kR, 1.2 * kR));
  expect_moments(uniform(0.2 * kR, 2.0 * kR));
}

TEST(DrawRadii, TruncatedNormalMomentsAndBounds) {
  expect_moments(normal(kR, 0.1 * kR, 0.7 * kR, 1.3 * kR));  // lightly truncated
  expect_moments(normal(kR, 0.3 * kR, 0.9 * kR, 1.6 * kR));  // cut hard on one side
  expect_moments(normal(kR, 0.2 * kR, 1.4 * kR, 1.7 * kR));  // upper tail only
}

TEST(DrawRadii, TruncatedLognormalMomentsAndBounds) {
  expect_moments(lognormal(kR, 0.2, 0.5 * kR, 2.0 * kR));
  expect_moments(lognormal(kR, 0.5, 0.3 * kR, 1.1 * kR));  // wide, cut above the median
}

// The sampler must follow the whole distribution, not only its first two moments:
// the median of lognormal(kR, 0.2) truncated symmetrically in ln R is kR, and for
// the normal the fraction below the mean is 1/2 (binomial standard error 1/(2 sqrt n)).
TEST(DrawRadii, MediansOfSymmetricTruncations) {
  const double se = 0.5 / std::sqrt(static_cast<double>(kSamples));
  for (const RadiusDistribution& d :
       {lognormal(kR, 0.2, 0.5 * kR, 2.0 * kR), normal(kR, 0.1 * kR, 0.8 * kR, 1.2 * kR)}) {
    const Eigen::VectorXd radii = draw_radii(d, kSamples, 11);
    const double below = (radii.array() < kR).cast<double>().mean();
    EXPECT_NEAR(below, 0.5, kStandardErrors * se) << d.describe();
  }
}

TEST(DrawRadii, MonodisperseDrawsNothing) {
  const Eigen::VectorXd radii = draw_radii(RadiusDistribution::monodisperse_of(kR), 1000, 3);
  EXPECT_EQ(radii.size(), 1000);
  EXPECT_EQ(radii.minCoeff(), kR);
  EXPECT_EQ(radii.maxCoeff(), kR);
}

// Exact counts: fraction x N off by less than one, and the order is shuffled.
TEST(DrawRadii, TableFractionsAreReproduced) {
  const RadiusDistribution d = table({{.radius = 2.0 * kR, .fraction = 0.2},
                                      {.radius = kR, .fraction = 0.5},
                                      {.radius = 0.5 * kR, .fraction = 0.3}});
  for (const int n : {1, 7, 1000, 12345}) {
    const Eigen::VectorXd radii = draw_radii(d, n, 5);
    ASSERT_EQ(radii.size(), n);
    int total = 0;
    for (const RadiusFraction& row : d.table) {
      const int count = static_cast<int>((radii.array() == row.radius).count());
      EXPECT_LT(std::abs(count - row.fraction * n), 1.0) << "n = " << n << ", r = " << row.radius;
      total += count;
    }
    EXPECT_EQ(total, n);
  }
  // Shuffled: each tenth of the sequence holds each radius in about its fraction.
  const Eigen::VectorXd radii = draw_radii(d, 10000, 5);
  for (int part = 0; part < 10; ++part) {
    const Eigen::VectorXd slice = radii.segment(part * 1000, 1000);
    const double large = (slice.array() == 2.0 * kR).cast<double>().mean();
    EXPECT_NEAR(large, 0.2, kStandardErrors * std::sqrt(0.2 * 0.8 / 1000)) << "part " << part;
  }
}

TEST(DrawRadii, SameSeedSameRadiiOtherSeedOtherRadii) {
  for (const RadiusDistribution& d :
       {uniform(0.8 * kR, 1.2 * kR), normal(kR, 0.1 * kR, 0.7 * kR, 1.3 * kR),
        lognormal(kR, 0.2, 0.5 * kR, 2.0 * kR),
        table({{.radius = kR, .fraction = 0.5}, {.radius = 2.0 * kR, .fraction = 0.5}})}) {
    const Eigen::VectorXd a = draw_radii(d, 5000, 42);
    const Eigen::VectorXd b = draw_radii(d, 5000, 42);
    const Eigen::VectorXd c = draw_radii(d, 5000, 43);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * 5000), 0) << d.describe();
    EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 0.0) << d.describe();
  }
}

TEST(DrawRadii, InvalidInputThrows) {
  EXPECT_THROW(draw_radii(uniform(kR, kR), 10, 1), InputError);
  EXPECT_THROW(draw_radii(RadiusDistribution::monodisperse_of(kR), -1, 1), InputError);
  EXPECT_EQ(draw_radii(uniform(kR, 2 * kR), 0, 1).size(), 0);
}

// ---------------------------------------------------------------------------------
// Materials.

TEST(DrawMaterials, FractionsAreReproducedExactlyAndShuffled) {
  const std::vector<double> fractions{0.25, 0.75};
  const std::vector<int> m = draw_materials(fractions, 4001, 9);
  ASSERT_EQ(m.size(), 4001u);
  const auto ones = std::count(m.begin(), m.end(), 1);
  EXPECT_LT(std::abs(static_cast<double>(ones) - 0.75 * 4001), 1.0);
  EXPECT_EQ(std::count(m.begin(), m.end(), 0) + ones, 4001);
  const auto first_ones = std::count(m.begin(), m.begin() + 1000, 1);
  EXPECT_NEAR(static_cast<double>(first_ones), 750.0, kStandardErrors * std::sqrt(1000 * 0.1875));
  EXPECT_EQ(draw_materials(fractions, 4001, 9), m);
  EXPECT_NE(draw_materials(fractions, 4001, 10), m);
  EXPECT_EQ(draw_materials({1.0}, 3, 1), (std::vector<int>{0, 0, 0}));
  EXPECT_THROW(draw_materials({}, 3, 1), InputError);
  EXPECT_THROW(draw_materials({0.5, 0.0, 0.5}, 3, 1), InputError);
}

// gcm-simulate's beds keep their materials: the algorithm it used before draw_materials
// existed (cumulative rounding, Fisher-Yates on mt19937_64(seed ^ 0x9E3779B97F4A7C15)),
// written out again.
TEST(DrawMaterials, SameAssignmentAsEarlierBeds) {
  const std::vector<double> fractions{0.3, 0.5, 0.2};
  const int count = 2000;
  const std::uint64_t seed = 1;
  std::vector<int> expected;
  double cumulative = 0.0;
  int assigned = 0;
  for (std::size_t m = 0; m < fractions.size(); ++m) {
    cumulative += fractions[m];
    const int until =
        m + 1 == fractions.size() ? count : static_cast<int>(std::lround(cumulative * count));
    for (; assigned < until; ++assigned) expected.push_back(static_cast<int>(m));
  }
  std::mt19937_64 random(seed ^ 0x9E3779B97F4A7C15ull);
  for (int k = count - 1; k > 0; --k) {
    const auto pick = static_cast<int>(random() % static_cast<std::uint64_t>(k + 1));
    std::swap(expected[k], expected[pick]);
  }
  EXPECT_EQ(draw_materials(fractions, count, seed), expected);
}

// ---------------------------------------------------------------------------------
// Polydisperse deposition.

// Largest pair overlap over the smaller radius of the pair, by brute force (no grid).
double max_relative_overlap(const Eigen::Matrix3Xd& x, const Eigen::VectorXd& radii) {
  double worst = -std::numeric_limits<double>::infinity();
  const double* p = x.data();
  const double* r = radii.data();
  const Eigen::Index n = x.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double dx = p[3 * i] - p[3 * j];
      const double dy = p[3 * i + 1] - p[3 * j + 1];
      const double dz = p[3 * i + 2] - p[3 * j + 2];
      const double reach = r[i] + r[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < reach * reach)
        worst = std::max(worst, (reach - std::sqrt(d2)) / std::min(r[i], r[j]));
    }
  }
  return worst;
}

struct Bed {
  Eigen::VectorXd radii;
  Eigen::Matrix3Xd positions;
  DepositionSummary summary;
};

Bed deposit(const RadiusDistribution& d, int count, double die_radius, std::uint64_t seed) {
  Bed bed;
  bed.radii = draw_radii(d, count, seed);
  bed.summary =
      deposit_ballistic(bed.radii, {.die_radius = die_radius, .seed = seed}, bed.positions);
  return bed;
}

// No overlap beyond 1e-9 of the smaller radius, nothing through the wall or the punch,
// and every sphere stable (check_bed, at the tolerance of the smallest sphere).
void expect_sound_bed(const Bed& bed, double die_radius) {
  ASSERT_TRUE(bed.summary.ok()) << bed.summary.brief_report();
  ASSERT_EQ(bed.positions.cols(), bed.radii.size());
  const double r_min = bed.radii.minCoeff();
  EXPECT_LE(max_relative_overlap(bed.positions, bed.radii), kContactTol);
  const StabilityReport report =
      check_bed(bed.positions, bed.radii, die_radius, kContactTol * r_min);
  EXPECT_TRUE(report.ok) << report.message;
  EXPECT_EQ(report.unstable, 0);
  EXPECT_EQ(report.overlapping_pairs, 0);
  EXPECT_EQ(report.outside_die, 0);
  EXPECT_EQ(report.below_punch, 0);
  EXPECT_EQ(report.on_punch, bed.summary.on_punch);
  EXPECT_GT(report.on_die_wall, 0);
  // Contacts are exact: the bed touches the wall and the punch.
  double reach_wall = -1.0;
  for (Eigen::Index i = 0; i < bed.radii.size(); ++i) {
    reach_wall = std::max(reach_wall, std::hypot(bed.positions(0, i), bed.positions(1, i)) +
                                          bed.radii[i] - die_radius);
  }
  EXPECT_GE(reach_wall, -kContactTol * r_min);
  EXPECT_EQ(bed.summary.redrops, 0);
}

// The requirement's case: about 2,000 spheres, lognormal sigma 0.2 (radii 0.5 - 2 R).
TEST(PolydisperseDeposition, LognormalBedHasNoOverlapAndEverySphereStable) {
  const double die_radius = 10.0 * kR;
  const Bed bed = deposit(lognormal(kR, 0.2, 0.5 * kR, 2.0 * kR), 2000, die_radius, 17);
  expect_sound_bed(bed, die_radius);
  EXPECT_GT(bed.radii.maxCoeff() / bed.radii.minCoeff(), 2.0);  // really polydisperse
}

TEST(PolydisperseDeposition, TruncatedNormalBedIsSound) {
  const double die_radius = 10.0 * kR;
  expect_sound_bed(deposit(normal(kR, 0.15 * kR, 0.6 * kR, 1.5 * kR), 2000, die_radius, 18),
                   die_radius);
}

// Large size ratios: small spheres drop into the pores of large ones and must still find
// exact supports (a ratio of 5 here, and a binary mixture with a ratio of 10).
TEST(PolydisperseDeposition, BinaryMixturesWithLargeSizeRatiosAreSound) {
  const double die_radius = 12.0 * kR;
  expect_sound_bed(
      deposit(table({{.radius = 1.5 * kR, .fraction = 0.3}, {.radius = 0.3 * kR, .fraction = 0.7}}),
              2000, die_radius, 19),
      die_radius);
  expect_sound_bed(
      deposit(table({{.radius = 2.0 * kR, .fraction = 0.2}, {.radius = 0.2 * kR, .fraction = 0.8}}),
              2000, die_radius, 20),
      die_radius);
}

std::uint64_t fnv1a(const double* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k < n; ++k) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, data + k, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

TEST(PolydisperseDeposition, SameSeedSameBedBitForBit) {
  const double die_radius = 10.0 * kR;
  const RadiusDistribution d = lognormal(kR, 0.2, 0.5 * kR, 2.0 * kR);
  const Bed a = deposit(d, 1500, die_radius, 23);
  const Bed b = deposit(d, 1500, die_radius, 23);
  const Bed c = deposit(d, 1500, die_radius, 24);
  ASSERT_TRUE(a.summary.ok() && b.summary.ok() && c.summary.ok());
  EXPECT_EQ(std::memcmp(a.radii.data(), b.radii.data(), sizeof(double) * 1500), 0);
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), sizeof(double) * 3 * 1500), 0);
  EXPECT_EQ(a.summary.total_moves, b.summary.total_moves);
  EXPECT_GT((a.positions - c.positions).cwiseAbs().maxCoeff(), kR);
}

// Uniform radii use only * and + on the engine's raw bits, and the deposition only
// IEEE-exact operations: the bed of a seed is the same on every build (as for the
// monodisperse checksum in deposition_test.cpp; verified with GCC 12 at -O0 and -O2,
// default x86-64 target). A deliberate change of the algorithm changes it: the message
// prints the new values.
TEST(PolydisperseDeposition, UniformBedIsTheSameOnEveryBuild) {
  const Bed bed = deposit(uniform(0.8 * kR, 1.2 * kR), 1000, 10.0 * kR, 2024);
  ASSERT_TRUE(bed.summary.ok());
  const std::uint64_t radii = fnv1a(bed.radii.data(), 1000);
  const std::uint64_t positions = fnv1a(bed.positions.data(), 3000);
  EXPECT_EQ(radii, 0x7db1b37019d29d24ull) << std::hex << "radii 0x" << radii;
  EXPECT_EQ(positions, 0x12fd26baf59a50c2ull) << std::hex << "positions 0x" << positions;
}

// ---------------------------------------------------------------------------------
// The bulk measure.

// A simple cubic lattice of touching spheres (spacing 2R) fills pi/6 of space; a large
// bulk region holds it to within the region's cut through the lattice.
TEST(MeasureBulk, SimpleCubicLatticeIsPiOverSix) {
  const double die_radius = 30.0 * kR;
  std::vector<Eigen::Vector3d> centres;
  for (int iz = 0; iz < 40; ++iz) {
    for (int iy = -15; iy <= 15; ++iy) {
      for (int ix = -15; ix <= 15; ++ix) {
        const Eigen::Vector3d x(2.0 * kR * ix, 2.0 * kR * iy, kR + 2.0 * kR * iz);
        if (x.head<2>().norm() + kR <= die_radius) centres.push_back(x);
      }
    }
  }
  Eigen::Matrix3Xd positions(3, static_cast<Eigen::Index>(centres.size()));
  for (std::size_t k = 0; k < centres.size(); ++k)
    positions.col(static_cast<Eigen::Index>(k)) = centres[k];
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(positions.cols(), kR);
  const BulkMeasure bulk = measure_bulk(positions, radii, die_radius);
  // (The mean radius is a sum over ~30,000 radii: exact to about 1e-13.)
  EXPECT_NEAR(bulk.gap, 4.0 * kR, 1e-12 * kR);
  EXPECT_NEAR(bulk.radius, die_radius - 4.0 * kR, 1e-12 * kR);
  EXPECT_NEAR(bulk.z_lower, 4.0 * kR, 1e-12 * kR);
  EXPECT_NEAR(bulk.surface, 80.0 * kR, 1e-12 * kR);  // flat top
  EXPECT_NEAR(bulk.z_upper, 76.0 * kR, 1e-12 * kR);
  // Centres at R + 2R k: the planes 4R and 76R are tangent to layers, so 36 whole layers
  // lie between them; what remains is the cylinder's cut through the lattice.
  EXPECT_NEAR(bulk.packing_fraction, kPi / 6.0, 5e-3);
  EXPECT_GT(bulk.centres, 1000);
}

// Volume of the unit sphere centred at (cx, 0) inside the disc x^2 + y^2 <= rc^2 (the
// column above each point is the chord 2 sqrt(1 - (x - cx)^2 - y^2)): midpoint rule on
// a fine grid, about 1e-5 relative.
double unit_sphere_in_cylinder(double cx, double rc) {
  constexpr int kCells = 2000;
  const double h = 2.0 / kCells;
  double sum = 0.0;
  for (int i = 0; i < kCells; ++i) {
    const double x = cx - 1.0 + (i + 0.5) * h;
    for (int j = 0; j < kCells; ++j) {
      const double y = -1.0 + (j + 0.5) * h;
      const double q = 1.0 - (x - cx) * (x - cx) - y * y;
      if (q > 0.0 && x * x + y * y <= rc * rc) sum += 2.0 * std::sqrt(q);
    }
  }
  return sum * h * h;
}

// Spheres cut by the region's planes and cylinder count with their exact part inside.
// A column of 20 spheres on the axis (centres R, 3R, ... 39R) sets the surface at 40R,
// so the region is r <= 16R, 4R <= z <= 36R: the planes are tangent to the 2nd and
// 19th spheres and the 16 between lie inside. A probe sphere at height 10R, its centre
// t R beyond the region's radius, is cut by the cylinder.
TEST(MeasureBulk, ExactVolumeOfCutSpheres) {
  const double die_radius = 20.0 * kR;
  const double v = 4.0 / 3.0 * kPi * kR * kR * kR;
  for (const double t : {-0.9, -0.5, 0.0, 0.3, 0.8}) {
    Eigen::Matrix3Xd x(3, 21);
    for (int k = 0; k < 20; ++k) x.col(k) = Eigen::Vector3d(0.0, 0.0, kR + 2.0 * kR * k);
    x.col(20) = Eigen::Vector3d((16.0 + t) * kR, 0.0, 10.0 * kR);
    const Eigen::VectorXd radii = Eigen::VectorXd::Constant(21, kR);
    const BulkMeasure bulk = measure_bulk(x, radii, die_radius);
    ASSERT_NEAR(bulk.radius, 16.0 * kR, 1e-12 * kR);
    ASSERT_NEAR(bulk.z_lower, 4.0 * kR, 1e-12 * kR);
    ASSERT_NEAR(bulk.z_upper, 36.0 * kR, 1e-12 * kR);
    const double solid =
        bulk.packing_fraction * kPi * bulk.radius * bulk.radius * (bulk.z_upper - bulk.z_lower);
    const double probe = unit_sphere_in_cylinder(16.0 + t, 16.0) * kR * kR * kR;
    EXPECT_NEAR(solid - 16.0 * v, probe, 1e-4 * v) << "t = " << t;
    // The cylinder lies inside the half-space x <= 16R: at most the cap of height 1 - t.
    const double h = 1.0 - t;
    EXPECT_LE(solid - 16.0 * v, kPi * h * h * (3.0 - h) / 3.0 * kR * kR * kR) << "t = " << t;
  }
}

// The deposition summary's bulk fraction is measure_bulk's, and a polydisperse bed's
// bulk lies in the range of random packings of spheres.
TEST(MeasureBulk, SummaryReportsTheBulkOfTheBed) {
  const double die_radius = 20.0 * kR;
  const Bed bed = deposit(lognormal(kR, 0.2, 0.5 * kR, 2.0 * kR), 8000, die_radius, 29);
  ASSERT_TRUE(bed.summary.ok()) << bed.summary.brief_report();
  const BulkMeasure bulk = measure_bulk(bed.positions, bed.radii, die_radius);
  EXPECT_EQ(bed.summary.bulk_packing_fraction, bulk.packing_fraction);
  EXPECT_NEAR(bulk.gap, 4.0 * bed.radii.mean(), 1e-18);
  EXPECT_GT(bulk.z_upper - bulk.z_lower, 8.0 * kR);
  EXPECT_GT(bulk.packing_fraction, 0.55);
  EXPECT_LT(bulk.packing_fraction, 0.64);
  EXPECT_GT(bulk.packing_fraction, bed.summary.packing_fraction);
  std::printf("lognormal sigma 0.2 bed of 8000 in a die of 40 R: bulk %.4f, overall %.4f\n",
              bulk.packing_fraction, bed.summary.packing_fraction);
}

TEST(MeasureBulk, TooSmallBedsHaveNoBulkAndBadInputThrows) {
  const Eigen::Matrix3Xd one = Eigen::Vector3d(0.0, 0.0, kR);
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(1, kR);
  EXPECT_TRUE(std::isnan(measure_bulk(one, r, 10.0 * kR).packing_fraction));
  EXPECT_TRUE(
      std::isnan(measure_bulk(Eigen::Matrix3Xd(3, 0), Eigen::VectorXd(0), kR).packing_fraction));
  EXPECT_THROW(measure_bulk(one, Eigen::VectorXd(2), 10.0 * kR), InputError);
  EXPECT_THROW(measure_bulk(one, r, 0.0), InputError);
  EXPECT_THROW(measure_bulk(one, r, 10.0 * kR, 0.0), InputError);
}

}  // namespace
}  // namespace gcm::solver
