// Runs gcm-simulate to deposit 5,000 equal spheres (a ballistic bed), reads frame 0 (the
// bed before the first load step) back from its file with gcm::io, and checks the bed with
// this file's own geometry, none of the solver's: no sphere overlaps another, the die wall
// or a punch, and every sphere is stable under gravity along -z (docs/physics.md §5):
// it rests on the lower punch, or the vertical through its centre passes inside the
// triangle of three of its supports (touching spheres, or its contact point on the die
// wall), projected on the horizontal plane, and they push it upwards. Any touching sphere
// may be a support, so the check does not rely on the file keeping deposition order.
//
// Why that criterion: a frictionless sphere in equilibrium under its weight needs contact
// forces f_k >= 0 along the normals n_k (from contact point p_k to the centre c) with
// sum f_k n_k = weight. The horizontal parts cancel only for f_k = t lambda_k, lambda the
// barycentric coordinates of the centre's projection in the triangle of the projected
// contact points (p_k - c = -R n_k), so the projection must lie inside it; the vertical
// part t sum lambda_k n_z,k is the weight only if sum lambda_k n_z,k > 0. A support below
// the centre has n_z > 0; the die wall n_z = 0 (it balances, never carries). A support
// above the centre (n_z < 0) is real: about one sphere in ten rolls in a groove until it
// wedges under an earlier sphere, which then holds it with the two below; counting only
// supports below the centre would call those ~480 spheres unstable.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/frame.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_manifest.hpp"

namespace {

namespace fs = std::filesystem;

constexpr double kRadius = 1.25e-4;      // m, the paper's R
constexpr double kDieDiameter = 2.5e-3;  // m: 20 R, bed height about 6 diameters as in the paper
constexpr int kCount = 5000;

// Contacts are exact to round-off in a deposited bed (docs/physics.md §5). Touching,
// overlapping and "inside the triangle" are all decided to 1e-9 R: far above the round-off
// of the construction (coordinates up to ~120 R carry ~1e-14 R per operation, the nest
// and groove solutions a few hundred operations), far below any mechanical quantity
// (the analysis counts contacts from 1e-4 R of overlap; a load step compresses by
// ~1e-3 R). The same bound as the deposition's own requirement.
constexpr double kTolerance = 1e-9;  // in radii

// Uniform grid of cubic cells of edge >= the largest touching distance: spheres that touch
// or overlap sit in the same or adjacent cells.
class CellGrid {
 public:
  CellGrid(const Eigen::Matrix3Xd& x, double edge) : edge_(edge) {
    lo_ = x.rowwise().minCoeff();
    const Eigen::Vector3d span = x.rowwise().maxCoeff() - lo_;
    for (int k = 0; k < 3; ++k) dims_[k] = static_cast<int>(span[k] / edge_) + 1;
    cells_.resize(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2]);
    for (int i = 0; i < x.cols(); ++i) cells_[index(cell_of(x.col(i)))].push_back(i);
  }

  // Calls visit(j) for every sphere in the 27 cells around point p.
  template <class Visit>
  void for_each_near(const Eigen::Vector3d& p, Visit visit) const {
    const std::array<int, 3> c = cell_of(p);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const std::array<int, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
          if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= dims_[0] || n[1] >= dims_[1] ||
              n[2] >= dims_[2]) {
            continue;
          }
          for (const int j : cells_[index(n)]) visit(j);
        }
      }
    }
  }

 private:
  std::array<int, 3> cell_of(const Eigen::Vector3d& p) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
      c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo_[k]) / edge_)), 0, dims_[k] - 1);
    }
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0];
  }

  double edge_;
  Eigen::Vector3d lo_;
  std::array<int, 3> dims_{};
  std::vector<std::vector<int>> cells_;
};

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// A contact that can push on a sphere: its contact point projected on the horizontal
// plane, and the vertical component of its unit normal from the contact point to the
// sphere's centre (> 0 below the centre, < 0 above, 0 for the die wall).
struct Support {
  Eigen::Vector2d point;
  double normal_z = 0.0;
  bool wall = false;
};

