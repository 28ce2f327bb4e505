// Force and contact-radius distribution fits: samples drawn from the paper's forms with
// known parameters come back within their 95 % intervals (four standard errors, so that
// the test fails for a wrong estimator, not for one unlucky sample).
#include "gcm/analysis/distribution_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gcm/fitting/likelihood.hpp"
#include "synthetic_frames.hpp"

namespace gcm::analysis {
namespace {

using testing::force_log_density;
using testing::TabulatedSampler;

constexpr double kStandardErrors = 4.0;

std::vector<double> draw(const TabulatedSampler& sampler, int n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = sampler(random);
  return x;
}

void expect_recovered(const fitting::FitResult& fit, const std::string& name, double truth) {
  const fitting::ParameterEstimate* p = fit.find(name);
  ASSERT_NE(p, nullptr) << name;
  ASSERT_TRUE(std::isfinite(p->std_error)) << name << ": " << fit.message;
  EXPECT_NEAR(p->value, truth, kStandardErrors * p->std_error)
      << name << " = " << p->value << " +- " << p->std_error;
  EXPECT_LT(p->ci95_low, p->value);
  EXPECT_GT(p->ci95_high, p->value);
}

TEST(DistributionFit, ParticleParticleReducedFormRecoversAlphaAndGamma) {
  const double alpha = 1.6, gamma = 0.8;
  const TabulatedSampler sampler(
      [&](double x) {
        return force_log_density(x, alpha, gamma, std::sqrt(alpha) - 0.5, std::sqrt(alpha - 1.0));
      },
      14.0, 20000);
  const std::vector<double> f = draw(sampler, 20000, 7);
  const Histogram h = make_histogram(f, 0.1);
  const DistributionFit fit =
      fit_distribution(DistributionForm::pp_force, f, h, {.min_samples = 50, .max_samples = 0});
  ASSERT_TRUE(fit.likelihood.ok()) << fit.likelihood.brief_report();
  EXPECT_EQ(fit.samples, 20000);
  EXPECT_EQ(fit.samples_used, 20000);
  expect_recovered(fit.likelihood, "alpha", alpha);
  expect_recovered(fit.likelihood, "gamma", gamma);
  // The histogram fit, for comparison, lands near the same shape.
  ASSERT_TRUE(fit.histogram.ok()) << fit.histogram.brief_report();
  EXPECT_NEAR(fit.histogram.value("alpha"), alpha, 0.1);
  EXPECT_NEAR(fit.histogram.value("gamma"), gamma, 0.1);
  // The fitted density is normalised.
  double integral = 0.0;
  const double dx = 1e-3;
  for (double x = 0.5 * dx; x < 14.0; x += dx) integral += fitted_density(fit, x) * dx;
  EXPECT_NEAR(integral, 1.0, 2e-3);  // midpoint rule near the integrable x^(gamma-1) at 0
}

TEST(DistributionFit, ParticleWallReducedFormRecoversAlphaAndLambda) {
  const double alpha = 1.8, lambda = 1.2;
  const TabulatedSampler sampler(
      [&](double x) { return force_log_density(x, alpha, 1.0, lambda, alpha - 1.0); }, 10.0);
  const std::vector<double> f = draw(sampler, 5000, 11);
  const DistributionFit fit =
      fit_distribution(DistributionForm::pw_force, f, make_histogram(f, 0.1));
  ASSERT_TRUE(fit.likelihood.ok()) << fit.likelihood.brief_report();
  expect_recovered(fit.likelihood, "alpha", alpha);
  expect_recovered(fit.likelihood, "lambda", lambda);
  EXPECT_EQ(fit.likelihood.interval, fitting::IntervalQuantile::normal);
}

TEST(DistributionFit, FreeFourParameterForm) {
  const double alpha = 1.5, gamma = 1.4, lambda = 1.1, f0 = 0.6;
  const TabulatedSampler sampler(
      [&](double x) { return force_log_density(x, alpha, gamma, lambda, f0); }, 12.0);
  const std::vector<double> f = draw(sampler, 20000, 3);
  const DistributionFit fit =
      fit_distribution(DistributionForm::free_force, f, make_histogram(f, 0.1));
  ASSERT_TRUE(fit.likelihood.ok()) << fit.likelihood.brief_report();
  expect_recovered(fit.likelihood, "alpha", alpha);
  expect_recovered(fit.likelihood, "gamma", gamma);
  expect_recovered(fit.likelihood, "lambda", lambda);
  expect_recovered(fit.likelihood, "f0", f0);
}

TEST(DistributionFit, ContactRadiusForm) {
  const double alpha = 1.5, gamma = 1.2, lambda = 1.0, a0 = 0.9;
  const TabulatedSampler sampler(
      [&](double a) {
        return (3.0 * gamma - 1.0) * std::log(a) -
               std::pow(lambda * std::abs(a * a * a - a0 * a0 * a0), alpha);
      },
      4.0);
  const std::vector<double> a = draw(sampler, 20000, 5);
  const DistributionFit fit =
      fit_distribution(DistributionForm::contact_radius, a, make_histogram(a, 0.05));
  ASSERT_TRUE(fit.likelihood.ok()) << fit.likelihood.brief_report();
  expect_recovered(fit.likelihood, "alpha", alpha);
  expect_recovered(fit.likelihood, "gamma", gamma);
  expect_recovered(fit.likelihood, "lambda", lambda);
  expect_recovered(fit.likelihood, "a0", a0);
}

TEST(DistributionFit, LargeNetworksAreSubsampledAndSaySo) {
  const TabulatedSampler sampler([](double x) { return force_log_density(x, 1.8, 1.0, 1.0, 0.8); },
                                 10.0);
  const std::vector<double> f = draw(sampler, 12000, 13);
  const DistributionFit fit =
      fit_distribution(DistributionForm::pw_force, f, make_histogram(f, 0.1),
                       {.min_samples = 50, .max_samples = 3000});
  EXPECT_EQ(fit.samples, 12000);
  EXPECT_EQ(fit.samples_used, 3000);
  EXPECT_EQ(fit.likelihood.points, 3000);
  EXPECT_NE(fit.likelihood.message.find("subsample of 3000 of 12000"), std::string::npos)
      << fit.likelihood.message;
  ASSERT_TRUE(fit.likelihood.ok());
  expect_recovered(fit.likelihood, "alpha", 1.8);
}

TEST(DistributionFit, TooFewContactsIsAStatusNotANumber) {
  const std::vector<double> f{0.5, 1.0, 1.5};
  const DistributionFit fit =
      fit_distribution(DistributionForm::pp_force, f, make_histogram(f, 0.1));
  EXPECT_EQ(fit.likelihood.status, fitting::FitStatus::too_few_points);
  EXPECT_EQ(fit.histogram.status, fitting::FitStatus::too_few_points);
  EXPECT_TRUE(std::isnan(fit.likelihood.value("alpha")));
  EXPECT_TRUE(std::isnan(fitted_density(fit, 1.0)));
}

TEST(DistributionFit, SystematicSubsampleIsDeterministicAndSpread) {
  const std::vector<double> v{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_EQ(systematic_subsample(v, 4), (std::vector<double>{0, 2, 5, 7}));
  EXPECT_EQ(systematic_subsample(v, 0), v);
  EXPECT_EQ(systematic_subsample(v, 20), v);
}

TEST(DistributionFit, ReducedFormsDeriveTheirOtherParameters) {
  const std::vector<double> pp{2.0, 0.8};
  const ShapeParameters s = shape_parameters(DistributionForm::pp_force, pp);
  EXPECT_DOUBLE_EQ(s.shift, 1.0);  // sqrt(alpha - 1)
  EXPECT_DOUBLE_EQ(s.lambda, std::sqrt(2.0) - 0.5);
  const std::vector<double> pw{1.5, 2.0};
  const ShapeParameters w = shape_parameters(DistributionForm::pw_force, pw);
  EXPECT_DOUBLE_EQ(w.shift, 0.5);  // alpha - 1
  EXPECT_DOUBLE_EQ(w.gamma, 1.0);
  // PW with gamma = 1 has a finite density at f = 0: exp(-lambda^alpha (alpha-1)^alpha).
  EXPECT_DOUBLE_EQ(log_density(DistributionForm::pw_force, 0.0, pw), -std::pow(2.0 * 0.5, 1.5));
  // PP alpha = 2, gamma = 0.8 does not have mean 1 once normalised. docs/physics.md §6.4 quotes
  // 1.0424; an independent quadrature (x = t^5 to remove the singularity, 2e6 midpoints)
  // gives 1.0437208, which this reproduces.
  const fitting::Density d = density(DistributionForm::pp_force);
  const fitting::Normalisation z = fitting::normalisation(d, pp);
  ASSERT_TRUE(z.ok);
  double first = 0.0;
  const double dx = 1e-4;
  for (double x = 0.5 * dx; x < 12.0; x += dx) {
    first += x * std::exp(log_density(DistributionForm::pp_force, x, pp)) * dx;
  }
  EXPECT_NEAR(first / z.value, 1.0437208, 2e-5);
}

}  // namespace
}  // namespace gcm::analysis
