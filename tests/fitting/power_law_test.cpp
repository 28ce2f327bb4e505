// The paper's power laws: analytic gradients against finite differences, the
// automatic guess, recovery of the paper's own fitted values from its tabulated
// curves (docs/physics.md §7 V10), and the coverage of the 95 % intervals.
#include "gcm/fitting/power_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "test_util.hpp"

namespace gcm::fitting {
namespace {

// Central differences with h = 1e-6 (|p| + 1e-6) have truncation error ~h^2 f''' ~ 1e-12 and
// round-off ~eps/h ~ 1e-10 relative: 1e-7 relative separates a wrong derivative from noise.
constexpr double kDerivativeStep = 1e-6;
constexpr double kDerivativeTolerance = 1e-7;

void check_gradient(const Model& model, double x, std::vector<double> p) {
  std::vector<double> analytic(p.size());
  model.gradient(x, p, analytic);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double h = kDerivativeStep * (std::abs(p[k]) + kDerivativeStep);
    std::vector<double> plus = p, minus = p;
    plus[k] += h;
    minus[k] -= h;
    const double numeric = (model.value(x, plus) - model.value(x, minus)) / (2.0 * h);
    EXPECT_NEAR(analytic[k], numeric, kDerivativeTolerance * (std::abs(numeric) + 1e-3))
        << model.parameter_names[k] << " at x = " << x;
  }
}

TEST(PowerLaw, GradientsMatchFiniteDifferences) {
  const Model shifted = shifted_power_law_model();
  const Model two_term = two_term_power_law_model();
  for (double x : {0.6, 0.75, 1.0}) {
    check_gradient(shifted, x, {0.5878, 5.372, 6.552, 0.5009});
    check_gradient(shifted, x, {0.59, -1.0, 2.0, 1.7});
    check_gradient(two_term, x, {0.5878, 1301.0, 1.491, 3466.0, 2.254});
  }
  EXPECT_TRUE(std::isnan(shifted.value(0.5, std::vector<double>{0.6, 1.0, 1.0, 0.5})));
  EXPECT_EQ(shifted.parameter_names, (std::vector<std::string>{"x_c", "y_c", "A", "b"}));
}

TEST(PowerLaw, LogLogRegressionIsExactOnAPowerLaw) {
  std::vector<double> x, y;
  for (int i = 1; i <= 10; ++i) {
    x.push_back(0.6 + 0.04 * i);
    y.push_back(2.0 - 3.5 * std::pow(x.back() - 0.55, 1.3));  // decreasing: negative amplitude
  }
  const LogLogLine line = log_log_regression(x, y, 0.55, 2.0);
  ASSERT_TRUE(line.ok);
  EXPECT_EQ(line.points, 10);
  EXPECT_NEAR(line.amplitude, -3.5, 1e-12);
  EXPECT_NEAR(line.exponent, 1.3, 1e-12);
}

// The paper's Hertz curves, nu = 0.35, evaluated at six densities and printed to the
// digits of docs/physics.md §7 V10: Z = 5.372 + 6.552 (rho - 0.5878)^0.5009 and punch pressure
// 1301 (rho - 0.5878)^1.491 MPa. Fitting them must give back the paper's parameters to
// the accuracy the 3-4 printed digits allow.
const std::vector<double> kRho = {0.60, 0.65, 0.70, 0.80, 0.90, 1.00};
const std::vector<double> kZ = {6.093, 7.002, 7.562, 8.386, 9.029, 9.575};
const std::vector<double> kHertz = {1.82, 20.69, 49.87, 128.96, 229.34, 347.06};
const std::vector<double> kNonlocal = {1.99, 27.32, 74.90, 234.23, 480.69, 817.26};

TEST(PowerLaw, RecoversThePapersCoordinationFit) {
  const FitResult r = fit_shifted_power_law(
      {.x = kRho,
       .y = kZ,
       .names = {.shift = "rho_c", .offset = "Z_c", .amplitude = "Z_0", .exponent = "theta"}});
  ASSERT_EQ(r.status, FitStatus::converged) << r.brief_report();
  EXPECT_EQ(r.dof, 2);
  // Z is rounded to 5e-4, i.e. ~1e-4 relative; with 4 parameters from 6 points the
  // parameters move by up to ~1e-3 relative (the fit's own stderr is of that size).
  EXPECT_NEAR(r.value("rho_c"), 0.5878, 5e-4);
  EXPECT_NEAR(r.value("Z_c"), 5.372, 0.02);
  EXPECT_NEAR(r.value("Z_0"), 6.552, 0.02);
  EXPECT_NEAR(r.value("theta"), 0.5009, 0.005);
  EXPECT_GT(r.r2, 0.99999);
  EXPECT_EQ(r.model, "y - Z_c = Z_0 (x - rho_c)^theta");
}

TEST(PowerLaw, RecoversThePapersPressureFits) {
  // Hertz: sigma = K_H (rho - rho_c)^beta_H with rho_c from the Z fit and no offset.
  const FitResult hertz = fit_shifted_power_law(
      {.x = kRho,
       .y = kHertz,
       .names = {.shift = "rho_c", .offset = "sigma_0", .amplitude = "K_H", .exponent = "beta_H"},
       .shift = 0.5878,
       .offset = 0.0});
  ASSERT_EQ(hertz.status, FitStatus::converged) << hertz.brief_report();
  EXPECT_EQ(hertz.free_parameters, 2);
  // Printed to 0.01 MPa: the first point (1.82) carries 0.3 % rounding; K_H and beta_H
  // come back to ~0.1 %.
  EXPECT_NEAR(hertz.value("K_H"), 1301.0, 2.0);
  EXPECT_NEAR(hertz.value("beta_H"), 1.491, 0.002);

  // Nonlocal: the Hertz term held, the second term fitted.
  const FitResult nonlocal =
      fit_two_term_power_law({.x = kRho,
                              .y = kNonlocal,
                              .names = {"rho_c", "K_H", "beta_H", "K_NL", "beta_NL"},
                              .shift = 0.5878,
                              .amplitude = 1301.0,
                              .exponent = 1.491});
  ASSERT_EQ(nonlocal.status, FitStatus::converged) << nonlocal.brief_report();
  EXPECT_EQ(nonlocal.free_parameters, 2);
  EXPECT_NEAR(nonlocal.value("K_NL"), 3466.0, 10.0);
  EXPECT_NEAR(nonlocal.value("beta_NL"), 2.254, 0.003);
}

TEST(PowerLaw, TwoTermFitWithEverythingFree) {
  std::vector<double> x, y;
  for (int i = 0; i < 30; ++i) {
    x.push_back(0.6 + 0.4 * i / 29.0);
    const double d = x.back() - 0.58;
    y.push_back(1000.0 * std::pow(d, 1.5) + 3000.0 * std::pow(d, 2.5));
  }
  const std::vector<double> guess = two_term_power_law_guess({.x = x, .y = y});
  ASSERT_EQ(guess.size(), 5u);
  EXPECT_LT(guess[2], guess[4]);  // b < c by construction
  const FitResult r = fit_two_term_power_law({.x = x, .y = y});
  ASSERT_EQ(r.status, FitStatus::converged) << r.brief_report();
  // Noise-free data: the optimum is the truth up to the convergence test.
  EXPECT_NEAR(r.value("x_c"), 0.58, 1e-7);
  EXPECT_NEAR(r.value("A"), 1000.0, 1e-3);
  EXPECT_NEAR(r.value("b"), 1.5, 1e-6);
  EXPECT_NEAR(r.value("B"), 3000.0, 1e-3);
  EXPECT_NEAR(r.value("c"), 2.5, 1e-6);
}

TEST(PowerLaw, HeldShiftMustBeBelowTheData) {
  const FitResult r = fit_shifted_power_law({.x = kRho, .y = kZ, .shift = 0.61});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_TRUE(shifted_power_law_guess({.x = kRho, .y = kZ, .shift = 0.61}).empty());
  const std::vector<double> three = {0.6, 0.7, 0.8};
  EXPECT_EQ(fit_shifted_power_law({.x = three, .y = three}).status, FitStatus::too_few_points);
}

// Coverage of the 95 % intervals for the paper's coordination law, all four parameters
// free: 1000 synthetic data sets of 40 points, rho in [0.6, 1], Gaussian noise 0.01.
// If the intervals are right, each parameter's count of covering intervals is
// Binomial(1000, 0.95): mean 950, sd sqrt(1000 x 0.95 x 0.05) = 6.9, so [930, 970] is
// +-2.9 sd (a correct method fails this with probability ~0.4 % for a given seed; the
// seed is fixed, so the test is deterministic).
TEST(PowerLaw, IntervalsCoverTheTruth) {
  constexpr int kRepetitions = 1000;
  constexpr int kPoints = 40;
  constexpr double kNoise = 0.01;
  const std::vector<double> truth = {0.5878, 5.372, 6.552, 0.5009};
  const Model model = shifted_power_law_model();
  std::vector<double> x(kPoints);
  for (int i = 0; i < kPoints; ++i)
    x[static_cast<std::size_t>(i)] = 0.6 + 0.4 * i / (kPoints - 1.0);
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::vector<int> covered(4, 0);
  int converged = 0;
  std::vector<double> y(kPoints);
  for (int rep = 0; rep < kRepetitions; ++rep) {
    for (int i = 0; i < kPoints; ++i) {
      const auto s = static_cast<std::size_t>(i);
      y[s] = model.value(x[s], truth) + noise(rng);
    }
    const FitResult r = fit_shifted_power_law({.x = x, .y = y});
    if (!r.ok()) continue;
    ++converged;
    for (std::size_t k = 0; k < 4; ++k) {
      if (r.parameters[k].ci95_low <= truth[k] && truth[k] <= r.parameters[k].ci95_high) {
        ++covered[k];
      }
    }
  }
  EXPECT_EQ(converged, kRepetitions);
  for (std::size_t k = 0; k < 4; ++k) {
    std::printf("[ COVERAGE ] power law %-3s %.3f\n", model.parameter_names[k].c_str(),
                covered[k] / static_cast<double>(kRepetitions));
    EXPECT_GE(covered[k], 930) << model.parameter_names[k];
    EXPECT_LE(covered[k], 970) << model.parameter_names[k];
  }
}

}  // namespace
}  // namespace gcm::fitting
