// The kinematics of the candidate contacts against their definition, bit for bit:
// ContactNetwork::update takes pair contacts two at a time (SSE2), and that path must
// give exactly what the scalar formula gives (docs/design.md §5: determinism). And the largest
// net force, a reduction over squared norms, against the largest norm.
#include "gcm/solver/contact_network.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "gcm/solver/mechanics.hpp"

namespace gcm::solver {
namespace {

TEST(ContactNetwork, KinematicsAreTheDefinitionBitForBit) {
  const double die_radius = 8.0 * test::kRadius;
  const Packing packing = test::loose_lattice(5, die_radius, 1.95, 0.2, 0.35, 7);
  const Die die = test::die_around(packing, die_radius);
  ContactNetwork network(packing, 0.0, 0.3 * test::kRadius);
  network.rebuild(packing.positions, die);

  int pairs = 0, walls = 0;
  for (int c = 0; c < network.size(); ++c) {
    const int i = network.first[c], j = network.second[c];
    const Eigen::Vector3d xi = packing.positions.col(i);
    const double ri = packing.radii[i];
    Eigen::Vector3d normal;
    double distance = 0.0, gap = 0.0;
    if (j >= 0) {
      ++pairs;
      const Eigen::Vector3d d = xi - packing.positions.col(j);
      distance = d.norm();
      normal = d / distance;
      gap = ri + packing.radii[j] - distance;
    } else {
      ++walls;
      if (j == kLowerPunch) {
        normal = Eigen::Vector3d::UnitZ();
        gap = ri - (xi.z() - die.z_lower);
      } else if (j == kUpperPunch) {
        normal = -Eigen::Vector3d::UnitZ();
        gap = xi.z() + ri - die.z_upper;
      } else {
        distance = std::hypot(xi.x(), xi.y());
        normal = Eigen::Vector3d(-xi.x() / distance, -xi.y() / distance, 0.0);
        gap = distance + ri - die.radius;
      }
    }
    // Exact equality: the same operations in the same order give the same bits.
    ASSERT_EQ(network.normal[c], normal) << "contact " << c;
    ASSERT_EQ(network.distance[c], distance) << "contact " << c;
    ASSERT_EQ(network.gap[c], gap) << "contact " << c;
  }
  // Both paths ran: blocks of two pairs, and blocks with a wall contact.
  EXPECT_GT(pairs, 100);
  EXPECT_GT(walls, 20);
}

// 5,000 particles: above the size where the reduction runs on the threads.
TEST(Mechanics, MaxNetForceIsTheLargestNormAndNaNStaysNaN) {
  Mechanics mechanics;
  mechanics.net_force = Eigen::Matrix3Xd::Random(3, 5000);
  mechanics.net_force.col(3210) = Eigen::Vector3d(3.0, -4.0, 12.0);  // norm 13, the rest <= sqrt 3
  EXPECT_EQ(mechanics.max_net_force(), mechanics.net_force.colwise().norm().maxCoeff());
  EXPECT_EQ(mechanics.max_net_force(), 13.0);
  mechanics.net_force(1, 4999) = std::nan("");
  EXPECT_TRUE(std::isnan(mechanics.max_net_force()));
  mechanics.net_force.resize(3, 0);
  EXPECT_EQ(mechanics.max_net_force(), 0.0);
}

}  // namespace
}  // namespace gcm::solver
