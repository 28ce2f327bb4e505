// Ballistic deposition (docs/physics.md §5): hand-made geometries with analytic
// answers, then whole beds checked for overlaps, stability, density and determinism.
#include "gcm/solver/deposition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/error.hpp"

namespace gcm::solver {
namespace {

constexpr double kR = 1.25e-4;          // reference radius, m
constexpr double kContactTol = 1e-9;    // overlaps allowed, in radii (the requirement)
constexpr double kPositionTol = 1e-12;  // hand cases: closed-form positions, in radii
constexpr double kPi = std::numbers::pi;

Eigen::Matrix3Xd centres(std::initializer_list<Eigen::Vector3d> list) {
  Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(list.size()));
  Eigen::Index k = 0;
  for (const auto& v : list) m.col(k++) = v;
  return m;
}

bool has_support(const DropResult& result, int id) {
  return std::find(result.supports.begin(), result.supports.end(), id) != result.supports.end();
}

// ----------------------------------------------------------------------------------
// Independent measurements on a bed.

// Largest pair overlap R_i + R_j - |x_i - x_j| by brute force (no grid), m. Plain
// loops over the raw columns: this is O(N^2) and must stay fast in Debug builds.
double max_pair_overlap(const Eigen::Matrix3Xd& x, const Eigen::VectorXd& radii) {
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
      if (d2 < reach * reach) worst = std::max(worst, reach - std::sqrt(d2));
    }
  }
  return worst;
}

// The coaxial region inner <= r <= radius, z0 <= z <= z1 (a cylinder, or a ring).
struct Region {
  double radius = 0.0;
  double z0 = 0.0;
  double z1 = 0.0;
  double inner = 0.0;
  double volume() const { return kPi * (radius * radius - inner * inner) * (z1 - z0); }
};

Region region_of(const BulkMeasure& bulk) {
  return {.radius = bulk.radius, .z0 = bulk.z_lower, .z1 = bulk.z_upper};
}

// Solid fraction of a region by Monte Carlo, independent of measure_bulk's exact sphere
// cuts: the fraction of uniform random points of the region that lie inside a sphere
// (spheres do not overlap, so a point is in one at most), looked up in a cell grid of edge
// 2 max R. Each point is a Bernoulli trial: standard error sqrt(phi (1 - phi) / samples).
struct Estimate {
  double fraction = 0.0;
  double std_error = 0.0;
};

Estimate monte_carlo_fraction(const Eigen::Matrix3Xd& x, const Eigen::VectorXd& radii,
                              const Region& region, int samples, std::uint64_t seed = 7) {
  // Plain arrays in the loop: it runs millions of times and must stay fast in Debug builds.
  const double edge = 2.0 * radii.maxCoeff();
  const std::array<double, 3> lo{x.row(0).minCoeff(), x.row(1).minCoeff(), x.row(2).minCoeff()};
  std::array<int, 3> dims{};
  for (int k = 0; k < 3; ++k) dims[k] = static_cast<int>((x.row(k).maxCoeff() - lo[k]) / edge) + 1;
  auto cell = [&](double v, int k) { return static_cast<int>(std::floor((v - lo[k]) / edge)); };
  auto index = [&](int cx, int cy, int cz) {
    return (static_cast<std::size_t>(cz) * dims[1] + cy) * dims[0] + cx;
  };
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
  const double* c = x.data();
  const double* r = radii.data();
  for (int i = 0; i < x.cols(); ++i) {
    cells[index(cell(c[3 * i], 0), cell(c[3 * i + 1], 1), cell(c[3 * i + 2], 2))].push_back(i);
  }
  std::mt19937_64 engine(seed);
  auto uniform = [&] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  const double inner2 = region.inner * region.inner;
  const double outer2 = region.radius * region.radius;
  int hits = 0;
  for (int s = 0; s < samples; ++s) {
    const double rho = std::sqrt(inner2 + uniform() * (outer2 - inner2));  // uniform in area
    const double angle = 2.0 * kPi * uniform();
    const double p[3] = {rho * std::cos(angle), rho * std::sin(angle),
                         region.z0 + uniform() * (region.z1 - region.z0)};
    const int px = cell(p[0], 0), py = cell(p[1], 1), pz = cell(p[2], 2);
    bool inside = false;
    for (int cz = std::max(pz - 1, 0); cz <= std::min(pz + 1, dims[2] - 1) && !inside; ++cz) {
      for (int cy = std::max(py - 1, 0); cy <= std::min(py + 1, dims[1] - 1) && !inside; ++cy) {
        for (int cx = std::max(px - 1, 0); cx <= std::min(px + 1, dims[0] - 1) && !inside; ++cx) {
          for (const int i : cells[index(cx, cy, cz)]) {
            const double dx = p[0] - c[3 * i], dy = p[1] - c[3 * i + 1], dz = p[2] - c[3 * i + 2];
            if (dx * dx + dy * dy + dz * dz < r[i] * r[i]) {
              inside = true;
              break;
            }
          }
        }
      }
    }
    hits += inside ? 1 : 0;
  }
  const double phi = static_cast<double>(hits) / samples;
  return {.fraction = phi, .std_error = std::sqrt(phi * (1.0 - phi) / samples)};
}

