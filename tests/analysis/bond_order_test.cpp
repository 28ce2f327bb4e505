// Bond-orientational order against the values of perfect crystals and of an ideal gas,
// its invariance under rotation, and the crystal-like criterion on perturbed crystals.
#include "gcm/analysis/bond_order.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace gcm::analysis {
namespace {

Packing packing_of(const std::vector<Eigen::Vector3d>& centres) {
  Packing p;
  p.positions.resize(3, static_cast<Eigen::Index>(centres.size()));
  for (std::size_t i = 0; i < centres.size(); ++i) {
    p.positions.col(static_cast<Eigen::Index>(i)) = centres[i];
  }
  p.radii = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(centres.size()), 0.5);
  p.material.assign(centres.size(), 0);
  p.materials = {Material{}};
  return p;
}

// FCC with unit cube cells, nearest-neighbour distance 1/sqrt(2).
std::vector<Eigen::Vector3d> fcc(int cells) {
  std::vector<Eigen::Vector3d> x;
  const Eigen::Vector3d basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int a = 0; a < cells; ++a)
    for (int b = 0; b < cells; ++b)
      for (int c = 0; c < cells; ++c)
        for (const auto& e : basis) x.push_back(Eigen::Vector3d(a, b, c) + e);
  return x;
}

// HCP (ABAB stacking) with unit nearest-neighbour distance.
std::vector<Eigen::Vector3d> hcp(int cells) {
  std::vector<Eigen::Vector3d> x;
  const double h = std::sqrt(3.0) / 2.0, layer = std::sqrt(2.0 / 3.0);
  for (int k = 0; k < cells; ++k)
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i) {
        const double shift = (k % 2) ? 0.5 : 0.0, row = (k % 2) ? h / 3.0 : 0.0;
        x.emplace_back(i + 0.5 * (j % 2) + shift, j * h + row, k * layer);
      }
  return x;
}

// Particles whose whole 12-neighbourhood lies in the crystal: at least margin from the
// bounding box of the centres.
std::vector<char> interior(const std::vector<Eigen::Vector3d>& x, double margin) {
  Eigen::Vector3d low = x[0], high = x[0];
  for (const auto& p : x) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  std::vector<char> in(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    in[i] = ((x[i] - low).minCoeff() >= margin && (high - x[i]).minCoeff() >= margin) ? 1 : 0;
  }
  return in;
}

// Exact values for the first shell of 12 (Steinhardt et al. 1983, table I); 1e-4 is the
// printed precision.
TEST(BondOrder, PerfectCrystalsHaveTheirTabulatedQ6AndQ4) {
  struct Case {
    std::vector<Eigen::Vector3d> x;
    double margin, q6, q4;
  };
  const Case cases[] = {{fcc(6), 1.0, 0.57452, 0.19094}, {hcp(9), 1.5, 0.48476, 0.09722}};
  for (const Case& c : cases) {
    const Packing p = packing_of(c.x);
    const std::vector<char> in = interior(c.x, c.margin);
    const BondOrder six = bond_order(p, {});
    const BondOrder four = bond_order(p, {.degree = 4});
    int counted = 0;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      if (!in[i]) continue;
      ++counted;
      EXPECT_NEAR(six.q[i], c.q6, 1e-4) << i;
      EXPECT_NEAR(four.q[i], c.q4, 1e-4) << i;
      EXPECT_EQ(six.crystal[i], 1) << i;
    }
    EXPECT_GT(counted, 100);
    const StructureStatistics s = structure_statistics(six, in);
    EXPECT_NEAR(s.mean_bond_order, c.q6, 1e-4);
    EXPECT_DOUBLE_EQ(s.crystal_fraction, 1.0);
    EXPECT_EQ(s.bulk_particles, counted);
    EXPECT_EQ(s.boundary_particles, static_cast<int>(c.x.size()) - counted);
  }
}