// How three supports hold a sphere whose centre projects to p: the horizontal parts of
// forces f_k >= 0 along their normals cancel only for f = t lambda with lambda the
// barycentric coordinates of p in the projected triangle, all >= 0 (p inside, or within
// `tol`, m, of an edge); the vertical sum t sum lambda_k n_z,k then carries the weight only
// if sum lambda_k n_z,k > 0. A degenerate (collinear) triangle holds nothing.
bool holds(const Eigen::Vector2d& p, const Support& a, const Support& b, const Support& c,
           double tol) {
  const double area2 = cross(b.point - a.point, c.point - a.point);
  const double longest = std::max(
      {(b.point - a.point).norm(), (c.point - b.point).norm(), (a.point - c.point).norm()});
  if (std::abs(area2) <= tol * longest) return false;
  const std::array<const Support*, 3> s{&a, &b, &c};
  double lift = 0.0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d& u = s[(k + 1) % 3]->point;
    const Eigen::Vector2d& v = s[(k + 2) % 3]->point;
    // lambda_k = twice the area of (p, u, v) over twice the triangle's; its distance from
    // the edge u-v is lambda_k times the height of vertex k over that edge.
    const double lambda = cross(u - p, v - p) / area2;
    const double height = std::abs(area2) / (v - u).norm();
    if (lambda * height < -tol) return false;
    lift += std::max(lambda, 0.0) * s[k]->normal_z;
  }
  return lift > 0.0;
}

struct Verdict {
  int overlapping_pairs = 0;
  double max_overlap = 0.0;  // largest overlap of two spheres or a sphere and a wall, in radii
  int through_die_wall = 0;
  int below_lower_punch = 0;
  int above_upper_punch = 0;
  int on_lower_punch = 0;
  int touching_die_wall = 0;
  int touching_upper_punch = 0;
  int held_by_wall = 0;     // every triple that holds the sphere includes the die wall
  int held_from_above = 0;  // every triple that holds it includes a contact above its centre
  int unstable = 0;
  std::string first_problems;  // the first few offences, one a line

  bool ok() const {
    return overlapping_pairs == 0 && through_die_wall == 0 && below_lower_punch == 0 &&
           above_upper_punch == 0 && unstable == 0;
  }
};

