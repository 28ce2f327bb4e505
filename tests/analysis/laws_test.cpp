// The paper's laws fitted to synthetic series generated from its own tables (docs/physics.md
// §8, nu = 0.35) with the noise of a finite bed: the estimates come back within
// three standard errors (a 99.7 % test per parameter), and without noise to round-off.
#include "gcm/analysis/laws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "gcm/analysis/jamming.hpp"
#include "gcm/analysis/law_diagnosis.hpp"
#include "gcm/fitting/power_law.hpp"

namespace gcm::analysis {
namespace {

constexpr double kStandardErrors = 3.0;

// docs/physics.md §8, Hertz nu = 0.35 and the nonlocal punch pressure.
constexpr double kRhoC = 0.5878, kZc = 5.372, kZ0 = 6.552, kTheta = 0.5009;
constexpr double kNc = 8.144, kN0 = 0.2547, kEpsilon = 1.723;
constexpr double kKh = 1301e6, kBetaH = 1.491, kKnl = 3466e6, kBetaNl = 2.254;

// 101 frames from just above jamming to rho = 1, like a 125-step run's jammed part.
std::vector<double> densities() {
  std::vector<double> rho;
  for (int k = 0; k <= 100; ++k) rho.push_back(0.5895 + k * (1.0 - 0.5895) / 100.0);
  return rho;
}

void expect_recovered(const fitting::FitResult& fit, const std::string& name, double truth) {
  const fitting::ParameterEstimate* p = fit.find(name);
  ASSERT_NE(p, nullptr) << name;
  EXPECT_FALSE(p->fixed) << name;
  ASSERT_TRUE(std::isfinite(p->std_error)) << name << ": " << fit.message;
  EXPECT_NEAR(p->value, truth, kStandardErrors * p->std_error)
      << name << " = " << p->value << " +- " << p->std_error << " (" << p->ci95_percent << " %)";
}

TEST(Laws, CoordinationRecoversTheCriticalPoint) {
  std::mt19937_64 random(2024);
  std::normal_distribution<double> noise(0.0, 0.01);  // sqrt(Var/n) for 26000 bulk spheres
  std::vector<double> rho = densities(), z;
  for (double r : rho) z.push_back(kZc + kZ0 * std::pow(r - kRhoC, kTheta) + noise(random));
  const fitting::FitResult fit = fit_coordination_law(rho, z);
  ASSERT_TRUE(fit.ok()) << fit.brief_report();
  EXPECT_EQ(fit.model, "Z - Z_c = Z_0 (rho - rho_c)^theta");
  expect_recovered(fit, "rho_c", kRhoC);
  expect_recovered(fit, "Z_c", kZc);
  expect_recovered(fit, "Z_0", kZ0);
  expect_recovered(fit, "theta", kTheta);
  EXPECT_EQ(fit.dof, 101 - 4);
  EXPECT_GT(fit.r2, 0.999);
}

TEST(Laws, CoordinationWithoutNoiseIsExact) {
  // V10: Z-bar = 6.093, 7.002, 7.562, 8.386, 9.029, 9.575 at rho = 0.60 ... 1.00 are these
  // values of the law; fitted back they give the law to round-off.
  std::vector<double> rho = densities(), z;
  for (double r : rho) z.push_back(kZc + kZ0 * std::pow(r - kRhoC, kTheta));
  const fitting::FitResult fit = fit_coordination_law(rho, z);
  ASSERT_TRUE(fit.ok()) << fit.brief_report();
  EXPECT_NEAR(fit.value("rho_c"), kRhoC, 1e-7);
  EXPECT_NEAR(fit.value("theta"), kTheta, 1e-6);
  EXPECT_NEAR(kZc + kZ0 * std::pow(0.8 - kRhoC, kTheta), 8.386, 5e-4);  // V10 at rho = 0.8
}

TEST(Laws, TooFewFramesIsAStatus) {
  const std::vector<double> rho{0.6, 0.7, 0.8}, z{6.1, 7.5, 8.4};
  const fitting::FitResult fit = fit_coordination_law(rho, z);
  EXPECT_EQ(fit.status, fitting::FitStatus::too_few_points);
  EXPECT_TRUE(std::isnan(fit.value("rho_c")));
}

TEST(Laws, NeighboursWithZcHeld) {
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<double> z, n;
  for (double r : densities()) {
    z.push_back(kZc + kZ0 * std::pow(r - kRhoC, kTheta));
    n.push_back(kNc + kN0 * std::pow(z.back() - kZc, kEpsilon) + noise(random));
  }
  const fitting::FitResult fit = fit_neighbour_law(z, n, kZc);
  ASSERT_TRUE(fit.ok()) << fit.brief_report();
  EXPECT_TRUE(fit.find("Z_c")->fixed);
  expect_recovered(fit, "N_c", kNc);
  expect_recovered(fit, "N_0", kN0);
  expect_recovered(fit, "epsilon", kEpsilon);
}

TEST(Laws, HertzPressure) {
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.0, 0.003);
  std::vector<double> rho = densities(), sigma;
  for (double r : rho) sigma.push_back(kKh * std::pow(r - kRhoC, kBetaH) * (1.0 + noise(random)));
  const fitting::FitResult fit = fit_hertz_pressure(rho, sigma, kRhoC);
  ASSERT_TRUE(fit.ok()) << fit.brief_report();
  expect_recovered(fit, "K_H", kKh);
  expect_recovered(fit, "beta_H", kBetaH);
  EXPECT_TRUE(fit.find("rho_c")->fixed);
  EXPECT_DOUBLE_EQ(fit.value("sigma_c"), 0.0);
  // V10 punch pressure at rho = 0.8: 128.96 MPa.
  EXPECT_NEAR(kKh * std::pow(0.8 - kRhoC, kBetaH) / 1e6, 128.96, 0.05);
}

TEST(Laws, NonlocalPressureHoldsTheHertzTerm) {
  std::mt19937_64 random(13);
  std::normal_distribution<double> noise(0.0, 0.003);
  std::vector<double> rho = densities(), sigma;
  for (double r : rho) {
    const double x = r - kRhoC;
    sigma.push_back((kKh * std::pow(x, kBetaH) + kKnl * std::pow(x, kBetaNl)) *
                    (1.0 + noise(random)));
  }
  const fitting::FitResult held =
      fit_nonlocal_pressure(rho, sigma, kRhoC, HertzTerm{.k_h = kKh, .beta_h = kBetaH});
  ASSERT_TRUE(held.ok()) << held.brief_report();
  EXPECT_TRUE(held.find("K_H")->fixed);
  EXPECT_DOUBLE_EQ(held.value("K_H"), kKh);
  expect_recovered(held, "K_NL", kKnl);
  expect_recovered(held, "beta_NL", kBetaNl);
  // V10 nonlocal punch pressure at rho = 0.8: 234.23 MPa.
  EXPECT_NEAR((kKh * std::pow(0.8 - kRhoC, kBetaH) + kKnl * std::pow(0.8 - kRhoC, kBetaNl)) / 1e6,
              234.23, 0.05);
  const fitting::FitResult free = fit_nonlocal_pressure(rho, sigma, kRhoC, std::nullopt);
  EXPECT_FALSE(free.find("K_H")->fixed);
  EXPECT_NE(free.message.find("fitted free"), std::string::npos);
}

TEST(Laws, AlphaPpCriticalLike) {
  std::mt19937_64 random(17);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<double> rho = densities(), alpha;
  for (double r : rho) alpha.push_back(1.0 + 0.8 * std::pow(r - kRhoC, 0.2) + noise(random));
  const fitting::FitResult fit = fit_alpha_law(rho, alpha, kRhoC);
  ASSERT_TRUE(fit.ok()) << fit.brief_report();
  expect_recovered(fit, "A", 0.8);
  expect_recovered(fit, "kappa", 0.2);
  EXPECT_DOUBLE_EQ(fit.value("alpha_1"), 1.0);
}

TEST(Laws, ACriticalDensityAtItsBracketsEdgeHasTheBracketAsItsInterval) {
  // The law jams at 0.58, but the series says the punch carried no load at 0.595 (the
  // floor): the data prefer rho_c below the bracket [0.595, 0.6), the free refit leaves it,
  // and rho_c's interval is the bracket; Z_c's covers its fits with rho_c at either end.
  std::vector<double> rho, z;
  for (int k = 0; k <= 40; ++k) rho.push_back(0.6 + 0.01 * k);
  for (double r : rho) z.push_back(kZc + kZ0 * std::pow(r - 0.58, kTheta));
  const fitting::FitResult fit = fit_coordination_law(rho, z, {.floor = 0.595});
  ASSERT_TRUE(fit.ok()) << fit.brief_report();
  const fitting::ParameterEstimate& rho_c = *fit.find("rho_c");
  EXPECT_FALSE(rho_c.fixed);
  EXPECT_TRUE(std::isnan(rho_c.std_error));
  EXPECT_DOUBLE_EQ(rho_c.ci95_low, 0.595);
  EXPECT_DOUBLE_EQ(rho_c.ci95_high, 0.6 - 1e-9);
  EXPECT_NEAR(rho_c.value, 0.595, 1e-6);  // the edge the data prefer
  EXPECT_NEAR(rho_c.ci95_percent, 50.0 * 0.005 / rho_c.value, 1e-6);
  const fitting::ParameterEstimate& z_c = *fit.find("Z_c");
  for (double end : {0.595, 0.6 - 1e-9}) {
    const fitting::FitResult at = fitting::fit_shifted_power_law(
        {.x = rho,
         .y = z,
         .names = {.shift = "rho_c", .offset = "Z_c", .amplitude = "Z_0", .exponent = "theta"},
         .shift = end});
    ASSERT_TRUE(at.ok()) << at.brief_report();
    EXPECT_LE(z_c.ci95_low, at.find("Z_c")->ci95_low) << end;
    EXPECT_GE(z_c.ci95_high, at.find("Z_c")->ci95_high) << end;
  }
  EXPECT_NE(fit.message.find("its interval the bracket"), std::string::npos) << fit.message;
}

TEST(Laws, ACriticalDensityIntervalIsCutToItsBracket) {
  // Noisy data: the least-squares interval of rho_c is wider than the bracket [0.585,
  // 0.5895) between the last unloaded and the first loaded frame, and is cut to it.
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> rho = densities(), z;
  for (double r : rho) z.push_back(kZc + kZ0 * std::pow(r - kRhoC, kTheta) + noise(random));
  const fitting::FitResult free_fit = fit_coordination_law(rho, z);
  ASSERT_TRUE(free_fit.ok()) << free_fit.brief_report();
  const fitting::FitResult fit = fit_coordination_law(rho, z, {.floor = 0.585});
  ASSERT_TRUE(fit.ok()) << fit.brief_report();
  const fitting::ParameterEstimate& rho_c = *fit.find("rho_c");
  ASSERT_LT(free_fit.find("rho_c")->ci95_low, 0.585) << "the test needs a wide interval";
  EXPECT_DOUBLE_EQ(rho_c.ci95_low, 0.585);
  EXPECT_LE(rho_c.ci95_high, 0.5895 - 1e-9);
  EXPECT_NE(fit.message.find("cut to that bracket"), std::string::npos) << fit.message;
}

TEST(Laws, ANeighboursLawWithoutAnOptimumSaysWhyFromTheData) {
  // Logarithmic data, N = 8 + 0.6 ln(Z - 5) with noise 0.01: the power law runs to its
  // limit epsilon -> 0 (N_0 -> inf) and has no optimum; the diagnosis fits that limit and
  // finds c = 0.6 and residuals that are noise.
  std::mt19937_64 random(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> z, n;
  for (int k = 0; k < 60; ++k) {
    z.push_back(5.5 + 0.08 * k);
    n.push_back(8.0 + 0.6 * std::log(z.back() - 5.0) + noise(random));
  }
  const fitting::FitResult fit = fit_neighbour_law(z, n, 5.0);
  ASSERT_EQ(fit.status, fitting::FitStatus::no_convergence) << fit.brief_report();
  EXPECT_NE(fit.message.find("diagnosis: the law's limit of a vanishing exponent, N = a + c "
                             "ln(Z - Z_c), fits with c = 0.6"),
            std::string::npos)
      << fit.message;
  EXPECT_NE(fit.message.find("the logarithm describes the data"), std::string::npos);
  const LogarithmicLimit limit = fit_logarithmic_limit(z, n, 5.0);
  ASSERT_TRUE(limit.valid);
  EXPECT_EQ(limit.points, 60);
  EXPECT_NEAR(limit.c, 0.6, limit.c_half_width);
  EXPECT_NEAR(limit.a, 8.0, 0.01);
  EXPECT_GT(limit.runs_z, -1.96);
}

TEST(Laws, TheDiagnosisTellsASystematicMisfitFromNoise) {
  // A law that changes along the series (a kink at Z = 6): the logarithm leaves a few long
  // runs of one sign where noise would give about 1 + 2 n+ n- / n, some 20 of 40.
  std::vector<double> z, n;
  for (int k = 0; k < 40; ++k) {
    z.push_back(5.1 + 0.05 * k);
    n.push_back(z.back() < 6.0 ? 8.0 : 8.0 + 2.0 * (z.back() - 6.0));
  }
  const LogarithmicLimit limit = fit_logarithmic_limit(z, n, 5.0);
  ASSERT_TRUE(limit.valid);
  EXPECT_LE(limit.runs, 4);
  EXPECT_LT(limit.runs_z, -1.96);
  EXPECT_NE(diagnose_power_law(z, n, 5.0, "N", "Z", "Z_c").find("a systematic misfit"),
            std::string::npos);
  EXPECT_NE(diagnose_power_law({}, {}, 5.0, "N", "Z", "Z_c").find("0 points with Z > Z_c"),
            std::string::npos);
}

TEST(Laws, HeldCriticalDensityMustLieBelowTheData) {
  const std::vector<double> rho{0.58, 0.6, 0.7, 0.8, 0.9}, sigma{1, 2, 3, 4, 5};
  const fitting::FitResult fit = fit_hertz_pressure(rho, sigma, 0.59);
  EXPECT_EQ(fit.status, fitting::FitStatus::invalid_input);
}

TEST(Jamming, WindowIsTheTailAfterTheLastUnloadedUsableFrame) {
  // Out of density order on purpose; frame 5 (rho 0.60) is unusable and below threshold.
  const std::vector<double> rho{0.61, 0.55, 0.58, 0.57, 0.59, 0.60, 0.62};
  const std::vector<double> p{3e3, 0.0, 0.0, 1e3, 1e3, 0.0, 4e3};
  const std::vector<char> usable{1, 1, 1, 1, 1, 0, 1};
  const JammedWindow w = select_jammed(rho, p, usable, 500.0);
  EXPECT_EQ(w.frames, (std::vector<int>{4, 0, 6}));  // 0.59, 0.61, 0.62
  ASSERT_TRUE(w.last_unjammed_density.has_value());
  EXPECT_DOUBLE_EQ(*w.last_unjammed_density, 0.58);  // 0.57 was loaded but followed by 0.58
  EXPECT_DOUBLE_EQ(w.threshold, 500.0);
  const JammedWindow all = select_jammed(rho, std::vector<double>(7, 1e4), usable, 500.0);
  EXPECT_EQ(all.frames.size(), 6u);
  EXPECT_FALSE(all.last_unjammed_density.has_value());
}

}  // namespace
}  // namespace gcm::analysis
