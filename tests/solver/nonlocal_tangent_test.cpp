// The coupled Hessian of the nonlocal law (dgNL/dx included) against central finite
// differences of the net forces with gNL solved at every perturbed position.
#include "gcm/solver/nonlocal_tangent.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "fixtures.hpp"
#include "gcm/solver/equilibrium.hpp"

namespace gcm::solver {
namespace {

using test::kRadius;

// -dF/dx v by central differences, gNL re-solved (to the law's 1e-12) on both sides.
// Step 1e-6 R against overlaps of 1e-2 R: truncation ~ (h / delta)^2 ~ 1e-8, round-off
// of the forces ~ 1e-16 / 1e-8 ~ 1e-8, relative to the product.
Eigen::VectorXd differenced_product(EquilibriumState& state, const ContactLaw& law,
                                    const Eigen::VectorXd& v) {
  const double h = 1e-6 * kRadius;
  const Eigen::Matrix3Xd x0 = state.positions;
  Eigen::VectorXd sides[2];
  for (int side = 0; side < 2; ++side) {
    Eigen::Matrix3Xd x = x0;
    Eigen::Map<Eigen::VectorXd>(x.data(), x.size()) += (side == 0 ? h : -h) * v;
    state.network.update(x, state.die);
    std::vector<double> nonlocal = state.nonlocal;
    EXPECT_TRUE(law.solve_nonlocal(state.network, nonlocal).converged);
    Mechanics mechanics;
    evaluate_mechanics(state.network, nonlocal, Stiffness::none, mechanics);
    sides[side] = Eigen::Map<const Eigen::VectorXd>(mechanics.net_force.data(), x.size());
  }
  state.network.update(x0, state.die);
  return -(sides[0] - sides[1]) / (2 * h);
}

Eigen::VectorXd random_direction(Eigen::Index size, unsigned seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(size);
  for (double& entry : v) entry = normal(random);
  return v / v.norm();
}

// Four spheres in a column between the punches, every contact overlapping by 2 % of R
// (1 % at the punches): all contact angles are 180 degrees, where the compliance does
// not change with the angle to first order, so the coupled product is the exact
// Jacobian and must match the differences.
TEST(NonlocalTangent, ColumnMatchesFiniteDifferencesExactly) {
  const auto law = make_contact_law("nonlocal");
  Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Zero(3, 4);
  for (int k = 0; k < 4; ++k) x(2, k) = kRadius * (0.99 + 1.98 * k);
  const Packing packing = test::packing_of(x, 0.35);
  const Die die{.radius = 10 * kRadius, .z_lower = 0.0, .z_upper = x(2, 3) + 0.99 * kRadius};
  EquilibriumState state(packing, die, *law, EquilibriumOptions{});
  ASSERT_TRUE(evaluate_state(state, *law).converged);
  NonlocalTangent tangent;
  tangent.options.tolerance = 1e-12;  // the inner solve far below the differences' 1e-8
  tangent.options.angles_everywhere = true;
  ASSERT_TRUE(tangent.build(state.network, state.mechanics, *law));
  for (unsigned seed : {1u, 2u, 3u}) {
    const Eigen::VectorXd v = random_direction(x.size(), seed);
    Eigen::VectorXd coupled, frozen;
    ASSERT_TRUE(tangent.apply(state.network, state.mechanics, v, coupled).ok);
    apply_hessian(state.network, state.mechanics, v, frozen);
    const Eigen::VectorXd differenced = differenced_product(state, *law, v);
    // The coupling is a visible part of the product, or the test shows nothing.
    EXPECT_GT((frozen - differenced).norm(), 1e-2 * differenced.norm()) << seed;
    EXPECT_LT((coupled - differenced).norm(), 1e-6 * differenced.norm()) << seed;
  }
}

// A jittered lattice of two layers squeezed to overlaps of about 1.5 % of R at general
// angles. Without the angle term the product leaves out only the change of the
// compliance with the angles, so it must be far closer to the differences than the
// frozen one (measured 30x), and symmetric like a Hessian; with it, it is the Jacobian.
TEST(NonlocalTangent, OverlappingLatticeIsCloserThanFrozenAndSymmetric) {
  for (double nu : {0.35, 0.45}) {
    const auto law = make_contact_law("nonlocal");
    const Packing packing = test::loose_lattice(2, 3.2 * kRadius, 1.97, 0.01, nu, 7);
    Die die = test::die_around(packing, 3.0 * kRadius);
    die.z_lower += 0.01 * kRadius;
    die.z_upper -= 0.01 * kRadius;
    EquilibriumState state(packing, die, *law, EquilibriumOptions{});
    ASSERT_TRUE(evaluate_state(state, *law).converged) << nu;
    // Without the angles: symmetric, approximate.
    NonlocalTangent tangent;
    tangent.options.tolerance = 1e-12;
    tangent.options.with_angles = false;
    ASSERT_TRUE(tangent.build(state.network, state.mechanics, *law)) << nu;
    const Eigen::Index size = state.positions.size();
    for (unsigned seed : {1u, 2u}) {
      const Eigen::VectorXd v = random_direction(size, seed);
      const Eigen::VectorXd w = random_direction(size, seed + 10);
      Eigen::VectorXd coupled, frozen, coupled_w;
      ASSERT_TRUE(tangent.apply(state.network, state.mechanics, v, coupled).ok);
      ASSERT_TRUE(tangent.apply(state.network, state.mechanics, w, coupled_w).ok);
      apply_hessian(state.network, state.mechanics, v, frozen);
      const Eigen::VectorXd differenced = differenced_product(state, *law, v);
      const double frozen_error = (frozen - differenced).norm() / differenced.norm();
      const double coupled_error = (coupled - differenced).norm() / differenced.norm();
      NonlocalTangent exact = tangent;
      exact.options.with_angles = true;
      exact.options.angles_everywhere = true;
      Eigen::VectorXd full;
      ASSERT_TRUE(exact.apply(state.network, state.mechanics, v, full).ok);
      const double full_error = (full - differenced).norm() / differenced.norm();
      std::printf("nu %.2f seed %u: frozen %.3e coupled %.3e with angles %.3e\n", nu, seed,
                  frozen_error, coupled_error, full_error);
      EXPECT_LT(coupled_error, 0.1 * frozen_error) << nu << " " << seed;
      // With the angles the product is the Jacobian, to the differences' accuracy.
      EXPECT_LT(full_error, 1e-6) << nu << " " << seed;
      // Symmetry to the inner solve's tolerance (1e-12).
      EXPECT_NEAR(w.dot(coupled), v.dot(coupled_w), 1e-8 * coupled.norm()) << nu << " " << seed;
    }
  }
}

// A local law has no coupling: build says so, and the frozen product is exact.
TEST(NonlocalTangent, HertzHasNoCoupling) {
  const auto law = make_contact_law("hertz");
  const Packing packing = test::loose_lattice(2, 3.2 * kRadius, 1.97, 0.01, 0.35, 7);
  EquilibriumState state(packing, test::die_around(packing, 3.0 * kRadius), *law,
                         EquilibriumOptions{});
  evaluate_state(state, *law);
  NonlocalTangent tangent;
  EXPECT_FALSE(tangent.build(state.network, state.mechanics, *law));
}

}  // namespace
}  // namespace gcm::solver