// q_l is rotationally invariant: a harmonic with a wrong sign, normalisation or phase
// breaks it. 1e-12 is round-off of sums of twelve O(1) terms.
TEST(BondOrder, DoesNotDependOnTheOrientation) {
  const std::vector<Eigen::Vector3d> x = fcc(5);
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
       Eigen::AngleAxisd(1.9, Eigen::Vector3d(-2, 0.5, 1).normalized()))
          .toRotationMatrix();
  std::vector<Eigen::Vector3d> turned;
  for (const auto& p : x) turned.push_back(rotation * p + Eigen::Vector3d(3, -1, 7));
  const std::vector<char> in = interior(x, 1.0);
  const BondOrder a = bond_order(packing_of(x), {});
  const BondOrder b = bond_order(packing_of(turned), {});
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!in[i]) continue;
    EXPECT_NEAR(a.q[i], b.q[i], 1e-12) << i;
    EXPECT_EQ(a.crystal[i], b.crystal[i]) << i;
  }
}

// Directions to the nearest neighbours of a Poisson process are independent and uniform:
// mean q6 = 0.2836 with a spread of 0.054 (Monte Carlo over 2e5 shells of 12), so the mean
// over some 5,900 interior points has a standard error of 7e-4; 0.005 is 7 of them.
TEST(BondOrder, AnIdealGasIsDisordered) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(0.0, 24.0);
  std::vector<Eigen::Vector3d> x(13824);
  for (auto& p : x) p = Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
  const std::vector<char> in = interior(x, 3.0);
  const StructureStatistics s = structure_statistics(bond_order(packing_of(x), {}), in);
  EXPECT_GT(s.bulk_particles, 5000);
  EXPECT_NEAR(s.mean_bond_order, 0.2836, 0.005);
  EXPECT_LT(s.crystal_fraction, 0.01);
}

// Random displacements with an RMS of 4 % of the neighbour distance keep FCC crystal-like;
// 25 % (above the Lindemann ratio of a melting crystal, about 15 %) does not.
TEST(BondOrder, CrystalLikeParticlesSurviveSmallDisorderOnly) {
  std::mt19937_64 random(3);
  auto jitter = [&](double amplitude) {
    // fcc(): neighbour distance 1/sqrt(2); three coordinates share the RMS.
    std::normal_distribution<double> normal(0.0, amplitude / std::sqrt(6.0));
    std::vector<Eigen::Vector3d> x = fcc(6);
    for (auto& p : x) p += Eigen::Vector3d(normal(random), normal(random), normal(random));
    return x;
  };
  const std::vector<char> in = interior(fcc(6), 1.0);
  const std::vector<Eigen::Vector3d> cold = jitter(0.04), hot = jitter(0.25);
  EXPECT_GT(structure_statistics(bond_order(packing_of(cold), {}), in).crystal_fraction, 0.99);
  EXPECT_LT(structure_statistics(bond_order(packing_of(hot), {}), in).crystal_fraction, 0.2);
}

TEST(BondOrder, TooFewParticlesHaveNoNeighbourhood) {
  const BondOrder order = bond_order(packing_of(std::vector<Eigen::Vector3d>(12)), {});
  ASSERT_EQ(order.q.size(), 12u);
  for (double q : order.q) EXPECT_TRUE(std::isnan(q));
  for (char c : order.crystal) EXPECT_EQ(c, 0);
  const StructureStatistics s = structure_statistics(order, std::vector<char>(12, 0));
  EXPECT_TRUE(std::isnan(s.mean_bond_order));
  EXPECT_TRUE(std::isnan(s.crystal_fraction));
  EXPECT_TRUE(std::isnan(s.boundary_crystal_fraction));  // undefined, not 0 % crystal-like
}

TEST(BondOrder, RejectsBadOptionsAndSizes) {
  EXPECT_NE(BondOrderOptions{.degree = 0}.validate().find("degree"), std::string::npos);
  EXPECT_NE(BondOrderOptions{.neighbours = 65}.validate().find("neighbours"), std::string::npos);
  EXPECT_NE(BondOrderOptions{.bond_threshold = 1.0}.validate().find("bond_threshold"),
            std::string::npos);
  const BondOrderOptions too_many_bonds{.neighbours = 6, .min_crystal_bonds = 7};
  EXPECT_NE(too_many_bonds.validate().find("min_crystal_bonds"), std::string::npos);
  EXPECT_TRUE(BondOrderOptions{}.validate().empty());
  EXPECT_THROW(bond_order(packing_of(fcc(2)), {.degree = 13}), std::invalid_argument);
  EXPECT_THROW(structure_statistics(bond_order(packing_of(fcc(2)), {}), std::vector<char>(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace gcm::analysis