// Checks the bed of `frame` under gravity -z. Spheres are deposited one after the other in
// the order of the frame (solver::deposit_ballistic, written unchanged as frame 0): a
// sphere's supports are the touching spheres before it and the die wall (the ones after
// it came later and only load it).
Verdict check_bed(const gcm::Frame& frame) {
  const Eigen::Matrix3Xd& x = frame.packing.positions;
  const Eigen::VectorXd& r = frame.packing.radii;
  const gcm::Die& die = frame.die;
  const int n = frame.packing.size();
  Verdict verdict;
  int reported = 0;
  auto problem = [&](const std::string& text) {
    if (reported++ < 8) verdict.first_problems += text + "\n";
  };
  const CellGrid grid(x, 2.0 * r.maxCoeff() * (1.0 + 2.0 * kTolerance));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d c = x.col(i);
    const double ri = r[i];
    const double tol = kTolerance * ri;
    const double rho = std::hypot(c.x(), c.y());
    // Walls: how far the sphere reaches beyond each.
    const double wall = rho + ri - die.radius;
    const double lower = die.z_lower - (c.z() - ri);
    const double upper = c.z() + ri - die.z_upper;
    verdict.max_overlap = std::max({verdict.max_overlap, wall / ri, lower / ri, upper / ri});
    if (wall > tol) {
      ++verdict.through_die_wall;
      problem("sphere " + std::to_string(i) + " through the die wall");
    }
    if (lower > tol) {
      ++verdict.below_lower_punch;
      problem("sphere " + std::to_string(i) + " below the lower punch");
    }
    if (upper > tol) {
      ++verdict.above_upper_punch;
      problem("sphere " + std::to_string(i) + " above the upper punch");
    }
    const bool on_wall = std::abs(wall) <= tol;
    verdict.touching_die_wall += on_wall ? 1 : 0;
    verdict.touching_upper_punch += std::abs(upper) <= tol ? 1 : 0;

    std::vector<Support> supports;
    grid.for_each_near(c, [&](int j) {
      if (j == i) return;
      const Eigen::Vector3d to_j = x.col(j) - c;
      const double d = to_j.norm();
      const double gap = d - (ri + r[j]);
      const double pair_tol = kTolerance * std::min(ri, r[j]);
      if (j > i && gap < -pair_tol) {
        ++verdict.overlapping_pairs;
        verdict.max_overlap = std::max(verdict.max_overlap, -gap / std::min(ri, r[j]));
        problem("spheres " + std::to_string(i) + " and " + std::to_string(j) + " overlap by " +
                std::to_string(-gap / ri) + " R");
      }
      if (std::abs(gap) <= pair_tol) {
        supports.push_back({.point = (c + ri / d * to_j).head<2>(), .normal_z = -to_j.z() / d});
      }
    });
    if (std::abs(lower) <= tol) {
      ++verdict.on_lower_punch;  // a flat punch carries a sphere alone
      continue;
    }
    if (on_wall && rho > 0.0) {
      supports.push_back({.point = die.radius / rho * c.head<2>(), .normal_z = 0.0, .wall = true});
    }
    bool stable = false, without_wall = false, from_below = false;
    const int m = static_cast<int>(supports.size());
    for (int a = 0; a < m; ++a) {
      for (int b = a + 1; b < m; ++b) {
        for (int k = b + 1; k < m; ++k) {
          const Support& sa = supports[a];
          const Support& sb = supports[b];
          const Support& sk = supports[k];
          if (!holds(c.head<2>(), sa, sb, sk, tol)) continue;
          stable = true;
          without_wall = without_wall || !(sa.wall || sb.wall || sk.wall);
          from_below =
              from_below || (sa.normal_z >= 0.0 && sb.normal_z >= 0.0 && sk.normal_z >= 0.0);
        }
      }
    }
    if (!stable) {
      ++verdict.unstable;
      problem("sphere " + std::to_string(i) + " unstable: " + std::to_string(m) +
              " supports (touching spheres and the die wall), none three of which hold it");
      continue;
    }
    verdict.held_by_wall += without_wall ? 0 : 1;
    verdict.held_from_above += from_below ? 0 : 1;
  }
  return verdict;
}

// ---------------------------------------------------------------------------------
// The checker can fail: hand-made beds with a known verdict.

gcm::Frame hand_bed(const std::vector<Eigen::Vector3d>& centres, double die_radius) {
  gcm::Frame frame;
  frame.die = gcm::Die{.radius = die_radius, .z_lower = 0.0, .z_upper = 20.0 * kRadius};
  frame.packing.positions.resize(3, static_cast<Eigen::Index>(centres.size()));
  for (std::size_t k = 0; k < centres.size(); ++k) {
    frame.packing.positions.col(static_cast<Eigen::Index>(k)) = centres[k];
  }
  frame.packing.radii =
      Eigen::VectorXd::Constant(static_cast<Eigen::Index>(centres.size()), kRadius);
  frame.packing.material.assign(centres.size(), 0);
  return frame;
}

// Three spheres on the punch at distance a R from the axis, 120 degrees apart, and a
// fourth at `top`.
gcm::Frame nest(double a, const Eigen::Vector3d& top) {
  std::vector<Eigen::Vector3d> centres;
  for (int k = 0; k < 3; ++k) {
    const double angle = 2.0 * 3.14159265358979323846 * k / 3.0;
    centres.emplace_back(a * kRadius * std::cos(angle), a * kRadius * std::sin(angle), kRadius);
  }
  centres.push_back(top);
  return hand_bed(centres, 10.0 * kRadius);
}

