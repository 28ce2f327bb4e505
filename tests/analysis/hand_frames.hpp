#pragma once
// Small frames built by hand, with every statistic worked out on paper in the tests.
#include "gcm/core/frame.hpp"

namespace gcm::analysis::testing {

/// Eight particles in a die of radius 10 and height 20 (R = 1 except particle 3, R = 1.5;
/// mean radius 1.0625, so the default Gap is 4.25). Boundary distances: particles 0-4 >= 8,
/// 5: 3, 6: 2.5, 7: 5. Contacts, with e = (g + gNL) / (R_i + R_j) (pairs) or / 2 R_i (walls):
///
///   c  pair      e          note
///   0  (0,1)     2e-3
///   1  (0,2)     6e-5       mechanical only for eps_tol < 6e-5
///   2  (0,3)     4e-5       never mechanical at the paper's thresholds
///   3  (0,4)     1e-5       4 stays a rattler
///   4  (1,5)     3e-3       5 is outside the bulk for Gap > 3
///   5  (2,3)     1.25e-4    g < 0, closed by gNL
///   6  (3,6)     6e-5       R_c = 1.25: with 2 x R_3 it would be 5e-5, not mechanical
///   7  (1,die)   1e-2       wall contacts never count in Z
///   8  (6,lower) 1e-3
///   9  (7,upper) 1e-5       a wall contact below eps_tol: load, but not in PW
inline Frame hand_frame() {
  Frame frame;
  frame.step = 3;
  frame.relative_density = 0.6;
  frame.die = Die{.radius = 10.0, .z_lower = 0.0, .z_upper = 20.0};
  frame.law = "nonlocal";
  frame.converged = true;
  Packing& p = frame.packing;
  p.materials = {{.young_modulus = 7e9, .poisson_ratio = 0.35}};
  p.positions.resize(3, 8);
  p.positions.col(0) << 0, 0, 10;
  p.positions.col(1) << 2, 0, 10;
  p.positions.col(2) << 0, 2, 10;
  p.positions.col(3) << 0, 0, 12;
  p.positions.col(4) << 0, 0, 8;
  p.positions.col(5) << 7, 0, 10;
  p.positions.col(6) << 0, 0, 2.5;
  p.positions.col(7) << 0, 5, 10;
  p.radii = Eigen::VectorXd::Ones(8);
  p.radii[3] = 1.5;
  p.material.assign(8, 0);
  ContactSet& c = frame.contacts;
  // push_back(i, j, g, gNL, P, a)
  c.push_back(0, 1, 2e-3 * 2.0, 0.0, 1.0, 0.10);
  c.push_back(0, 2, 6e-5 * 2.0, 0.0, 2.0, 0.20);
  c.push_back(0, 3, 4e-5 * 2.5, 0.0, 0.5, 0.05);
  c.push_back(0, 4, 1e-5 * 2.0, 0.0, 0.25, 0.02);
  c.push_back(1, 5, 3e-3 * 2.0, 0.0, 5.0, 0.50);
  c.push_back(2, 3, -1e-4, 1e-4 + 1.25e-4 * 2.5, 3.0, 0.30);
  c.push_back(3, 6, 6e-5 * 2.5, 0.0, 4.0, 0.40);
  c.push_back(1, kDieWall, 1e-2 * 2.0, 0.0, 7.0, 0.70);
  c.push_back(6, kLowerPunch, 1e-3 * 2.0, 0.0, 6.0, 0.60);
  c.push_back(7, kUpperPunch, 1e-5 * 2.0, 0.0, 0.125, 0.01);
  return frame;
}

}  // namespace gcm::analysis::testing
