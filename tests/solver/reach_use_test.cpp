// The report docs/physics.md §3.4 asks for ("which pairs": a pair that becomes active at the
// cut-off must be reported): active contacts whose gap lies beyond the law's reach.
#include <gtest/gtest.h>

#include <stdexcept>

#include "fixtures.hpp"
#include "gcm/solver/compaction.hpp"

namespace gcm::solver {
namespace {

using test::kRadius;

// Three spheres on the x axis, far from every wall: pair (0,1) with gap -0.1 R, pair
// (0,2) with gap -0.3 R; the reach is 0.2 R, and a skin of 0.5 R keeps both candidates.
class ReachUseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Eigen::Matrix3Xd x(3, 3);
    x.col(0) << 0, 0, 10 * kRadius;
    x.col(1) << 2.1 * kRadius, 0, 10 * kRadius;
    x.col(2) << -2.3 * kRadius, 0, 10 * kRadius;
    const Packing packing = test::packing_of(x, 0.35);
    network.rebuild(packing.positions,
                    Die{.radius = 20 * kRadius, .z_lower = 0.0, .z_upper = 20 * kRadius});
    ASSERT_EQ(network.size(), 2);
    near = network.second[0] == 1 ? 0 : 1;
  }
  // gNL of the near and the far pair.
  std::vector<double> nonlocal(double near_value, double far_value) const {
    std::vector<double> g(2);
    g[near] = near_value;
    g[1 - near] = far_value;
    return g;
  }
  static constexpr double kReach = 0.2 * kRadius;
  ContactNetwork network{test::packing_of(Eigen::Matrix3Xd::Zero(3, 3), 0.35), kReach,
                         0.5 * kRadius};
  int near = 0;
};

TEST_F(ReachUseTest, CountsOnlyActiveContactsBeyondTheReach) {
  // Both closed by gNL; the far one lies beyond the reach: in the list only through the skin.
  ReachUse use = reach_use(network, nonlocal(0.15 * kRadius, 0.35 * kRadius), kReach);
  EXPECT_EQ(use.beyond_reach, 1);
  EXPECT_NEAR(use.deepest_gap, 0.3 * kRadius, 1e-12 * kRadius);
  // The far pair open (g + gNL < 0): nothing beyond the reach, the near pair the deepest.
  use = reach_use(network, nonlocal(0.15 * kRadius, 0.25 * kRadius), kReach);
  EXPECT_EQ(use.beyond_reach, 0);
  EXPECT_NEAR(use.deepest_gap, 0.1 * kRadius, 1e-12 * kRadius);
  // g + gNL = 0 exactly is not active.
  use = reach_use(network, nonlocal(0.0, 0.0), kReach);
  EXPECT_EQ(use.beyond_reach, 0);
  EXPECT_EQ(use.deepest_gap, 0.0);
}

TEST_F(ReachUseTest, RejectsAMismatchedGnl) {
  EXPECT_THROW(reach_use(network, std::vector<double>(3, 0.0), kReach), std::invalid_argument);
}

}  // namespace
}  // namespace gcm::solver