TEST(BedCheck, AcceptsANestOfThreeAndRejectsEachDefect) {
  const double a = 1.3;  // the three on the punch do not touch each other
  const double nest_z = kRadius * (1.0 + std::sqrt(4.0 - a * a));
  EXPECT_TRUE(check_bed(nest(a, {0.0, 0.0, nest_z})).ok());
  // Raised by 1e-6 R: touches none of the three, floats.
  Verdict v = check_bed(nest(a, {0.0, 0.0, nest_z + 1e-6 * kRadius}));
  EXPECT_EQ(v.unstable, 1) << v.first_problems;
  // Pressed 1e-8 R into its supports: three overlaps (1e-9 R is the tolerance).
  v = check_bed(nest(a, {0.0, 0.0, nest_z - 1e-8 * kRadius}));
  EXPECT_EQ(v.overlapping_pairs, 3);
  // On top of one sphere: one support, not stable.
  v = check_bed(nest(a, {a * kRadius, 0.0, 3.0 * kRadius}));
  EXPECT_EQ(v.unstable, 1);
  // Through the die wall, below the lower punch, above the upper punch.
  v = check_bed(hand_bed({{9.5 * kRadius, 0.0, kRadius}}, 10.0 * kRadius));
  EXPECT_EQ(v.through_die_wall, 1);
  v = check_bed(hand_bed({{0.0, 0.0, 0.999 * kRadius}}, 10.0 * kRadius));
  EXPECT_EQ(v.below_lower_punch, 1);
  v = check_bed(hand_bed({{0.0, 0.0, 19.5 * kRadius}}, 10.0 * kRadius));
  EXPECT_EQ(v.above_upper_punch, 1);
}

// A sphere in the groove of two touching spheres A, B on the punch, (0, -R, (1 + sqrt 2) R),
// and a third contact C on its downhill side at elevation phi above its centre: C pushes it
// down and back, and A and B carry the rest while C's downward push is small (phi = 30
// degrees: lift 2 x 0.317 x 0.707 - 0.366 x 0.5 > 0); at phi = 70 degrees the balance of
// the horizontal forces needs so much of C that the sum points down: not held. Three
// supports below at 120 degrees hold a sphere over their centroid, not off it.
TEST(BedCheck, ContactsAboveTheCentreHoldOnlyWhileTheSupportsBelowCarry) {
  const Eigen::Vector3d s(0.0, -kRadius, (1.0 + std::sqrt(2.0)) * kRadius);
  const Eigen::Vector3d a(-kRadius, 0.0, kRadius), b(kRadius, 0.0, kRadius);
  auto support = [&](const Eigen::Vector3d& other) {
    const Eigen::Vector3d n = (s - other).normalized();
    return Support{.point = (s - kRadius * n).head<2>(), .normal_z = n.z()};
  };
  const double tol = kTolerance * kRadius;
  for (const auto& [phi_degrees, held] : {std::pair{30.0, true}, std::pair{70.0, false}}) {
    const double phi = phi_degrees * 3.14159265358979323846 / 180.0;
    const Eigen::Vector3d c =
        s + 2.0 * kRadius * Eigen::Vector3d(0.0, -std::cos(phi), std::sin(phi));
    EXPECT_EQ(holds(s.head<2>(), support(a), support(b), support(c), tol), held) << phi_degrees;
  }
  std::array<Support, 3> below;
  for (int k = 0; k < 3; ++k) {
    const double angle = 2.0 * 3.14159265358979323846 * k / 3.0;
    below[k] = Support{.point = kRadius * Eigen::Vector2d(std::cos(angle), std::sin(angle)),
                       .normal_z = 0.6};
  }
  EXPECT_TRUE(holds(Eigen::Vector2d::Zero(), below[0], below[1], below[2], tol));
  EXPECT_TRUE(holds(Eigen::Vector2d(0.49 * kRadius, 0.0), below[0], below[1], below[2], tol));
  EXPECT_FALSE(holds(Eigen::Vector2d(-0.51 * kRadius, 0.0), below[0], below[1], below[2], tol));
}

