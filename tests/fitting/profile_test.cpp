// Profile fits: a generic 1-D profile on a known objective, and rho_c of the paper's
// coordination law located by profiling, with the full refit giving its interval.
#include "gcm/fitting/profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "gcm/fitting/power_law.hpp"
#include "test_util.hpp"

namespace gcm::fitting {
namespace {

FitResult toy_fit(double value, double objective, FitStatus status = FitStatus::converged) {
  FitResult r;
  r.status = status;
  r.objective = objective;
  r.parameters = {{.name = "c", .value = value}};
  return r;
}

TEST(Profile, LocatesTheMinimumOfAKnownProfile) {
  double seen_by_full = kNaN;
  ProfileProblem problem{
      .parameter = "c",
      .lower = 0.0,
      .upper = 1.0,
      .inner = [](double c) { return toy_fit(c, (c - 0.3137) * (c - 0.3137) + 1.0); },
      .full =
          [&](double c, const FitResult& inner) {
            seen_by_full = c;
            return toy_fit(c, inner.objective);
          }};
  const ProfileResult p = profile_fit(problem);
  ASSERT_EQ(p.fit.status, FitStatus::converged) << p.fit.message;
  // BOBYQA stops at relative_tolerance 1e-10 of the bracket; a parabola is its exact model.
  EXPECT_NEAR(p.optimum, 0.3137, 1e-8);
  EXPECT_EQ(seen_by_full, p.optimum);
  EXPECT_NEAR(p.objective, 1.0, 1e-15);
  EXPECT_EQ(p.scan_values.size(), 21u);
  EXPECT_EQ(p.scan_values.front(), 0.0);
  EXPECT_EQ(p.scan_values.back(), 1.0);
  EXPECT_GT(p.inner_fits, 21);
}

TEST(Profile, FailedInnerFitsAreSkippedAndLeavingTheBracketIsReported) {
  // Inner fits fail left of 0.5; the minimum of the rest is at 0.7.
  ProfileProblem problem{
      .parameter = "c",
      .lower = 0.0,
      .upper = 1.0,
      .inner =
          [](double c) {
            return c < 0.5 ? toy_fit(c, 0.0, FitStatus::no_convergence)
                           : toy_fit(c, std::pow(c - 0.7, 2.0));
          },
      .full = [](double c, const FitResult& inner) { return toy_fit(c, inner.objective); }};
  ProfileResult p = profile_fit(problem);
  ASSERT_EQ(p.fit.status, FitStatus::converged);
  EXPECT_NEAR(p.optimum, 0.7, 1e-8);
  EXPECT_TRUE(std::isnan(p.scan_objectives.front()));

  // The full fit wanders out of the bracket (the profile minimum sits on its edge):
  // no interval can be trusted.
  problem.inner = [](double c) { return toy_fit(c, std::pow(c - 2.0, 2.0)); };
  problem.full = [](double, const FitResult& inner) { return toy_fit(2.0, inner.objective); };
  p = profile_fit(problem);
  EXPECT_EQ(p.fit.status, FitStatus::no_convergence);
  EXPECT_NEAR(p.optimum, 1.0, 1e-12);
  EXPECT_NE(p.fit.message.find("bracket"), std::string::npos) << p.fit.message;

  problem.lower = 1.0;  // empty bracket
  EXPECT_EQ(profile_fit(problem).fit.status, FitStatus::invalid_input);
}

// rho_c of Z - Z_c = Z_0 (rho - rho_c)^theta by profiling, on 40 noisy points.
TEST(Profile, CriticalDensityOfTheCoordinationLaw) {
  const std::vector<double> truth = {0.5878, 5.372, 6.552, 0.5009};
  const ShiftedPowerLawNames names{
      .shift = "rho_c", .offset = "Z_c", .amplitude = "Z_0", .exponent = "theta"};
  const Model model = shifted_power_law_model(names);
  std::vector<double> rho, z;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 40; ++i) {
    rho.push_back(0.6 + 0.4 * i / 39.0);
    z.push_back(model.value(rho.back(), truth) + noise(rng));
  }
  const LeastSquaresProblem problem{
      .model = model, .x = rho, .y = z, .initial = {0.58, 5.0, 6.0, 0.5}};
  const ProfileResult p = profile_least_squares(problem, "rho_c", 0.50, rho.front() - 1e-4);
  ASSERT_EQ(p.fit.status, FitStatus::converged) << p.fit.brief_report();
  ASSERT_EQ(p.inner.status, FitStatus::converged);
  EXPECT_TRUE(p.inner.find("rho_c")->fixed);
  // The full fit starts at the profile optimum, which is already stationary: both agree to
  // the profile's tolerance (1e-10 of the bracket) amplified by the conditioning, ~1e-8.
  const ParameterEstimate& rho_c = *p.fit.find("rho_c");
  EXPECT_FALSE(rho_c.fixed);
  EXPECT_NEAR(rho_c.value, p.optimum, 1e-7);
  EXPECT_NEAR(p.fit.chi2, p.objective, 1e-9 * p.objective);
  // The interval of rho_c comes from the full fit's covariance (4 x 4, rho_c included).
  ASSERT_EQ(p.fit.covariance.rows(), 4);
  EXPECT_GT(p.fit.covariance(0, 0), 0.0);
  EXPECT_NEAR(rho_c.std_error, std::sqrt(p.fit.covariance(0, 0)), 1e-15);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_LT(std::abs(p.fit.parameters[k].value - truth[k]), 3.0 * p.fit.parameters[k].std_error)
        << p.fit.parameters[k].name;
  }
  // The same optimum as the direct fit from the automatic guess.
  const FitResult direct = fit_shifted_power_law({.x = rho, .y = z, .names = names});
  ASSERT_TRUE(direct.ok());
  EXPECT_NEAR(direct.value("rho_c"), rho_c.value, 1e-7);

  const ProfileResult held = profile_least_squares(
      {.model = model, .x = rho, .y = z, .initial = {0.58, 5.0, 6.0, 0.5}, .fixed = {"rho_c"}},
      "rho_c", 0.5, 0.59);
  EXPECT_EQ(held.fit.status, FitStatus::invalid_input);
}

}  // namespace
}  // namespace gcm::fitting