std::uint64_t fnv1a(const Eigen::Matrix3Xd& x) {
  std::uint64_t h = 1469598103934665603ull;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    std::uint64_t bits = 0;
    const double v = x.data()[k];
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

struct Bed {
  Eigen::VectorXd radii;
  Eigen::Matrix3Xd positions;
  DepositionSummary summary;
};

Bed deposit(int count, double die_radius, std::uint64_t seed, double spread = 0.0) {
  Bed bed;
  bed.radii = Eigen::VectorXd::Constant(count, kR);
  if (spread > 0.0) {
    std::mt19937_64 engine(seed + 1000);
    for (int i = 0; i < count; ++i) {
      const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;
      bed.radii[i] = kR * (1.0 - spread + 2.0 * spread * u);
    }
  }
  const DepositionOptions options{.die_radius = die_radius, .seed = seed};
  bed.summary = deposit_ballistic(bed.radii, options, bed.positions);
  return bed;
}

// ----------------------------------------------------------------------------------
// Options and input.

TEST(DepositionOptions, ValidateNamesTheField) {
  EXPECT_NE(DepositionOptions{}.validate().find("die_radius"), std::string::npos);
  DepositionOptions options{.die_radius = 5e-3};
  EXPECT_EQ(options.validate(), "");
  options.max_moves_per_particle = 0;
  EXPECT_NE(options.validate().find("max_moves_per_particle"), std::string::npos);
  options.max_moves_per_particle = 10;
  options.max_redrops_per_particle = -1;
  EXPECT_NE(options.validate().find("max_redrops_per_particle"), std::string::npos);
}

TEST(Deposition, InvalidInputIsReportedNotThrown) {
  Eigen::Matrix3Xd positions;
  Eigen::VectorXd radii = Eigen::VectorXd::Constant(3, kR);
  radii[1] = -kR;
  DepositionSummary summary = deposit_ballistic(radii, {.die_radius = 5e-3}, positions);
  EXPECT_EQ(summary.status, DepositionStatus::invalid_input);
  EXPECT_NE(summary.message.find("radii[1]"), std::string::npos);
  radii[1] = kR;
  summary = deposit_ballistic(radii, {.die_radius = 2.9 * kR}, positions);
  EXPECT_EQ(summary.status, DepositionStatus::invalid_input);
  EXPECT_NE(summary.message.find("die_radius must be >= 3 x the largest radius"), std::string::npos)
      << summary.message;
  EXPECT_EQ(positions.cols(), 0);
  // The die rule's bound itself is allowed (gcm/core/die.hpp).
  summary = deposit_ballistic(radii, {.die_radius = 3.0 * kR}, positions);
  EXPECT_EQ(summary.status, DepositionStatus::complete) << summary.message;
  EXPECT_THROW(
      drop_sphere(Eigen::Matrix3Xd(3, 0), Eigen::VectorXd(0), 5e-3, kR, Eigen::Vector2d(5e-3, 0.0)),
      InputError);
}

// ----------------------------------------------------------------------------------
// Hand cases: one drop onto a fixed arrangement, with the answer in closed form.

// Three spheres on the punch, centres at distance a from the origin, 120 deg apart:
// the dropped sphere ends over the centroid at z = R + sqrt(4R^2 - a^2), on the
// three of them, wherever inside the triangle it was dropped (it falls on one, rolls
// into a groove, then into the nest).
TEST(DepositionHandCase, NestOfThreeSpheresOnThePunch) {
  for (const double a : {2.0 / std::sqrt(3.0), 1.3}) {  // touching, then apart
    Eigen::Matrix3Xd bed(3, 3);
    for (int k = 0; k < 3; ++k) {
      const double angle = 2.0 * kPi * k / 3.0;
      bed.col(k) = Eigen::Vector3d(a * kR * std::cos(angle), a * kR * std::sin(angle), kR);
    }
    const Eigen::VectorXd radii = Eigen::VectorXd::Constant(3, kR);
    const double nest = kR + kR * std::sqrt(4.0 - a * a);
    const std::vector<Eigen::Vector2d> drops{{0.05, 0.02}, {-0.3, 0.1}, {0.2, -0.35},
                                             {0.0, 0.4},   {0.45, 0.0}, {-0.2, -0.25}};
    for (const Eigen::Vector2d& drop : drops) {
      const DropResult result = drop_sphere(bed, radii, 20 * kR, kR, drop * kR);
      SCOPED_TRACE(::testing::Message() << "a = " << a << ", drop " << drop.transpose());
      ASSERT_TRUE(result.stable);
      EXPECT_NEAR(result.position.z(), nest, kPositionTol * kR);
      EXPECT_NEAR(result.position.x(), 0.0, kPositionTol * kR);
      EXPECT_NEAR(result.position.y(), 0.0, kPositionTol * kR);
      EXPECT_EQ(result.supports.size(), 3u);
      EXPECT_GE(result.moves, 2);  // a drop off the centroid falls, then rolls
    }
  }
}

// One sphere of radius R on the punch: a sphere dropped on it rolls down the
// vertical plane through its centre and the drop point and lands on the punch at the
// support's equator, 2R from its centre along the drop direction.
TEST(DepositionHandCase, RollsOffASingleSphere) {
  const Eigen::Matrix3Xd bed = centres({{0.0, 0.0, kR}});
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(1, kR);
  const Eigen::Vector2d drop(0.3 * kR, -0.4 * kR);
  const DropResult result = drop_sphere(bed, radii, 20 * kR, kR, drop);
  ASSERT_TRUE(result.stable);
  const Eigen::Vector2d expected = 2.0 * kR * drop.normalized();
  EXPECT_NEAR(result.position.z(), kR, kPositionTol * kR);
  EXPECT_NEAR(result.position.x(), expected.x(), kPositionTol * kR);
  EXPECT_NEAR(result.position.y(), expected.y(), kPositionTol * kR);
  EXPECT_EQ(result.supports, std::vector<int>{kLowerPunch});
}

// A support of radius 2R: the dropped sphere leaves it at its equator (z = 2R, 3R from
// its axis) and falls vertically to the punch, no longer touching it.
TEST(DepositionHandCase, LeavesALargeSphereAtItsEquator) {
  const Eigen::Matrix3Xd bed = centres({{0.0, 0.0, 2.0 * kR}});
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(1, 2.0 * kR);
  const Eigen::Vector2d drop(-0.2 * kR, 0.1 * kR);
  const DropResult result = drop_sphere(bed, radii, 20 * kR, kR, drop);
  ASSERT_TRUE(result.stable);
  const Eigen::Vector2d expected = 3.0 * kR * drop.normalized();
  EXPECT_NEAR(result.position.z(), kR, kPositionTol * kR);
  EXPECT_NEAR(result.position.x(), expected.x(), kPositionTol * kR);
  EXPECT_NEAR(result.position.y(), expected.y(), kPositionTol * kR);
  EXPECT_EQ(result.moves, 3);  // fall, roll to the equator, fall
}

// Dropped exactly on top of a sphere (an unstable equilibrium): it must still roll
// off, in some direction, to the punch 2R away.
TEST(DepositionHandCase, BalancedOnTopStillRollsOff) {
  const Eigen::Matrix3Xd bed = centres({{0.1 * kR, 0.2 * kR, kR}});
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(1, kR);
  const DropResult result =
      drop_sphere(bed, radii, 20 * kR, kR, Eigen::Vector2d(0.1 * kR, 0.2 * kR));
  ASSERT_TRUE(result.stable);
  EXPECT_NEAR(result.position.z(), kR, kPositionTol * kR);
  EXPECT_NEAR((result.position - bed.col(0)).norm(), 2.0 * kR, kPositionTol * kR);
}

// Two touching spheres on the punch along x: a sphere dropped near the middle, just
// off their line, rolls on one into the groove, whose circle (radius sqrt(3) R in the
// plane x = 0) takes it down to the punch at y = +-sqrt(3) R.
TEST(DepositionHandCase, RollsDownTheGrooveOfTwoSpheres) {
  const Eigen::Matrix3Xd bed = centres({{-kR, 0.0, kR}, {kR, 0.0, kR}});
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(2, kR);
  for (const double side : {1.0, -1.0}) {
    const DropResult result =
        drop_sphere(bed, radii, 20 * kR, kR, Eigen::Vector2d(0.15 * kR, side * 0.05 * kR));
    ASSERT_TRUE(result.stable);
    EXPECT_NEAR(result.position.x(), 0.0, kPositionTol * kR);
    EXPECT_NEAR(result.position.y(), side * std::sqrt(3.0) * kR, kPositionTol * kR);
    EXPECT_NEAR(result.position.z(), kR, kPositionTol * kR);
    EXPECT_EQ(result.moves, 3);  // fall, roll on one sphere, roll in the groove
  }
}

// A tilted groove: A = (0, 0, R) on the punch, B = (2R, 0, 2.5R) held above it. A
// sphere dropped near B rolls off B onto A and into their groove: the circle about the
// axis a = (0.8, 0, 0.6) through q = A + s a (s = 1.25 R), radius rho = sqrt(4R^2 - s^2).
// B's force, proportional to s m_z - a_z rho for the radial unit m of the circle,
// vanishes at m_z = a_z rho / s: there the sphere leaves B and rolls on A alone, in
// the vertical plane through A and that point, down to the punch at 2R from A.
TEST(DepositionHandCase, LeavesTheUpperSupportOfATiltedGroove) {
  const Eigen::Matrix3Xd bed = centres({{0.0, 0.0, kR}, {2.0 * kR, 0.0, 2.5 * kR}});
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(2, kR);
  const Eigen::Vector3d axis(0.8, 0.0, 0.6);
  const double s = 1.25 * kR;
  const double rho = std::sqrt(4.0 * kR * kR - s * s);
  const double m_z = axis.z() * rho / s;
  const double m_x = -axis.z() * m_z / axis.x();  // m is orthogonal to the axis
  const Eigen::Vector3d m(m_x, std::sqrt(1.0 - m_x * m_x - m_z * m_z), m_z);
  const Eigen::Vector3d leave = bed.col(0) + s * axis + rho * m;
  const Eigen::Vector2d expected = 2.0 * kR * leave.head<2>().normalized();
  for (const Eigen::Vector2d& drop :
       {Eigen::Vector2d(1.9, 0.02), Eigen::Vector2d(1.7, 0.02), Eigen::Vector2d(1.5, 0.1)}) {
    SCOPED_TRACE(::testing::Message() << "drop " << drop.transpose() << " R");
    const DropResult result = drop_sphere(bed, radii, 20 * kR, kR, drop * kR);
    ASSERT_TRUE(result.stable);
    EXPECT_NEAR(result.position.x(), expected.x(), kPositionTol * kR);
    EXPECT_NEAR(result.position.y(), expected.y(), kPositionTol * kR);
    EXPECT_NEAR(result.position.z(), kR, kPositionTol * kR);
    EXPECT_EQ(result.moves, 4);  // fall, roll on B, groove, roll on A
  }
}

// Two spheres on the punch, touching each other and the die wall at azimuths
// +-alpha (w sin alpha = R, w = D/2 - R). Dropped between their line and the wall, a
// sphere ends in the nest of the wall and the two spheres, which is stable (the wall
// pushes inwards, the spheres carry the weight): azimuth 0, r = w and
// z = R + sqrt(3R^2 - w^2 (1 - cos alpha)^2), with the wall among its supports.
// Dropped inside their line, it rolls down the other side of the same groove to the
// punch at x = w cos alpha - sqrt(3) R.
TEST(DepositionHandCase, NestOfTheDieWallAndTwoSpheres) {
  const double die_radius = 10.0 * kR;
  const double w = die_radius - kR;
  const double sin_a = kR / w;
  const double cos_a = std::sqrt(1.0 - sin_a * sin_a);
  const Eigen::Matrix3Xd bed = centres({{w * cos_a, w * sin_a, kR}, {w * cos_a, -w * sin_a, kR}});
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(2, kR);
  const double nest = kR + std::sqrt(3.0 * kR * kR - w * w * (1.0 - cos_a) * (1.0 - cos_a));
  const double b = 0.05;  // azimuth of a drop on the wall, rad
  for (const Eigen::Vector2d& drop :
       {Eigen::Vector2d(w, 0.0), Eigen::Vector2d(w - 0.03 * kR, 0.01 * kR),
        Eigen::Vector2d(w * std::cos(b), w * std::sin(b)),
        Eigen::Vector2d(w * std::cos(b), -w * std::sin(b))}) {
    SCOPED_TRACE(::testing::Message() << "drop " << (drop / kR).transpose() << " R");
    const DropResult result = drop_sphere(bed, radii, die_radius, kR, drop);
    ASSERT_TRUE(result.stable);
    EXPECT_NEAR(result.position.x(), w, kPositionTol * kR);
    EXPECT_NEAR(result.position.y(), 0.0, kPositionTol * kR);
    EXPECT_NEAR(result.position.z(), nest, kPositionTol * kR);
    EXPECT_TRUE(has_support(result, kDieWall));
    EXPECT_TRUE(has_support(result, 0) && has_support(result, 1));
  }
  const DropResult inside =
      drop_sphere(bed, radii, die_radius, kR, Eigen::Vector2d(w - 0.3 * kR, 0.2 * kR));
  ASSERT_TRUE(inside.stable);
  EXPECT_NEAR(inside.position.x(), w * cos_a - std::sqrt(3.0) * kR, kPositionTol * kR);
  EXPECT_NEAR(inside.position.y(), 0.0, kPositionTol * kR);
  EXPECT_NEAR(inside.position.z(), kR, kPositionTol * kR);
}

// A sphere of radius 1.2 R on the punch, 0.3 R from the wall. A sphere dropped just
// outside it rolls outwards onto the wall, then down the groove of the wall and the
// sphere (the intersection of a cylinder and a sphere), leaves at the sphere's
// equator (z = 1.2 R) and slides down the wall to the punch: it ends at r = w,
// z = R, 2.2 R horizontally from the support, on the side it was dropped.
TEST(DepositionHandCase, RollsDownTheGrooveOfTheWallAndASphere) {
  const double die_radius = 10.0 * kR;
  const double w = die_radius - kR;
  const double rb = 1.2 * kR;
  const double rho = die_radius - rb - 0.3 * kR;  // support centre from the axis
  const Eigen::Matrix3Xd bed = centres({{rho, 0.0, rb}});
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(1, rb);
  // End: r = w and 2.2 R from (rho, 0) horizontally: x = (w^2 + rho^2 - d^2) / (2 rho).
  const double d = kR + rb;
  const double x_end = (w * w + rho * rho - d * d) / (2.0 * rho);
  const double y_end = std::sqrt(w * w - x_end * x_end);
  for (const double side : {1.0, -1.0}) {
    const DropResult result =
        drop_sphere(bed, radii, die_radius, kR, Eigen::Vector2d(rho + 0.25 * kR, side * 0.3 * kR));
    ASSERT_TRUE(result.stable);
    EXPECT_NEAR(result.position.x(), x_end, kPositionTol * kR);
    EXPECT_NEAR(result.position.y(), side * y_end, kPositionTol * kR);
    EXPECT_NEAR(result.position.z(), kR, kPositionTol * kR);
    EXPECT_EQ(result.moves, 4);  // fall, roll on the sphere, wall groove, slide down
  }
}

TEST(DepositionHandCase, RunningOutOfMovesIsReported) {
  const Eigen::Matrix3Xd bed = centres({{0.0, 0.0, kR}});
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(1, kR);
  const DropResult result =
      drop_sphere(bed, radii, 20 * kR, kR, Eigen::Vector2d(0.3 * kR, 0.0), /*max_moves=*/1);
  EXPECT_FALSE(result.stable);
  EXPECT_EQ(result.moves, 1);
  EXPECT_GT(result.position.z(), kR);  // still on the support, not yet on the punch
}

// ----------------------------------------------------------------------------------
// check_bed must be able to fail.

TEST(DepositionCheck, DetectsEachKindOfDefect) {
  const double die_radius = 10.0 * kR;
  const double tol = kContactTol * kR;
  const Eigen::VectorXd two = Eigen::VectorXd::Constant(2, kR);
  // Two spheres side by side on the punch: fine.
  StabilityReport report =
      check_bed(centres({{0.0, 0.0, kR}, {2.0 * kR, 0.0, kR}}), two, die_radius, tol);
  EXPECT_TRUE(report.ok) << report.message;
  EXPECT_EQ(report.on_punch, 2);
  // Overlap by 1e-8 R.
  report = check_bed(centres({{0.0, 0.0, kR}, {(2.0 - 1e-8) * kR, 0.0, kR}}), two, die_radius, tol);
  EXPECT_FALSE(report.ok);
  EXPECT_EQ(report.overlapping_pairs, 1);
  EXPECT_NEAR(report.max_overlap, 1e-8 * kR, 1e-12 * kR);
  // Floating above the punch, and resting on one sphere only.
  report = check_bed(centres({{0.0, 0.0, kR}, {0.0, 0.0, 3.0 * kR}}), two, die_radius, tol);
  EXPECT_FALSE(report.ok);
  EXPECT_EQ(report.unstable, 1);
  EXPECT_EQ(report.first_unstable, 1);
  // Through the wall, and below the punch.
  report = check_bed(centres({{die_radius - 0.9 * kR, 0.0, kR}, {0.0, 0.0, 0.9 * kR}}), two,
                     die_radius, tol);
  EXPECT_EQ(report.outside_die, 1);
  EXPECT_EQ(report.below_punch, 1);
  // On three spheres, but outside their triangle: unstable.
  Eigen::Matrix3Xd four(3, 4);
  for (int k = 0; k < 3; ++k) {
    const double angle = 2.0 * kPi * k / 3.0;
    four.col(k) = Eigen::Vector3d(1.3 * kR * std::cos(angle), 1.3 * kR * std::sin(angle), kR);
  }
  const Eigen::VectorXd radii4 = Eigen::VectorXd::Constant(4, kR);
  four.col(3) = Eigen::Vector3d(0.0, 0.0, kR + kR * std::sqrt(4.0 - 1.69));
  EXPECT_TRUE(check_bed(four, radii4, die_radius, tol).ok);
  four.col(3) = four.col(0) + Eigen::Vector3d(0.0, 0.0, 2.0 * kR);  // on top of one
  EXPECT_EQ(check_bed(four, radii4, die_radius, tol).unstable, 1);
}

// ----------------------------------------------------------------------------------
// check_bed and measure_bulk refuse the same bad beds (one set of checks,
// solver/src/bed_arguments.hpp), each message naming its function.
TEST(BedArguments, CheckBedAndMeasureBulkRefuseTheSameBedsByName) {
  auto message = [](auto&& call) {
    try {
      call();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  const Eigen::Matrix3Xd one = Eigen::Vector3d(0.0, 0.0, kR);
  const Eigen::VectorXd radius = Eigen::VectorXd::Constant(1, kR);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    Eigen::Matrix3Xd positions;
    Eigen::VectorXd radii;
    double die_radius;
    std::string what;
  };
  const Bad bad[] = {
      {one, Eigen::VectorXd::Constant(2, kR), 5e-3, "1 centres but 2 radii"},
      {one, radius, 0.0, "die_radius must be finite and > 0"},
      {one, radius, nan, "die_radius must be finite and > 0"},
      {one, Eigen::VectorXd::Constant(1, -kR), 5e-3,
       "centres must be finite and radii finite and > 0"},
      {Eigen::Vector3d(nan, 0.0, kR), radius, 5e-3,
       "centres must be finite and radii finite and > 0"},
  };
  for (const Bad& b : bad) {
    EXPECT_EQ(message([&] { check_bed(b.positions, b.radii, b.die_radius, 1e-9); }),
              "check_bed: " + b.what);
    EXPECT_EQ(message([&] { measure_bulk(b.positions, b.radii, b.die_radius); }),
              "measure_bulk: " + b.what);
  }
}

// measure_bulk on arrangements with a closed-form answer.

// One sphere T of radius R in a region of radius a = R/2: the bulk is set by a marker
// sphere M high above it in the same (single) column, which fixes the free surface at
// its top, 9 R, and lies wholly above z_upper = 9 R - gap (gap = 2.5 R; die radius
// a + gap). Region: r <= R/2, 2.5 R <= z <= 6.5 R, volume pi R^3.
//  - T centred on the cylinder wall, (R/2, 0, 4 R): Viviani's solid, the sphere inside a
//    cylinder of half its radius through its centre, volume (2 pi / 3 - 8 / 9) R^3
//    (2 int int sqrt(R^2 - rho^2) over the disc rho <= R cos(theta)): the lens slices;
//  - the same on the lower plane z = 2.5 R: half of it, by symmetry: plane and lens;
//  - T on the axis, (0, 0, 4 R): the coaxial cylinder through the sphere,
//    (4 pi / 3) (R^3 - (R^2 - a^2)^(3/2)): whole-disc slices.
TEST(MeasureBulk, ClosedFormVolumes) {
  constexpr double kGapRadii = 2.5;
  const double a = 0.5 * kR;
  const double die_radius = a + kGapRadii * kR;
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(2, kR);
  const Eigen::Vector3d marker(0.0, 0.0, 8.0 * kR);
  const double viviani = (2.0 * kPi / 3.0 - 8.0 / 9.0) * kR * kR * kR;
  const double coaxial = 4.0 * kPi / 3.0 * (kR * kR * kR - std::pow(kR * kR - a * a, 1.5));
  struct Case {
    Eigen::Vector3d centre;
    double volume;
  };
  for (const Case& c :
       {Case{{a, 0.0, 4.0 * kR}, viviani}, Case{{0.0, -a, kGapRadii * kR}, 0.5 * viviani},
        Case{{0.0, 0.0, 4.0 * kR}, coaxial}}) {
    SCOPED_TRACE(::testing::Message() << "centre " << (c.centre / kR).transpose() << " R");
    const BulkMeasure bulk =
        measure_bulk(centres({c.centre, marker}), radii, die_radius, kGapRadii);
    EXPECT_NEAR(bulk.gap, kGapRadii * kR, 1e-15 * kR);
    EXPECT_NEAR(bulk.radius, a, 1e-12 * kR);
    EXPECT_NEAR(bulk.z_lower, kGapRadii * kR, 1e-15 * kR);
    EXPECT_NEAR(bulk.surface, 9.0 * kR, 1e-12 * kR);
    EXPECT_NEAR(bulk.z_upper, 6.5 * kR, 1e-12 * kR);
    const double region_volume = kPi * a * a * 4.0 * kR;
    // The header's accuracy: the cylinder cut to about 1e-6 of the sphere's volume.
    const double sphere = 4.0 / 3.0 * kPi * kR * kR * kR;
    EXPECT_NEAR(bulk.packing_fraction * region_volume, c.volume, 2e-6 * sphere);
  }
}

// ----------------------------------------------------------------------------------
// Whole beds.

TEST(Deposition, NoOverlapNoEscapeNothingBelowThePunch) {
  const double die_radius = 10.0 * kR;
  const Bed bed = deposit(3000, die_radius, 11);
  ASSERT_TRUE(bed.summary.ok()) << bed.summary.brief_report();
  ASSERT_EQ(bed.positions.cols(), 3000);
  EXPECT_LE(max_pair_overlap(bed.positions, bed.radii), kContactTol * kR);
  double max_r = 0.0;
  double min_z = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < bed.positions.cols(); ++i) {
    max_r = std::max(max_r, std::hypot(bed.positions(0, i), bed.positions(1, i)));
    min_z = std::min(min_z, bed.positions(2, i));
  }
  EXPECT_LE(max_r + kR, die_radius + kContactTol * kR);
  EXPECT_GE(min_z - kR, -kContactTol * kR);
  // The bed reaches the wall and the punch: contacts are exact, not approximate.
  EXPECT_GE(max_r + kR, die_radius - kContactTol * kR);
  EXPECT_LE(min_z - kR, kContactTol * kR);
}

TEST(Deposition, EverySphereIsStable) {
  const double die_radius = 10.0 * kR;
  const Bed bed = deposit(3000, die_radius, 12);
  ASSERT_TRUE(bed.summary.ok()) << bed.summary.brief_report();
  const StabilityReport report = check_bed(bed.positions, bed.radii, die_radius, kContactTol * kR);
  EXPECT_TRUE(report.ok) << report.message;
  EXPECT_EQ(report.unstable, 0);
  EXPECT_EQ(report.on_punch, bed.summary.on_punch);
  EXPECT_GT(bed.summary.on_die_wall, 0);  // the wall does carry spheres
  EXPECT_GT(report.on_die_wall, 0);       // ... some of them with no other stable triple
  EXPECT_NEAR(report.bed_height, bed.summary.bed_height, 1e-15);
  EXPECT_NEAR(report.packing_fraction, bed.summary.packing_fraction, 1e-12);
  EXPECT_EQ(bed.summary.redrops, 0);
  EXPECT_GT(bed.summary.total_moves, 3000);
}

// Bulk fraction (Visscher-Bolsterli: about 0.58) in the region 4R from the wall, the
// punch and the free surface (measure_bulk), checked against a Monte-Carlo estimate in the
// same region; lower within a diameter of the wall and of the punch (docs/physics.md §5).
void expect_reference_densities(const Bed& bed, double die_radius) {
  ASSERT_TRUE(bed.summary.ok()) << bed.summary.brief_report();
  const BulkMeasure bulk = measure_bulk(bed.positions, bed.radii, die_radius);
  const Region region = region_of(bulk);
  ASSERT_GT(region.z1 - region.z0, 8.0 * kR);
  const double phi = bulk.packing_fraction;
  EXPECT_EQ(bed.summary.bulk_packing_fraction, phi);  // the summary reports this measure
  EXPECT_GT(phi, 0.57);
  EXPECT_LT(phi, 0.60);
  constexpr int kSamples = 400000;
  const Estimate mc = monte_carlo_fraction(bed.positions, bed.radii, region, kSamples);
  EXPECT_NEAR(phi, mc.fraction, 4.0 * mc.std_error);
  // The free surface is where the dense bed ends: the bulk's top layer (R thick) is as
  // dense as the bulk, the 2R about the surface half as dense (a ballistic bed thins out
  // over a few diameters: about 0.5 phi there in these beds).
  constexpr int kCoarse = kSamples / 4;  // for the differences of 0.02 or more below
  const Region top_layer{.radius = region.radius, .z0 = region.z1 - kR, .z1 = region.z1};
  EXPECT_NEAR(monte_carlo_fraction(bed.positions, bed.radii, top_layer, kCoarse).fraction, phi,
              0.02);
  const Region surface{.radius = region.radius, .z0 = bulk.surface - kR, .z1 = bulk.surface + kR};
  const double at_surface =
      monte_carlo_fraction(bed.positions, bed.radii, surface, kCoarse).fraction;
  EXPECT_GT(at_surface, 0.3 * phi);
  EXPECT_LT(at_surface, 0.75 * phi);
  // First layer on the punch, and the ring one diameter wide along the wall.
  const Region punch_layer{.radius = region.radius, .z0 = 0.0, .z1 = 2.0 * kR};
  const Estimate punch = monte_carlo_fraction(bed.positions, bed.radii, punch_layer, kCoarse);
  EXPECT_LT(punch.fraction, phi - 0.05);
  const Region ring{
      .radius = die_radius, .z0 = region.z0, .z1 = region.z1, .inner = die_radius - 2.0 * kR};
  const Estimate wall = monte_carlo_fraction(bed.positions, bed.radii, ring, kCoarse);
  EXPECT_LT(wall.fraction, phi - 0.02);
  EXPECT_LT(bed.summary.packing_fraction, phi);  // the rough top counts in the overall value
}

TEST(Deposition, BulkPackingFractionInANarrowDie) {
  const double die_radius = 12.0 * kR;
  expect_reference_densities(deposit(5000, die_radius, 21), die_radius);
}

// The reference die, 40 diameters wide (12,000 spheres: about 17 R of dense bed).
TEST(Deposition, BulkPackingFractionInADieFortyDiametersWide) {
  const double die_radius = 40.0 * kR;
  expect_reference_densities(deposit(12000, die_radius, 22), die_radius);
}

// Every sphere brings exactly three contacts (its supports) and receives on average
// three from the spheres above, so the mean number of touching neighbours of bulk
// spheres is 6; spurious contacts or missing supports would move it.
TEST(Deposition, BulkCoordinationIsSix) {
  const double die_radius = 10.0 * kR;
  const Bed bed = deposit(4000, die_radius, 41);
  ASSERT_TRUE(bed.summary.ok()) << bed.summary.brief_report();
  const Eigen::Index n = bed.positions.cols();
  std::vector<int> z(static_cast<std::size_t>(n), 0);
  const double* p = bed.positions.data();
  const double touch = 2.0 * kR * (1.0 + kContactTol);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double dx = p[3 * i] - p[3 * j];
      const double dy = p[3 * i + 1] - p[3 * j + 1];
      const double dz = p[3 * i + 2] - p[3 * j + 2];
      if (dx * dx + dy * dy + dz * dz <= touch * touch) {
        ++z[static_cast<std::size_t>(i)];
        ++z[static_cast<std::size_t>(j)];
      }
    }
  }
  const Region bulk = region_of(measure_bulk(bed.positions, bed.radii, die_radius));
  double sum = 0.0;
  int count = 0;
  int too_few_contacts = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double z_i = bed.positions(2, i);
    if (z_i - kR > kContactTol * kR && z[static_cast<std::size_t>(i)] < 2) ++too_few_contacts;
    if (std::hypot(bed.positions(0, i), bed.positions(1, i)) > bulk.radius || z_i < bulk.z0 ||
        z_i > bulk.z1) {
      continue;
    }
    sum += z[static_cast<std::size_t>(i)];
    ++count;
  }
  ASSERT_GT(count, 500);
  EXPECT_NEAR(sum / count, 6.0, 0.15);
  EXPECT_EQ(too_few_contacts, 0);  // off the punch: >= 2 spheres (and the wall) or 3
}