// Two touching spheres on the punch against the die wall, the third on both and on the
// wall (docs/physics.md §5: the wall is a support surface like a sphere): stable with the wall,
// unstable when the die is wider (the same position, two supports only).
TEST(BedCheck, TheDieWallIsASupport) {
  const double die_radius = 10.0 * kRadius;
  const double w = die_radius - kRadius;  // centres touching the wall are w from the axis
  const double sin_a = kRadius / w;       // the two on the punch touch each other
  const double cos_a = std::sqrt(1.0 - sin_a * sin_a);
  const double z =
      kRadius + std::sqrt(3.0 * kRadius * kRadius - w * w * (1.0 - cos_a) * (1.0 - cos_a));
  const std::vector<Eigen::Vector3d> centres{
      {w * cos_a, w * sin_a, kRadius}, {w * cos_a, -w * sin_a, kRadius}, {w, 0.0, z}};
  const Verdict on_wall = check_bed(hand_bed(centres, die_radius));
  EXPECT_TRUE(on_wall.ok()) << on_wall.first_problems;
  EXPECT_EQ(on_wall.held_by_wall, 1);
  EXPECT_EQ(on_wall.touching_die_wall, 3);
  const Verdict wider = check_bed(hand_bed(centres, die_radius + 0.01 * kRadius));
  EXPECT_EQ(wider.unstable, 1);
}

// ---------------------------------------------------------------------------------
// The bed gcm-simulate writes.

TEST(DepositedBedFile, FrameZeroHasNoOverlapAndEverySphereIsStable) {
  const fs::path dir = fs::path(GCM_BINARY_DIR) / "integration" / "bed-file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // gcm-simulate needs at least one load step: a small one (the bed's relative density is
  // about 0.53; Hertz, below jamming: about a second). Only frame 0 is checked.
  std::ofstream(dir / "config.json") << R"({
  "particles": {"count": )" << kCount << R"(, "radius": )"
                                     << kRadius << R"(,
                "materials": [{"young_modulus": 7.0e9, "poisson_ratio": 0.35}]},
  "die": {"diameter": )" << kDieDiameter
                                     << R"(},
  "bed": {"method": "ballistic", "seed": 3},
  "law": {"type": "hertz"},
  "compaction": {"steps": 1, "final_relative_density": 0.56}
})";
  const std::string command = std::string(GCM_SIMULATE) + " --quiet --threads 1 --config " +
                              (dir / "config.json").string() + " --out " + (dir / "run").string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const gcm::io::RunManifest run = gcm::io::read_run(dir / "run");
  ASSERT_FALSE(run.frames.empty());
  ASSERT_EQ(run.frames.front().step, 0);
  const gcm::Frame frame = gcm::io::read_frame(dir / "run" / run.frames.front().file);

  ASSERT_EQ(frame.step, 0);
  ASSERT_EQ(frame.packing.size(), kCount);
  EXPECT_EQ(frame.packing.radii.minCoeff(), kRadius);
  EXPECT_EQ(frame.packing.radii.maxCoeff(), kRadius);
  EXPECT_EQ(frame.die.radius, 0.5 * kDieDiameter);
  EXPECT_EQ(frame.die.z_lower, 0.0);  // the bed is deposited on the lower punch at z = 0

  const Verdict verdict = check_bed(frame);
  EXPECT_TRUE(verdict.ok()) << verdict.first_problems;
  EXPECT_EQ(verdict.overlapping_pairs, 0);
  EXPECT_LE(verdict.max_overlap, kTolerance);
  EXPECT_EQ(verdict.through_die_wall, 0);
  EXPECT_EQ(verdict.below_lower_punch, 0);
  EXPECT_EQ(verdict.above_upper_punch, 0);
  EXPECT_EQ(verdict.unstable, 0);
  // The boundaries are reached, so they were checked for real: a first layer on the
  // punch (a dense layer would hold about (D/2R)^2 = 100), spheres against the wall, some
  // of them held by it, and the upper punch closing on the highest sphere.
  EXPECT_GT(verdict.on_lower_punch, 30);
  EXPECT_GT(verdict.touching_die_wall, 100);
  EXPECT_GT(verdict.held_by_wall, 0);
  EXPECT_GE(verdict.touching_upper_punch, 1);
  std::printf(
      "bed of %d: %d on the lower punch, %d touching the die wall (%d held by it), %d held "
      "with a contact above the centre, %d touching the upper punch; largest overlap %.2e R\n",
      kCount, verdict.on_lower_punch, verdict.touching_die_wall, verdict.held_by_wall,
      verdict.held_from_above, verdict.touching_upper_punch, verdict.max_overlap);
}

}  // namespace
