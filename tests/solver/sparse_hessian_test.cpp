// The sparse Hessian and its Cholesky factor (solver/src/sparse_hessian.hpp) against the
// assembled stiffness of mechanics.hpp, solved densely.
#include "sparse_hessian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "equilibrium_detail.hpp"
#include "fixtures.hpp"
#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/equilibrium.hpp"

namespace gcm::solver {
namespace {

using test::kRadius;

// A squeezed jittered lattice (spacing 1.96 R: every neighbour overlaps), in equilibrium
// of nothing: its stiffness has pair, punch and wall blocks, loaded and open candidates.
struct Squeezed {
  Packing packing = test::loose_lattice(3, 4.2 * kRadius, 1.96, 0.03, 0.35, 11);
  Die die = test::die_around(packing, 4.2 * kRadius);
};

// (H + shift D)^-1 b from the factor equals the dense solve of -K + shift D, K the
// assembled stiffness: 1e-9 relative (the shifted matrix's condition number is below
// 1e5 here, so both solves are good to about 1e-11).
TEST(SparseHessian, SolvesTheShiftedAssembledStiffness) {
  Squeezed bed;
  const auto law = make_contact_law("hertz");
  EquilibriumState state(bed.packing, bed.die, *law, EquilibriumOptions{});
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::convex, state.mechanics);
  ASSERT_GT(state.mechanics.active_contacts, state.network.particle_count());
  Eigen::VectorXd scale;
  detail::local_stiffness(state.mechanics, scale);
  const double shift = 1e-2;
  detail::SparseHessian hessian;
  ASSERT_TRUE(hessian.factorize(state.network, state.mechanics, scale, shift));
  const Eigen::MatrixXd dense = -Eigen::MatrixXd(stiffness_matrix(state.network, state.mechanics)) +
                                Eigen::MatrixXd(shift * scale.asDiagonal());
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(dense.rows(), -1.0, 2.0);
  const Eigen::VectorXd expected = dense.ldlt().solve(b);
  const Eigen::VectorXd x = hessian.solve(b);
  EXPECT_LE((x - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LE((dense * x - b).norm(), 1e-9 * b.norm());
}

// The symbolic analysis follows the candidate list: kept while positions move within
// the skin (only the values change), redone after a rebuild.
TEST(SparseHessian, AnalysesOnlyANewCandidateList) {
  Squeezed bed;
  const auto law = make_contact_law("hertz");
  EquilibriumState state(bed.packing, bed.die, *law, EquilibriumOptions{});
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::convex, state.mechanics);
  Eigen::VectorXd scale;
  detail::local_stiffness(state.mechanics, scale);
  detail::SparseHessian hessian;
  ASSERT_TRUE(hessian.factorize(state.network, state.mechanics, scale, 1e-2));
  state.positions.array() += 1e-3 * kRadius;  // far inside half the skin (0.15 R)
  ASSERT_FALSE(state.network.needs_rebuild(state.positions, state.die));
  state.network.update(state.positions, state.die);
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::convex, state.mechanics);
  ASSERT_TRUE(hessian.factorize(state.network, state.mechanics, scale, 1e-2));
  EXPECT_EQ(hessian.analyses(), 1);
  const std::vector<int> before = state.network.second;
  state.positions.row(2) *= 0.9;  // squeezed further: new candidates
  state.network.rebuild(state.positions, state.die);
  ASSERT_NE(state.network.second, before);
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::convex, state.mechanics);
  detail::local_stiffness(state.mechanics, scale);
  ASSERT_TRUE(hessian.factorize(state.network, state.mechanics, scale, 1e-2));
  EXPECT_EQ(hessian.analyses(), 2);
}

// A compressed column of three spheres on the die axis, clear of the wall: the middle
// sphere's exact transverse stiffness is -2 P / r (a chain buckles), so the exact
// Hessian is indefinite and its factorisation must say so; the convex one is positive
// definite once shifted.
TEST(SparseHessian, ReportsAnIndefiniteHessian) {
  const double overlap = 1e-3 * kRadius;
  Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Zero(3, 3);
  for (int k = 0; k < 3; ++k) x(2, k) = kRadius + k * (2 * kRadius - overlap);
  const Packing packing = test::packing_of(x, 0.35);
  const Die die{.radius = 5 * kRadius, .z_lower = overlap, .z_upper = x(2, 2) + kRadius - overlap};
  const auto law = make_contact_law("hertz");
  EquilibriumState state(packing, die, *law, EquilibriumOptions{});
  Mechanics exact, convex;
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::exact, exact);
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::convex, convex);
  ASSERT_EQ(exact.active_contacts, 4);
  Eigen::VectorXd scale;
  detail::local_stiffness(convex, scale);
  detail::SparseHessian hessian;
  EXPECT_FALSE(hessian.factorize(state.network, exact, scale, 1e-9));
  EXPECT_TRUE(hessian.factorize(state.network, convex, scale, 1e-9));
}

}  // namespace
}  // namespace gcm::solver