TEST(Deposition, SameSeedSameBedDifferentSeedDifferentBed) {
  const double die_radius = 10.0 * kR;
  const Bed a = deposit(2000, die_radius, 5);
  const Bed b = deposit(2000, die_radius, 5);
  const Bed c = deposit(2000, die_radius, 6);
  ASSERT_TRUE(a.summary.ok() && b.summary.ok() && c.summary.ok());
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(),
                        sizeof(double) * static_cast<std::size_t>(a.positions.size())),
            0);
  EXPECT_EQ(a.summary.total_moves, b.summary.total_moves);
  EXPECT_GT((a.positions - c.positions).cwiseAbs().maxCoeff(), kR);
}

// The bed of a seed does not depend on compiler, optimisation level or maths library
// (only IEEE-exact operations are used): this checksum was produced alike by GCC 12
// at -O0 and -O2 and by Clang 14 at -O2, for the default x86-64 target (builds that
// let the compiler fuse a*b+c, e.g. -march=native with GCC, give other, equally
// valid beds). A deliberate change of the algorithm changes it: the failure message
// prints the new value to paste here.
TEST(Deposition, SeedGivesTheSameBedOnEveryBuild) {
  const Bed bed = deposit(1000, 10.0 * kR, 2024);
  ASSERT_TRUE(bed.summary.ok());
  EXPECT_EQ(fnv1a(bed.positions), 0xd52fbdaa4f001c44ull) << std::hex << fnv1a(bed.positions);
}

