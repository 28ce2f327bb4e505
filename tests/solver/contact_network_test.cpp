// The kinematics of the candidate contacts against their definition, bit for bit:
// ContactNetwork::update takes pair contacts two at a time (SSE2), and that path must
// give exactly what the scalar formula gives (DESIGN.md: determinism).
#include "gcm/solver/contact_network.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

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

}  // namespace
}  // namespace gcm::solver
