// Contact laws: docs/physics.md §7 V4 (one sphere between the punches), V6 (a sphere in a
// cube of rigid planes), and contract tests over every registered law: stiffness by
// central finite differences (V8), action = reaction, zero force without overlap.
#include "gcm/solver/contact_law.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fixtures.hpp"
#include "gcm/core/error.hpp"
#include "gcm/solver/equilibrium.hpp"
#include "gcm/solver/hertz.hpp"
#include "gcm/solver/mechanics.hpp"
#include "gcm/solver/nonlocal_options.hpp"

namespace gcm::solver {
namespace {

using test::kRadius;
using test::kYoungModulus;

// One sphere at the origin between punches that each overlap it by x.
EquilibriumState sphere_between_punches(const ContactLaw& law, double x, const Packing& packing) {
  const Die die{.radius = 10 * kRadius, .z_lower = -(kRadius - x), .z_upper = kRadius - x};
  return EquilibriumState(packing, die, law, EquilibriumOptions{});
}

double punch_force(const ContactLaw& law, double nu, double x_over_r, bool* converged = nullptr) {
  const Packing packing = test::packing_of(Eigen::Matrix3Xd::Zero(3, 1), nu);
  EquilibriumState state = sphere_between_punches(law, x_over_r * kRadius, packing);
  const NonlocalSummary summary = evaluate_state(state, law);
  if (converged != nullptr) *converged = summary.converged;
  EXPECT_NEAR(state.mechanics.lower_punch_force, state.mechanics.upper_punch_force,
              1e-12 * state.mechanics.lower_punch_force);
  return state.mechanics.lower_punch_force;
}

struct V4Row {
  const char* law;
  double nu;
  double expected[6];  // P / (E R^2) at x/R = 0.01, 0.05, 0.1, 0.2, 0.3, 0.4
};

class SphereBetweenPunches : public ::testing::TestWithParam<V4Row> {};

TEST_P(SphereBetweenPunches, ForceMatchesExactFixedPointV4) {
  const V4Row row = GetParam();
  const auto law = make_contact_law(row.law);
  const double ratios[] = {0.01, 0.05, 0.1, 0.2, 0.3, 0.4};
  for (int k = 0; k < 6; ++k) {
    const double p = punch_force(*law, row.nu, ratios[k]) / (kYoungModulus * kRadius * kRadius);
    // The table has 7 significant digits; the fixed point is solved to 1e-12.
    EXPECT_NEAR(p, row.expected[k], 5e-7 * row.expected[k]) << row.law << " x/R " << ratios[k];
  }
}

INSTANTIATE_TEST_SUITE_P(
    PhysicsV4, SphereBetweenPunches,
    ::testing::Values(
        V4Row{"hertz",
              0.35,
              {1.519468e-3, 1.698817e-2, 4.804980e-2, 1.359054e-1, 2.496741e-1, 3.843984e-1}},
        V4Row{"nonlocal",
              0.35,
              {1.611096e-3, 1.950229e-2, 5.891488e-2, 1.850931e-1, 3.732443e-1, 6.289285e-1}},
        V4Row{"nonlocal",
              0.45,
              {1.781297e-3, 2.172003e-2, 6.605943e-2, 2.101411e-1, 4.293962e-1, 7.347658e-1}}));

// The exact inverse 2x = 2[(P/n_H)^(2/3) - c P], c = (1+nu)(3-2nu)/(4 pi E R), holds at
// every load below the limit; beyond x/R = 1.0510 (nu 0.35) and 0.9027 (0.45) there is
// no solution and the law must say so.
TEST(NonlocalLaw, ExactInverseAndNonExistenceV4) {
  const auto law = make_contact_law("nonlocal");
  for (const auto& [nu, limit] : {std::pair{0.35, 1.0510}, std::pair{0.45, 0.9027}}) {
    const double n = hertz_wall_coefficient(test::material(nu), kRadius);
    const double c = (1 + nu) * (3 - 2 * nu) / (4 * std::numbers::pi * kYoungModulus * kRadius);
    for (double ratio : {0.02, 0.25, 0.6, 0.97 * limit}) {
      bool converged = false;
      const double p = punch_force(*law, nu, ratio, &converged);
      ASSERT_TRUE(converged) << nu << " " << ratio;
      EXPECT_NEAR(std::pow(p / n, 2.0 / 3.0) - c * p, ratio * kRadius, 1e-9 * kRadius)
          << nu << " " << ratio;
    }
    bool converged = true;
    punch_force(*law, nu, 1.01 * limit, &converged);
    EXPECT_FALSE(converged) << "nu " << nu << ": a solution reported beyond the limit";
  }
}

// V6: a sphere pressed by six rigid planes with equal overlap g, a hand-made network.
double cube_force(const ContactLaw& law, double nu, double g_over_r, bool* converged) {
  const Packing packing = test::packing_of(Eigen::Matrix3Xd::Zero(3, 1), nu);
  ContactNetwork network(packing, 0.0, kRadius);
  const Eigen::Vector3d normals[] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                     Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                     Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  network.first.assign(6, 0);
  network.second.assign(6, kLowerPunch);  // any wall id: a rigid flat plane
  network.set_topology();
  network.normal.assign(std::begin(normals), std::end(normals));
  network.distance.assign(6, 0.0);
  network.gap.assign(6, g_over_r * kRadius);
  std::vector<double> nonlocal(6, 0.0);
  const NonlocalSummary summary = law.solve_nonlocal(network, nonlocal);
  *converged = summary.converged;
  if (summary.converged) {
    for (double value : nonlocal) EXPECT_NEAR(value, nonlocal[0], 1e-12 * kRadius);
  }
  return hertz_force(network.coefficient[0], network.gap[0] + nonlocal[0]);
}

TEST(NonlocalLaw, SphereInACubeV6) {
  const double ratios[] = {0.01, 0.05, 0.1, 0.2};
  const double hertz[] = {0.1661918, 1.858081, 5.255447, 14.86465};
  const double nonlocal[] = {0.1868438, 2.494047, 8.370706, 34.24065};
  const auto hertz_law = make_contact_law("hertz");
  const auto nonlocal_law = make_contact_law("nonlocal");
  for (int k = 0; k < 4; ++k) {
    bool converged = false;
    EXPECT_NEAR(cube_force(*hertz_law, 0.35, ratios[k], &converged), hertz[k], 5e-7 * hertz[k]);
    EXPECT_NEAR(cube_force(*nonlocal_law, 0.35, ratios[k], &converged), nonlocal[k],
                5e-7 * nonlocal[k]);
    EXPECT_TRUE(converged);
  }
  bool converged = true;
  cube_force(*nonlocal_law, 0.45, 0.2, &converged);  // limit 0.1807
  EXPECT_FALSE(converged);
  cube_force(*nonlocal_law, 0.45, 0.17, &converged);
  EXPECT_TRUE(converged);
}

TEST(ContactLawRegistry, UnknownNameIsAnInputError) {
  EXPECT_THROW(make_contact_law("hooke"), InputError);
  EXPECT_EQ(make_contact_law("nonlocal")->name(), "nonlocal");
}

// A few overlapping spheres touching the punches and the die wall, nu 0.35.
struct SmallCluster {
  Packing packing;
  Die die;
};

SmallCluster small_cluster() {
  Eigen::Matrix3Xd x(3, 5);
  const double r = kRadius;
  x.col(0) << 0.0, 0.0, 0.97 * r;
  x.col(1) << 1.93 * r, 0.2 * r, 0.98 * r;
  x.col(2) << 0.9 * r, 1.6 * r, 1.1 * r;
  x.col(3) << 0.95 * r, 0.55 * r, 2.55 * r;
  x.col(4) << 3.0 * r, 0.3 * r, 2.4 * r;  // touches the die wall
  SmallCluster cluster{test::packing_of(x, 0.35), {}};
  cluster.die = Die{.radius = 3.0 * r + 0.3 * r + 0.98 * r, .z_lower = 0.0, .z_upper = 3.5 * r};
  return cluster;
}

// A looser tolerance (the relaxation's inexact evaluations) stops the fixed point
// earlier, within that tolerance of the solution; a tighter one than the law's, or a
// NaN, infinite or negative one, changes nothing.
TEST(NonlocalLaw, LooseToleranceStopsEarlierAndNothingTightensTheLaws) {
  const auto law = make_contact_law("nonlocal");
  const SmallCluster cluster = small_cluster();
  EquilibriumState state(cluster.packing, cluster.die, *law, EquilibriumOptions{});
  ASSERT_TRUE(evaluate_state(state, *law).converged);
  double largest_overlap = 0.0;
  for (int c = 0; c < state.network.size(); ++c) {
    largest_overlap = std::max(largest_overlap, state.network.gap[c] + state.nonlocal[c]);
  }
  ASSERT_GT(largest_overlap, 0.0) << "the cluster's contacts must interact";
  auto solve = [&](double tolerance) {
    std::vector<double> nonlocal(state.network.size(), 0.0);
    const NonlocalSummary summary = law->solve_nonlocal(state.network, nonlocal, tolerance);
    EXPECT_TRUE(summary.converged) << tolerance;
    return std::pair{summary, nonlocal};
  };
  const auto [exact, exact_gap] = solve(0.0);
  const auto [loose, loose_gap] = solve(1e-4);
  EXPECT_LE(exact.change, NonlocalOptions{}.tolerance);
  EXPECT_LE(loose.change, 1e-4);
  EXPECT_LT(loose.iterations, exact.iterations);
  // The last change bounds the error by change q / (1 - q) for a map contracting by q;
  // 10x the tolerance allows q up to 0.9 (Anderson does better on this cluster).
  for (int c = 0; c < state.network.size(); ++c) {
    EXPECT_NEAR(loose_gap[c], exact_gap[c], 10 * 1e-4 * largest_overlap) << "contact " << c;
  }
  for (double ignored : {1e-20, -1.0, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()}) {
    const auto [summary, gap] = solve(ignored);
    EXPECT_EQ(summary.iterations, exact.iterations) << ignored;
    EXPECT_EQ(gap, exact_gap) << ignored;
  }
}

// A squeezed bed of overlapping spheres with walls: contacts at general angles, each
// pair of them at a particle coupled. Large enough (over 4,096 candidates) for the
// parallel loops to run. A skin of 1 R puts the lattice's diagonals (gap -0.79 R, beyond
// the reach) in the candidate list too.
EquilibriumState overlapping_bed(const ContactLaw& law, double nu) {
  const Packing packing = test::loose_lattice(8, 18.0 * kRadius, 1.97, 0.01, nu, 5);
  Die die = test::die_around(packing, 17.9 * kRadius);
  die.z_lower += 0.01 * kRadius;
  die.z_upper -= 0.01 * kRadius;
  EquilibriumOptions options;
  options.neighbour_skin = 1.0;
  return EquilibriumState(packing, die, law, options);
}

// The solution against docs/physics.md §3.1's definition evaluated term by term with the angles
// from arccos: gNL_c = sum over both particle ends p of c and every other contact k of p
// of C_p(theta_ck) P_k. The law's own product (pairs of contacts per particle) and its
// row form A (build_compliance) must both give it. The fixed point stops at a change of
// 1e-12 of the largest overlap (its error is that over 1 - q, q the contraction), and
// the arccos angles differ from the law's chord ones by round-off (1e-15 in s above the
// clamp), so 1e-9 of the largest overlap leaves room for q up to 0.999.
TEST(NonlocalLaw, SolutionSatisfiesTheDefinitionTermByTerm) {
  for (double nu : {0.35, 0.45}) {
    const auto law = make_contact_law("nonlocal");
    EquilibriumState state = overlapping_bed(*law, nu);
    ASSERT_TRUE(evaluate_state(state, *law).converged) << nu;
    const ContactNetwork& network = state.network;
    ASSERT_GT(network.size(), 4096);
    const int count = network.size();
    std::vector<double> force(count);
    double largest_overlap = 0.0;
    int coupled = 0;
    for (int c = 0; c < count; ++c) {
      force[c] = hertz_force(network.coefficient[c], network.gap[c] + state.nonlocal[c]);
      largest_overlap = std::max(largest_overlap, network.gap[c] + state.nonlocal[c]);
    }
    Compliance rows;
    law->build_compliance(network, rows);
    const double min_sine = NonlocalOptions{}.min_half_angle_sine;
    for (int c = 0; c < count; ++c) {
      double expected = 0.0;
      for (int p : {network.first[c], network.second[c]}) {
        if (is_wall(p)) continue;
        for (int k : network.contacts_of(p)) {
          if (k == c) continue;
          const double cosine =
              std::clamp(network.direction(c, p).dot(network.direction(k, p)), -1.0, 1.0);
          const double sine = std::max(std::sin(0.5 * std::acos(cosine)), min_sine);
          expected += nonlocal_compliance(network.material[p], network.radius[p], sine) * force[k];
          coupled += force[k] > 0.0;
        }
      }
      double from_rows = 0.0;
      for (int e = rows.offset[c]; e < rows.offset[c + 1]; ++e) {
        from_rows += rows.value[e] * force[rows.contact[e]];
      }
      EXPECT_NEAR(state.nonlocal[c], expected, 1e-9 * largest_overlap) << nu << " contact " << c;
      EXPECT_NEAR(from_rows, expected, 1e-9 * largest_overlap) << nu << " contact " << c;
    }
    EXPECT_GT(coupled, count) << "the bed must couple its contacts";
  }
}

// The skin only adds candidates beyond the reach, which carry no force: skins of 0.3 R
// (the lattice's diagonals not in the list) and 1 R (in it) give the same gNL on the
// contacts both lists hold, to the fixed point's tolerance (1e-12 of the largest
// overlap, 1e-9 with the margin of the test above).
TEST(NonlocalLaw, SkinDoesNotEnterThePhysics) {
  const auto law = make_contact_law("nonlocal");
  EquilibriumState wide = overlapping_bed(*law, 0.35);
  ASSERT_TRUE(evaluate_state(wide, *law).converged);
  const Packing packing = test::loose_lattice(8, 18.0 * kRadius, 1.97, 0.01, 0.35, 5);
  EquilibriumOptions options;
  options.neighbour_skin = 0.3;
  EquilibriumState narrow(packing, wide.die, *law, options);
  ASSERT_TRUE(evaluate_state(narrow, *law).converged);
  ASSERT_LT(narrow.network.size(), wide.network.size());
  double largest_overlap = 0.0;
  for (int c = 0; c < wide.network.size(); ++c) {
    largest_overlap = std::max(largest_overlap, wide.network.gap[c] + wide.nonlocal[c]);
  }
  int matched = 0;
  for (int c = 0, w = 0; c < narrow.network.size(); ++c) {
    // Both lists are sorted by first particle, then partner.
    auto key = [](const ContactNetwork& n, int k) { return std::pair{n.first[k], n.second[k]}; };
    while (key(wide.network, w) != key(narrow.network, c)) ++w;
    EXPECT_NEAR(narrow.nonlocal[c], wide.nonlocal[w], 1e-9 * largest_overlap) << "contact " << c;
    ++matched;
  }
  EXPECT_EQ(matched, narrow.network.size());
}

// Every (contact, end) sum of the product has one writer: one and two threads give the
// same bits.
TEST(NonlocalLaw, ThreadCountDoesNotChangeTheSolution) {
  const auto law = make_contact_law("nonlocal");
  EquilibriumState state = overlapping_bed(*law, 0.35);
  std::vector<double> solutions[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    solutions[threads - 1].assign(state.network.size(), 0.0);
    EXPECT_TRUE(law->solve_nonlocal(state.network, solutions[threads - 1]).converged);
  }
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(solutions[0], solutions[1]);
}

class LawContract : public ::testing::TestWithParam<ContactLawEntry> {};

// V8: K = dF/dx at frozen gNL equals central differences of the net forces. Step
// 1e-6 R: truncation error ~ h^2 F''' and round-off ~ eps F / h both near 1e-9 of K.
TEST_P(LawContract, StiffnessMatchesFiniteDifferencesV8) {
  const auto law = GetParam().make(LawConfig{.type = std::string(GetParam().name)});
  const SmallCluster cluster = small_cluster();
  EquilibriumState state(cluster.packing, cluster.die, *law, EquilibriumOptions{});
  ASSERT_TRUE(evaluate_state(state, *law).converged);
  int walls = 0;
  for (int c = 0; c < state.network.size(); ++c) {
    if (state.mechanics.force[c] > 0 && is_wall(state.network.second[c])) ++walls;
  }
  ASSERT_GE(walls, 3) << "the cluster must touch both punches and the die wall";
  const Eigen::MatrixXd stiffness =
      Eigen::MatrixXd(stiffness_matrix(state.network, state.mechanics));
  const std::vector<double> frozen = state.nonlocal;
  const double h = 1e-6 * kRadius;
  const Eigen::Matrix3Xd x0 = state.positions;
  const int n = static_cast<int>(x0.size());
  double worst = 0.0;
  const double scale = stiffness.cwiseAbs().maxCoeff();
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd plus, minus;
    for (double sign : {1.0, -1.0}) {
      Eigen::Matrix3Xd x = x0;
      x.data()[k] += sign * h;
      state.network.update(x, state.die);
      Mechanics mechanics;
      evaluate_mechanics(state.network, frozen, Stiffness::none, mechanics);
      (sign > 0 ? plus : minus) = Eigen::Map<const Eigen::VectorXd>(mechanics.net_force.data(), n);
    }
    const Eigen::VectorXd column = (plus - minus) / (2 * h);
    worst = std::max(worst, (column - stiffness.col(k)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst / scale, 1e-6) << "largest stiffness entry " << scale << " N/m";
  EXPECT_LT((stiffness - stiffness.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale);
}

// Action = reaction: forces on particles plus forces on the walls sum to zero.
TEST_P(LawContract, ActionEqualsReaction) {
  const auto law = GetParam().make(LawConfig{.type = std::string(GetParam().name)});
  const SmallCluster cluster = small_cluster();
  EquilibriumState state(cluster.packing, cluster.die, *law, EquilibriumOptions{});
  ASSERT_TRUE(evaluate_state(state, *law).converged);
  Eigen::Vector3d total = state.mechanics.net_force.rowwise().sum();
  double largest = 0.0;
  for (int c = 0; c < state.network.size(); ++c) {
    largest = std::max(largest, state.mechanics.force[c]);
    if (is_wall(state.network.second[c]))
      total -= state.mechanics.force[c] * state.network.normal[c];
  }
  ASSERT_GT(largest, 0.0);
  EXPECT_LT(total.norm(), 1e-13 * largest);
}

// The per-particle stiffness the relaxation uses as masses is the sum of dP/d(delta)
// over the particle's contacts: with the convex model each contact adds P' n n^T to
// the particle's diagonal block of K, whose trace is then -sum P' (to round-off).
TEST_P(LawContract, ParticleStiffnessIsTheTraceOfTheConvexDiagonalBlock) {
  const auto law = GetParam().make(LawConfig{.type = std::string(GetParam().name)});
  const SmallCluster cluster = small_cluster();
  EquilibriumState state(cluster.packing, cluster.die, *law, EquilibriumOptions{});
  ASSERT_TRUE(evaluate_state(state, *law).converged);
  Mechanics convex;
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::convex, convex);
  const Eigen::MatrixXd stiffness = Eigen::MatrixXd(stiffness_matrix(state.network, convex));
  const int particles = state.network.particle_count();
  ASSERT_EQ(convex.particle_stiffness.size(), particles);
  // The die wall's block also carries (P / r)(I_xy - e e^T), trace P / r: added back.
  Eigen::VectorXd wall_term = Eigen::VectorXd::Zero(particles);
  for (int c = 0; c < state.network.size(); ++c) {
    if (state.network.second[c] == kDieWall && convex.force[c] > 0.0) {
      wall_term[state.network.first[c]] += convex.force[c] / state.network.distance[c];
    }
  }
  int loaded = 0;
  for (int p = 0; p < particles; ++p) {
    const double trace = -stiffness.block<3, 3>(3 * p, 3 * p).trace() - wall_term[p];
    EXPECT_NEAR(convex.particle_stiffness[p], trace, 1e-12 * std::abs(trace)) << "particle " << p;
    if (convex.particle_stiffness[p] > 0.0) ++loaded;
  }
  EXPECT_GE(loaded, 4) << "the cluster's particles must carry load";
}

// The matrix-free products the solver uses (apply_hessian for CG, the diagonal blocks
// for its preconditioner, the incidence signs and partners of the force gather) agree
// with the assembled stiffness and with direction()/other(), open candidates included:
// their zero blocks are summed without a branch. Tolerance 1e-12 of the largest term:
// the products differ from the assembled matrix only in summation order.
TEST_P(LawContract, HessianProductMatchesTheAssembledStiffness) {
  const auto law = GetParam().make(LawConfig{.type = std::string(GetParam().name)});
  const SmallCluster cluster = small_cluster();
  EquilibriumState state(cluster.packing, cluster.die, *law, EquilibriumOptions{});
  ASSERT_TRUE(evaluate_state(state, *law).converged);
  const ContactNetwork& network = state.network;
  int open = 0;
  for (int c = 0; c < network.size(); ++c) open += state.mechanics.force[c] == 0.0 ? 1 : 0;
  ASSERT_GE(open, 1) << "the cluster must have open candidates";
  for (int p = 0; p < network.particle_count(); ++p) {
    for (int k = network.incidence_offset[p]; k < network.incidence_offset[p + 1]; ++k) {
      const int c = network.incidence[k];
      EXPECT_EQ(network.incidence_partner[k], network.other(c, p));
      EXPECT_EQ(network.direction(c, p), (-network.incidence_sign[k] * network.normal[c]).eval());
    }
  }
  const int n = 3 * network.particle_count();
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
  for (Stiffness model : {Stiffness::exact, Stiffness::convex, Stiffness::backbone}) {
    Mechanics mechanics;
    evaluate_mechanics(network, state.nonlocal, model, mechanics);
    const Eigen::MatrixXd hessian = -Eigen::MatrixXd(stiffness_matrix(network, mechanics));
    const double scale = hessian.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.0);
    Eigen::VectorXd product;
    apply_hessian(network, mechanics, v, product);
    EXPECT_LT((product - hessian * v).cwiseAbs().maxCoeff(), 1e-12 * scale * v.cwiseAbs().sum());
    const std::vector<Eigen::Matrix3d> diagonal = hessian_diagonal_blocks(network, mechanics);
    for (int p = 0; p < network.particle_count(); ++p) {
      EXPECT_LT((diagonal[p] - hessian.block<3, 3>(3 * p, 3 * p)).cwiseAbs().maxCoeff(),
                1e-12 * scale)
          << "particle " << p;
    }
  }
}

// Spheres apart from each other and from every wall carry no force.
TEST_P(LawContract, NoForceWithoutOverlap) {
  const auto law = GetParam().make(LawConfig{.type = std::string(GetParam().name)});
  Eigen::Matrix3Xd x(3, 3);
  x.col(0) << 0, 0, 2 * kRadius;
  x.col(1) << 2.05 * kRadius, 0, 2 * kRadius;
  x.col(2) << 0, 2.01 * kRadius, 2 * kRadius;
  const Packing packing = test::packing_of(x, 0.45);
  const Die die{.radius = 6 * kRadius, .z_lower = 0.5 * kRadius, .z_upper = 3.5 * kRadius};
  EquilibriumState state(packing, die, *law, EquilibriumOptions{});
  ASSERT_TRUE(evaluate_state(state, *law).converged);
  EXPECT_EQ(state.mechanics.active_contacts, 0);
  EXPECT_EQ(state.mechanics.max_net_force(), 0.0);
}

// The harmonic surrogate the solver relaxes on below jamming (Potential::harmonic):
// P = k delta with k = the Hertz stiffness at 1e-3 R*, energy k delta^2 / 2, and its stiffness
// blocks and forces are the derivatives of its energy (central differences, step
// 1e-6 R: truncation and round-off near 1e-9, as in V8).
TEST(HarmonicSurrogate, ForcesAndStiffnessAreDerivativesOfItsEnergy) {
  const auto law = make_contact_law("hertz");
  const SmallCluster cluster = small_cluster();
  EquilibriumState state(cluster.packing, cluster.die, *law, EquilibriumOptions{});
  Mechanics harmonic;
  evaluate_mechanics(state.network, state.nonlocal, Stiffness::exact, harmonic,
                     Potential::harmonic);
  ASSERT_GE(harmonic.active_contacts, 4);
  double energy = 0.0;
  for (int c = 0; c < state.network.size(); ++c) {
    const double delta = std::max(state.network.gap[c], 0.0);
    const double k = state.network.surrogate_stiffness[c];
    EXPECT_EQ(
        k, 1.5 * state.network.coefficient[c] * std::sqrt(1e-3 * state.network.reduced_radius[c]));
    EXPECT_DOUBLE_EQ(harmonic.force[c], k * delta);
    EXPECT_DOUBLE_EQ(harmonic.slope[c], delta > 0.0 ? k : 0.0);
    energy += 0.5 * k * delta * delta;
  }
  EXPECT_NEAR(harmonic.energy, energy, 1e-14 * energy);

  const Eigen::MatrixXd stiffness = Eigen::MatrixXd(stiffness_matrix(state.network, harmonic));
  const double scale = stiffness.cwiseAbs().maxCoeff();
  const double h = 1e-6 * kRadius;
  const Eigen::Matrix3Xd x0 = state.positions;
  const int n = static_cast<int>(x0.size());
  const Eigen::Map<const Eigen::VectorXd> force(harmonic.net_force.data(), n);
  double worst_stiffness = 0.0, worst_force = 0.0;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd forces[2];
    double energies[2];
    for (int side = 0; side < 2; ++side) {
      Eigen::Matrix3Xd x = x0;
      x.data()[k] += side == 0 ? h : -h;
      state.network.update(x, state.die);
      Mechanics mechanics;
      evaluate_mechanics(state.network, state.nonlocal, Stiffness::none, mechanics,
                         Potential::harmonic);
      forces[side] = Eigen::Map<const Eigen::VectorXd>(mechanics.net_force.data(), n);
      energies[side] = mechanics.energy;
    }
    const Eigen::VectorXd column = (forces[0] - forces[1]) / (2 * h);
    worst_stiffness = std::max(worst_stiffness, (column - stiffness.col(k)).cwiseAbs().maxCoeff());
    worst_force =
        std::max(worst_force, std::abs(-(energies[0] - energies[1]) / (2 * h) - force[k]));
  }
  EXPECT_LT(worst_stiffness / scale, 1e-6);
  EXPECT_LT(worst_force / force.cwiseAbs().maxCoeff(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(EveryLaw, LawContract,
                         ::testing::ValuesIn(contact_laws().begin(), contact_laws().end()),
                         [](const auto& row) { return std::string(row.param.name); });

}  // namespace
}  // namespace gcm::solver