TEST(Deposition, PolydisperseBedsAreStableWithoutOverlap) {
  const double die_radius = 12.0 * kR;
  const Bed bed = deposit(3000, die_radius, 31, /*spread=*/0.2);  // uniform 0.8 - 1.2 R
  ASSERT_TRUE(bed.summary.ok()) << bed.summary.brief_report();
  EXPECT_GT(bed.radii.maxCoeff(), 1.19 * kR);
  EXPECT_LT(bed.radii.minCoeff(), 0.81 * kR);
  EXPECT_LE(max_pair_overlap(bed.positions, bed.radii), kContactTol * kR);
  const StabilityReport report = check_bed(bed.positions, bed.radii, die_radius, kContactTol * kR);
  EXPECT_TRUE(report.ok) << report.message;
}

TEST(Deposition, ExhaustedRedropsAreReportedAsFailure) {
  Eigen::Matrix3Xd positions;
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(40, kR);
  const DepositionOptions options{.die_radius = 3.0 * kR,
                                  .seed = 3,
                                  .max_moves_per_particle = 1,
                                  .max_redrops_per_particle = 2};
  const DepositionSummary summary = deposit_ballistic(radii, options, positions);
  EXPECT_EQ(summary.status, DepositionStatus::failed);
  EXPECT_FALSE(summary.ok());
  EXPECT_NE(summary.message.find("no stable position"), std::string::npos);
  EXPECT_LT(summary.particles, 40);
  EXPECT_EQ(positions.cols(), summary.particles);
  EXPECT_GE(summary.redrops, 3);
}

