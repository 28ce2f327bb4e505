// Maximum-likelihood density fits: the numerical normalisation against analytic
// gamma-function values (including the integrable singularity x^(gamma-1), gamma < 1),
// the paper's force-density reductions, parameter recovery on 20,000 samples,
// statuses, and the coverage of the normal-quantile intervals.
#include "gcm/fitting/likelihood.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "test_util.hpp"

namespace gcm::fitting {
namespace {

// P(x) ~ x^(g-1) exp(-(lambda x)^alpha): parameters {gamma, lambda, alpha}.
Density gamma_like() {
  return {.parameter_names = {"gamma", "lambda", "alpha"},
          .log_density =
              [](double x, std::span<const double> p) {
                return (p[0] - 1.0) * std::log(x) - std::pow(p[1] * x, p[2]);
              },
          .formula = "P(x) ~ x^(gamma-1) exp(-(lambda x)^alpha)"};
}

// int_0^inf x^(g-1) exp(-(lambda x)^alpha) dx = Gamma(g/alpha) / (alpha lambda^g).
double gamma_like_integral(double g, double lambda, double alpha) {
  return std::tgamma(g / alpha) / (alpha * std::pow(lambda, g));
}

// Exact sampling: u ~ Gamma(g/alpha, 1), x = u^(1/alpha) / lambda.
std::vector<double> sample_gamma_like(double g, double lambda, double alpha, int count,
                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::gamma_distribution<double> u(g / alpha, 1.0);
  std::vector<double> samples(static_cast<std::size_t>(count));
  for (double& x : samples) x = std::pow(u(rng), 1.0 / alpha) / lambda;
  return samples;
}

TEST(Normalisation, MatchesTheGammaFunction) {
  // The last two have the singular x^(g-1), g < 1, at the lower end of the support.
  struct Case {
    double g, lambda, alpha;
  };
  for (const Case c :
       {Case{2.0, 1.0, 1.0}, Case{1.7, 0.8, 2.0}, Case{0.8, 1.2, 1.5}, Case{0.3, 2.0, 1.0}}) {
    const std::vector<double> theta = {c.g, c.lambda, c.alpha};
    const Normalisation z = normalisation(gamma_like(), theta);
    ASSERT_TRUE(z.ok) << z.message;
    // Asked for 1e-12 relative; GSL's error estimate is conservative, so 1e-10 is safe.
    EXPECT_NEAR(z.value, gamma_like_integral(c.g, c.lambda, c.alpha),
                1e-10 * gamma_like_integral(c.g, c.lambda, c.alpha))
        << "g " << c.g << " lambda " << c.lambda << " alpha " << c.alpha;
  }
  // On a finite support [0, 1) with a = 0.5: int_0^1 x^(-1/2) dx = 2.
  Density finite{
      .parameter_names = {"a"},
      .log_density = [](double x, std::span<const double> p) { return (p[0] - 1.0) * std::log(x); },
      .lower = 0.0,
      .upper = 1.0};
  const Normalisation z = normalisation(finite, std::vector<double>{0.5});
  ASSERT_TRUE(z.ok) << z.message;
  EXPECT_NEAR(z.value, 2.0, 1e-10);
}

// docs/physics.md §6.4: the particle-particle reduction f0 = sqrt(alpha - 1),
// lambda = sqrt(alpha) - 1/2 with alpha = 2, gamma = 0.8 does not have mean 1. The density
// has a kink at f0, given as a breakpoint. Reference 1.0437208: an independent midpoint
// rule (10^5 cells) after the substitution f = u^(1/gamma), which removes the singularity.
// docs/physics.md §6.4 quotes 1.0424, which is the mean of the density truncated at f = 3.5 (a plot
// range), 1.0423781 by the same independent quadrature; both are checked.
TEST(Normalisation, PaperParticleParticleMean) {
  auto pp = [](double extra_power, double upper) {
    return Density{
        .parameter_names = {"alpha", "gamma"},
        .log_density =
            [extra_power](double f, std::span<const double> p) {
              const double alpha = p[0], gamma = p[1];
              const double f0 = std::sqrt(alpha - 1.0);
              const double lambda = std::sqrt(alpha) - 0.5;
              return (gamma - 1.0 + extra_power) * std::log(f) -
                     std::pow(lambda, alpha) * std::pow(std::abs(f - f0), alpha);
            },
        .upper = upper,
        .breakpoints =
            [](std::span<const double> p) { return std::vector<double>{std::sqrt(p[0] - 1.0)}; }};
  };
  const std::vector<double> theta = {2.0, 0.8};
  const double inf = std::numeric_limits<double>::infinity();
  const Normalisation z0 = normalisation(pp(0.0, inf), theta);
  const Normalisation z1 = normalisation(pp(1.0, inf), theta);  // int f P(f) df
  ASSERT_TRUE(z0.ok && z1.ok);
  // The midpoint reference is good to ~1e-9; 1e-7 leaves margin.
  EXPECT_NEAR(z1.value / z0.value, 1.0437208, 1e-7);
  const Normalisation t0 = normalisation(pp(0.0, 3.5), theta);
  const Normalisation t1 = normalisation(pp(1.0, 3.5), theta);
  ASSERT_TRUE(t0.ok && t1.ok);
  EXPECT_NEAR(t1.value / t0.value, 1.0423781, 1e-7);
  EXPECT_NEAR(t1.value / t0.value, 1.0424, 5e-5);  // docs/physics.md §6.4's 4 decimals
}

TEST(Likelihood, RecoversGammaLikeParametersOn20000Samples) {
  const double g = 0.8, lambda = 1.2, alpha = 1.5;
  const std::vector<double> samples = sample_gamma_like(g, lambda, alpha, 20000, 7);
  const FitResult r = fit_density({.density = gamma_like(),
                                   .samples = samples,
                                   .initial = {1.0, 1.0, 1.0},
                                   .lower_bounds = {0.05, 1e-3, 0.2},
                                   .upper_bounds = {10.0, 100.0, 5.0}});
  ASSERT_EQ(r.status, FitStatus::converged) << r.brief_report();
  EXPECT_EQ(r.interval, IntervalQuantile::normal);
  EXPECT_NEAR(r.quantile, 1.959963984540054, 1e-12);
  const std::vector<double> truth = {g, lambda, alpha};
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const ParameterEstimate& p = r.parameters[k];
    ASSERT_TRUE(std::isfinite(p.std_error) && p.std_error > 0.0) << p.name;
    // A correct estimator is within 3 standard errors with probability 99.7 %.
    EXPECT_LT(std::abs(p.value - truth[k]), 3.0 * p.std_error)
        << p.name << " = " << p.value << " +- " << p.std_error;
    // 20,000 samples pin each parameter to a few percent (they are strongly correlated).
    EXPECT_LT(p.std_error, 0.05 * truth[k]) << p.name;
  }
  std::printf("[ LIKELIHOOD ] gamma %.4f +- %.4f, lambda %.4f +- %.4f, alpha %.4f +- %.4f\n",
              r.parameters[0].value, r.parameters[0].std_error, r.parameters[1].value,
              r.parameters[1].std_error, r.parameters[2].value, r.parameters[2].std_error);
  // The reported log-likelihood is the normalised one at the optimum, and AIC = 2k - 2 ln L.
  EXPECT_NEAR(r.log_likelihood, log_likelihood(gamma_like(), samples, r.values()), 1e-6);
  EXPECT_NEAR(r.aic, 6.0 - 2.0 * r.log_likelihood, 1e-9);
  EXPECT_TRUE(std::isnan(r.r2));
  EXPECT_TRUE(std::isnan(r.reduced_chi2));
  EXPECT_EQ(r.dof, 20000 - 3);
  // The optimum beats the truth (it maximises the same function).
  EXPECT_GE(r.log_likelihood, log_likelihood(gamma_like(), samples, truth));
}

// The paper's particle-wall reduction, gamma = 1 and f0 = alpha - 1:
// P(f) ~ exp(-lambda^alpha |f - (alpha - 1)|^alpha) on [0, inf), a kink at f0.
TEST(Likelihood, RecoversThePapersWallForceDensity) {
  const double alpha = 1.6, lambda = 1.1;
  const double f0 = alpha - 1.0;
  // Exact sampling: |f - f0| = u^(1/alpha) / lambda, u ~ Gamma(1/alpha, 1), random sign,
  // rejecting f < 0 (the density is truncated at 0).
  std::mt19937_64 rng(11);
  std::gamma_distribution<double> u(1.0 / alpha, 1.0);
  std::bernoulli_distribution sign(0.5);
  std::vector<double> samples;
  while (samples.size() < 20000) {
    const double d = std::pow(u(rng), 1.0 / alpha) / lambda;
    const double f = sign(rng) ? f0 + d : f0 - d;
    if (f >= 0.0) samples.push_back(f);
  }
  const Density pw{
      .parameter_names = {"alpha", "lambda"},
      .log_density =
          [](double f, std::span<const double> p) {
            return -std::pow(p[1] * std::abs(f - (p[0] - 1.0)), p[0]);
          },
      .breakpoints = [](std::span<const double> p) { return std::vector<double>{p[0] - 1.0}; }};
  const FitResult r = fit_density({.density = pw,
                                   .samples = samples,
                                   .initial = {1.5, 1.0},
                                   .lower_bounds = {1.0, 1e-2},
                                   .upper_bounds = {3.0, 10.0}});
  ASSERT_EQ(r.status, FitStatus::converged) << r.brief_report();
  EXPECT_LT(std::abs(r.value("alpha") - alpha), 3.0 * r.parameters[0].std_error);
  EXPECT_LT(std::abs(r.value("lambda") - lambda), 3.0 * r.parameters[1].std_error);
}

TEST(Likelihood, HeldParameterAndBounds) {
  const std::vector<double> samples = sample_gamma_like(1.2, 1.0, 1.0, 5000, 3);
  // alpha held at 1 (a gamma density): two free parameters.
  const FitResult held = fit_density({.density = gamma_like(),
                                      .samples = samples,
                                      .initial = {1.0, 1.0, 1.0},
                                      .fixed = {"alpha"},
                                      .lower_bounds = {0.05, 1e-3, 0.2},
                                      .upper_bounds = {10.0, 100.0, 5.0}});
  ASSERT_EQ(held.status, FitStatus::converged) << held.brief_report();
  EXPECT_EQ(held.free_parameters, 2);
  EXPECT_EQ(held.value("alpha"), 1.0);
  EXPECT_EQ(held.parameters[2].std_error, 0.0);
  EXPECT_LT(std::abs(held.value("gamma") - 1.2), 3.0 * held.parameters[0].std_error);

  // gamma's optimum (about 1.2) lies beyond its upper bound 1: it stays on the bound, has no
  // interval, and the message says so; lambda still gets one.
  const FitResult bounded = fit_density({.density = gamma_like(),
                                         .samples = samples,
                                         .initial = {0.9, 1.0, 1.0},
                                         .fixed = {"alpha"},
                                         .lower_bounds = {0.05, 1e-3, 0.2},
                                         .upper_bounds = {1.0, 100.0, 5.0}});
  ASSERT_EQ(bounded.status, FitStatus::converged) << bounded.brief_report();
  EXPECT_NEAR(bounded.value("gamma"), 1.0, 1e-9);
  EXPECT_TRUE(std::isnan(bounded.parameters[0].std_error));
  EXPECT_TRUE(std::isfinite(bounded.parameters[1].std_error));
  EXPECT_NE(bounded.message.find("bound"), std::string::npos) << bounded.message;
}

TEST(Likelihood, BadInputAndTooFewSamplesAreStatuses) {
  const Density d = gamma_like();
  std::vector<double> samples = {0.5, 1.0, 2.0, -0.1};
  FitResult r = fit_density({.density = d, .samples = samples, .initial = {1.0, 1.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_NE(r.message.find("outside the support"), std::string::npos) << r.message;
  samples[3] = std::nan("");
  r = fit_density({.density = d, .samples = samples, .initial = {1.0, 1.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  samples = {0.5, 1.0, 2.0};
  r = fit_density({.density = d, .samples = samples, .initial = {1.0, 1.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::too_few_points);
  EXPECT_TRUE(std::isnan(r.value("gamma")));
  samples = {0.5, 1.0, 2.0, 3.0, 0.1};
  r = fit_density({.density = d,
                   .samples = samples,
                   .initial = {20.0, 1.0, 1.0},
                   .lower_bounds = {0.05, 1e-3, 0.2},
                   .upper_bounds = {10.0, 100.0, 5.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_NE(r.message.find("bounds"), std::string::npos) << r.message;
  // A density that throws (here: beyond a tabulated range) is bad input, not a crash.
  const Density throwing{.parameter_names = {"rate"},
                         .log_density = [](double x, std::span<const double> p) -> double {
                           if (x > 50.0) throw std::out_of_range("beyond the table");
                           return -p[0] * x;
                         }};
  r = fit_density({.density = throwing, .samples = samples, .initial = {1.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_NE(r.message.find("beyond the table"), std::string::npos) << r.message;
  LikelihoodOptions options;
  options.integration_tolerance = 0.1;
  EXPECT_NE(options.validate().find("integration_tolerance"), std::string::npos);
  EXPECT_EQ(LikelihoodOptions{}.validate(), "");
  EXPECT_EQ(likelihood_algorithm_from_string("subplex"), LikelihoodAlgorithm::subplex);
  EXPECT_FALSE(likelihood_algorithm_from_string("BOBYQA").has_value());
}

// Coverage of the normal-quantile intervals for a gamma density (shape k = 2.5, rate 1.5),
// 300 data sets of 300 samples (fewer than the power law's 1000: each fit integrates the
// normalisation ~80 times). Counts are Binomial(300, 0.95) if the intervals are right:
// mean 285, sd sqrt(300 x 0.95 x 0.05) = 3.8, band [274, 296] = +-2.9 sd (91.3-98.7 %; a
// correct method fails it with probability ~0.4 % for a given seed, and the seed is
// fixed). With 300 samples the Wald interval's own error is well below 1 %.
TEST(Likelihood, IntervalsCoverTheTruth) {
  constexpr int kRepetitions = 300;
  constexpr int kSamples = 300;
  const double shape = 2.5, rate = 1.5;
  const Density gamma{.parameter_names = {"k", "rate"},
                      .log_density = [](double x, std::span<const double> p) {
                        return (p[0] - 1.0) * std::log(x) - p[1] * x;
                      }};
  std::mt19937_64 rng(99);
  std::gamma_distribution<double> draw(shape, 1.0 / rate);
  int covered_shape = 0, covered_rate = 0, converged = 0;
  std::vector<double> samples(kSamples);
  for (int rep = 0; rep < kRepetitions; ++rep) {
    for (double& x : samples) x = draw(rng);
    const FitResult r = fit_density({.density = gamma,
                                     .samples = samples,
                                     .initial = {2.0, 1.0},
                                     .lower_bounds = {0.1, 1e-3},
                                     .upper_bounds = {20.0, 20.0}});
    if (!r.ok()) continue;
    ++converged;
    if (r.parameters[0].ci95_low <= shape && shape <= r.parameters[0].ci95_high) ++covered_shape;
    if (r.parameters[1].ci95_low <= rate && rate <= r.parameters[1].ci95_high) ++covered_rate;
  }
  std::printf("[ COVERAGE ] gamma likelihood k %.3f rate %.3f\n",
              covered_shape / static_cast<double>(kRepetitions),
              covered_rate / static_cast<double>(kRepetitions));
  EXPECT_EQ(converged, kRepetitions);
  EXPECT_GE(covered_shape, 274);
  EXPECT_LE(covered_shape, 296);
  EXPECT_GE(covered_rate, 274);
  EXPECT_LE(covered_rate, 296);
}

}  // namespace
}  // namespace gcm::fitting