// The reference bed: 40,000 spheres, R = 0.125 mm, 10 mm die. Its time is measured by
// BM_Deposition in bench/, not asserted here (the test prints it).
TEST(DepositionReference, FortyThousandSpheresInTheReferenceDie) {
#ifndef NDEBUG
  GTEST_SKIP() << "40,000 spheres: optimised builds only";
#endif
  const double die_radius = 5e-3;
  const Bed bed = deposit(40000, die_radius, 1);
  ASSERT_TRUE(bed.summary.ok()) << bed.summary.brief_report();
  const BulkMeasure bulk = measure_bulk(bed.positions, bed.radii, die_radius);
  const double phi = bulk.packing_fraction;
  const Estimate mc = monte_carlo_fraction(bed.positions, bed.radii, region_of(bulk), 400000);
  const StabilityReport report = check_bed(bed.positions, bed.radii, die_radius, kContactTol * kR);
  std::printf(
      "40k reference bed: %.3f s; bulk packing fraction %.4f (Monte Carlo %.4f +- "
      "%.4f); overall %.4f (bed height %.4f mm); %lld moves; %d on the punch, %d on the wall\n",
      bed.summary.seconds, phi, mc.fraction, mc.std_error, bed.summary.packing_fraction,
      bed.summary.bed_height * 1e3, static_cast<long long>(bed.summary.total_moves),
      bed.summary.on_punch, bed.summary.on_die_wall);
  EXPECT_TRUE(report.ok) << report.message;
  EXPECT_GT(phi, 0.57);
  EXPECT_LT(phi, 0.60);
  EXPECT_EQ(bed.summary.bulk_packing_fraction, phi);
  EXPECT_NEAR(phi, mc.fraction, 4.0 * mc.std_error);
}

}  // namespace
}  // namespace gcm::solver
