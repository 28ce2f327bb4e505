// The least-squares engine beyond NIST: statuses for bad input and hopeless starts,
// weights and covariance scaling against closed-form linear regression, held
// parameters, the Student t intervals and the derived statistics.
#include "gcm/fitting/least_squares.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "test_util.hpp"

namespace gcm::fitting {
namespace {

// Closed-form comparisons: the engine converges to the cosine test 1e-10, which puts
// the parameters within ~1e-10 relative of the exact optimum for these well-conditioned
// problems; 1e-8 leaves two digits of margin.
constexpr double kClosedFormTolerance = 1e-8;

Model line_model() {
  return {.parameter_names = {"a", "b"},
          .value = [](double x, std::span<const double> p) { return p[0] + p[1] * x; },
          .gradient =
              [](double x, std::span<const double>, std::span<double> g) {
                g[0] = 1.0;
                g[1] = x;
              },
          .formula = "y = a + b x"};
}

Model misra1a_model() {
  return {.parameter_names = {"b1", "b2"}, .value = [](double x, std::span<const double> b) {
            return b[0] * (1.0 - std::exp(-b[1] * x));
          }};
}

const std::vector<double> kMisraX = {77.6,  114.9, 141.1, 190.8, 239.9, 289.0, 332.8,
                                     378.4, 434.8, 477.3, 536.8, 593.1, 689.1, 760.0};
const std::vector<double> kMisraY = {10.07, 14.73, 17.94, 23.93, 29.61, 35.18, 40.02,
                                     44.82, 50.76, 55.05, 61.01, 66.40, 75.47, 81.78};

const std::vector<double> kX = {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0};
const std::vector<double> kY = {1.1, 2.9, 5.2, 7.1, 8.8, 11.2, 13.1, 14.8, 17.2, 18.9, 21.1, 23.0};
const std::vector<double> kSigma = {0.1, 0.2, 0.1, 0.3, 0.2, 0.1, 0.2, 0.3, 0.1, 0.2, 0.1, 0.2};

TEST(LeastSquares, TooFewPointsIsAStatusWithNaNValues) {
  const std::vector<double> x = {1.0, 2.0}, y = {1.0, 3.0};
  const FitResult r =
      fit_least_squares({.model = line_model(), .x = x, .y = y, .initial = {0.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::too_few_points);
  ASSERT_EQ(r.parameters.size(), 2u);
  EXPECT_TRUE(std::isnan(r.parameters[0].value));
  EXPECT_TRUE(std::isnan(r.parameters[1].std_error));
  EXPECT_TRUE(std::isnan(r.r2));
  // Holding one parameter leaves dof = 1: now it fits.
  const FitResult held = fit_least_squares(
      {.model = line_model(), .x = x, .y = y, .initial = {0.0, 1.0}, .fixed = {"a"}});
  EXPECT_EQ(held.status, FitStatus::converged) << held.brief_report();
  EXPECT_EQ(held.dof, 1);
  // argmin (1 - b)^2 + (3 - 2b)^2; the damped LM step stops at the cosine test 1e-10.
  EXPECT_NEAR(held.value("b"), 7.0 / 5.0, 1e-9);
}

TEST(LeastSquares, InvalidInputIsAStatusNamingTheProblem) {
  const Model model = line_model();
  std::vector<double> y = kY;
  y[3] = std::nan("");
  FitResult r = fit_least_squares({.model = model, .x = kX, .y = y, .initial = {0.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_NE(r.message.find("point 3"), std::string::npos) << r.message;

  std::vector<double> x = kX;
  x[0] = INFINITY;
  r = fit_least_squares({.model = model, .x = x, .y = kY, .initial = {0.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);

  std::vector<double> sigma = kSigma;
  sigma[5] = 0.0;
  r = fit_least_squares({.model = model, .x = kX, .y = kY, .sigma = sigma, .initial = {0.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_NE(r.message.find("sigma"), std::string::npos);

  const std::vector<double> short_y(kY.begin(), kY.end() - 1);
  r = fit_least_squares({.model = model, .x = kX, .y = short_y, .initial = {0.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);

  r = fit_least_squares({.model = model, .x = kX, .y = kY, .initial = {0.0, 1.0}, .fixed = {"c"}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_NE(r.message.find("'c'"), std::string::npos);

  r = fit_least_squares({.model = model, .x = kX, .y = kY, .initial = {0.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);

  LeastSquaresOptions options;
  options.gradient_tolerance = -1.0;
  r = fit_least_squares({.model = model, .x = kX, .y = kY, .initial = {0.0, 1.0}}, options);
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_NE(r.message.find("gradient_tolerance"), std::string::npos) << r.message;
}

TEST(LeastSquares, OptionsValidateNamesTheField) {
  EXPECT_EQ(LeastSquaresOptions{}.validate(), "");
  LeastSquaresOptions options;
  options.max_iterations = 0;
  EXPECT_NE(options.validate().find("max_iterations"), std::string::npos);
  options = {};
  options.roundoff_tolerance = 1e-12;  // below gradient_tolerance
  EXPECT_NE(options.validate().find("roundoff_tolerance"), std::string::npos);
  options = {};
  options.rank_tolerance = 0.5;
  EXPECT_NE(options.validate().find("rank_tolerance"), std::string::npos);
}

TEST(LeastSquares, HopelessStartsAreNoConvergence) {
  // The model overflows at the start (exp(+10 x) with x up to 760): nothing to iterate on.
  FitResult r = fit_least_squares(
      {.model = misra1a_model(), .x = kMisraX, .y = kMisraY, .initial = {500.0, -10.0}});
  EXPECT_EQ(r.status, FitStatus::no_convergence);
  EXPECT_NE(r.message.find("not finite at the initial"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isnan(r.value("b1")));

  // NIST MGH09 from start 1 needs ~70 iterations: 5 are not enough, and the result must
  // say so rather than return the half-way point.
  const std::vector<double> x = {4.0,   2.0, 1.0,    0.5,    0.25,  0.167,
                                 0.125, 0.1, 0.0833, 0.0714, 0.0625};
  const std::vector<double> y = {0.1957, 0.1947, 0.1735, 0.16,   0.0844, 0.0627,
                                 0.0456, 0.0342, 0.0323, 0.0235, 0.0246};
  const Model mgh09{.parameter_names = {"b1", "b2", "b3", "b4"},
                    .value = [](double t, std::span<const double> b) {
                      return b[0] * (t * t + t * b[1]) / (t * t + t * b[2] + b[3]);
                    }};
  LeastSquaresOptions options;
  options.max_iterations = 5;
  r = fit_least_squares({.model = mgh09, .x = x, .y = y, .initial = {25.0, 39.0, 41.5, 39.0}},
                        options);
  EXPECT_EQ(r.status, FitStatus::no_convergence);
  EXPECT_NE(r.message.find("max_iterations"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isnan(r.value("b3")));
  EXPECT_EQ(r.covariance.size(), 0);
}

TEST(LeastSquares, UnidentifiableParametersAreSingular) {
  // y = a b x: only the product is determined.
  const Model product{.parameter_names = {"a", "b"},
                      .value = [](double x, std::span<const double> p) { return p[0] * p[1] * x; }};
  const FitResult r =
      fit_least_squares({.model = product, .x = kX, .y = kY, .initial = {1.0, 1.0}});
  EXPECT_EQ(r.status, FitStatus::singular) << r.brief_report();
  EXPECT_TRUE(std::isfinite(r.value("a")));
  EXPECT_TRUE(std::isnan(r.parameters[0].std_error));
  // The product is still the least-squares slope through the origin.
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < kX.size(); ++i) {
    sxy += kX[i] * kY[i];
    sxx += kX[i] * kX[i];
  }
  EXPECT_NEAR(r.value("a") * r.value("b"), sxy / sxx, 1e-8);
}

// Weighted straight line: the exact answer is (X^T W X)^-1 X^T W y, covariance
// (X^T W X)^-1 with absolute sigmas, times chi2/dof otherwise.
TEST(LeastSquares, WeightsAndCovarianceMatchClosedForm) {
  const auto n = static_cast<Eigen::Index>(kX.size());
  Eigen::MatrixXd design(n, 2);
  Eigen::VectorXd target(n), weight(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    design(i, 0) = 1.0;
    design(i, 1) = kX[static_cast<std::size_t>(i)];
    target(i) = kY[static_cast<std::size_t>(i)];
    weight(i) = 1.0 / (kSigma[static_cast<std::size_t>(i)] * kSigma[static_cast<std::size_t>(i)]);
  }
  const Eigen::MatrixXd normal = design.transpose() * weight.asDiagonal() * design;
  const Eigen::VectorXd exact =
      normal.ldlt().solve(design.transpose() * weight.asDiagonal() * target);
  const Eigen::MatrixXd exact_covariance = normal.inverse();
  const Eigen::VectorXd residual = design * exact - target;
  const double chi2 = residual.dot(weight.asDiagonal() * residual);

  LeastSquaresOptions options;
  options.absolute_sigma = true;
  const FitResult absolute = fit_least_squares(
      {.model = line_model(), .x = kX, .y = kY, .sigma = kSigma, .initial = {0.0, 0.0}}, options);
  ASSERT_EQ(absolute.status, FitStatus::converged) << absolute.brief_report();
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(absolute.parameters[static_cast<std::size_t>(j)].value, exact(j),
                kClosedFormTolerance * std::abs(exact(j)));
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(absolute.covariance(j, k), exact_covariance(j, k),
                  kClosedFormTolerance * std::abs(exact_covariance(j, k)));
    }
  }
  EXPECT_NEAR(absolute.chi2, chi2, kClosedFormTolerance * chi2);
  // Known sigmas: ln L = -n/2 ln(2 pi) - sum ln sigma - chi2/2, AIC = 2k - 2 ln L.
  double sum_log_sigma = 0.0;
  for (double s : kSigma) sum_log_sigma += std::log(s);
  const double log_l =
      -0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi) - sum_log_sigma - 0.5 * chi2;
  EXPECT_NEAR(absolute.log_likelihood, log_l, 1e-9 * std::abs(log_l));
  EXPECT_NEAR(absolute.aic, 4.0 - 2.0 * log_l, 1e-9 * std::abs(log_l));

  const FitResult relative = fit_least_squares(
      {.model = line_model(), .x = kX, .y = kY, .sigma = kSigma, .initial = {0.0, 0.0}});
  ASSERT_EQ(relative.status, FitStatus::converged);
  const double scale = chi2 / static_cast<double>(n - 2);
  EXPECT_NEAR(relative.reduced_chi2, scale, kClosedFormTolerance * scale);
  EXPECT_NEAR(relative.covariance(1, 1), exact_covariance(1, 1) * scale,
              kClosedFormTolerance * exact_covariance(1, 1) * scale);
}

// Unweighted line: r2, t intervals, ci95_percent and AIC from their definitions.
TEST(LeastSquares, IntervalsUseStudentTOnTheResidualDof) {
  const FitResult r =
      fit_least_squares({.model = line_model(), .x = kX, .y = kY, .initial = {0.0, 0.0}});
  ASSERT_EQ(r.status, FitStatus::converged);
  EXPECT_EQ(r.dof, 10);
  EXPECT_EQ(r.interval, IntervalQuantile::student_t);
  // t_{0.975, 10} = 2.228138851986 (tables; R qt(0.975, 10)).
  EXPECT_NEAR(r.quantile, 2.228138851986, 1e-10);
  const ParameterEstimate& b = *r.find("b");
  EXPECT_NEAR(b.ci95_high - b.value, r.quantile * b.std_error, 1e-12);
  EXPECT_NEAR(b.value - b.ci95_low, r.quantile * b.std_error, 1e-12);
  EXPECT_NEAR(b.ci95_percent, r.quantile * b.std_error / std::abs(b.value) * 100.0, 1e-12);

  double mean = 0.0;
  for (double v : kY) mean += v;
  mean /= static_cast<double>(kY.size());
  double total = 0.0;
  for (double v : kY) total += (v - mean) * (v - mean);
  EXPECT_NEAR(r.r2, 1.0 - r.chi2 / total, 1e-14);
  const double n = static_cast<double>(kX.size());
  // Error scale estimated: ln L = -n/2 (ln(2 pi chi2/n) + 1), k' = 3.
  const double log_l = -0.5 * n * (std::log(2.0 * std::numbers::pi * r.chi2 / n) + 1.0);
  EXPECT_NEAR(r.aic, 6.0 - 2.0 * log_l, 1e-10);
}

TEST(LeastSquares, HeldParameterStaysAndHasZeroError) {
  // Misra1a with b1 held at its certified optimum: b2's conditional optimum is the joint one.
  const FitResult r = fit_least_squares({.model = misra1a_model(),
                                         .x = kMisraX,
                                         .y = kMisraY,
                                         .initial = {2.3894212918E+02, 5e-4},
                                         .fixed = {"b1"}});
  ASSERT_EQ(r.status, FitStatus::converged) << r.brief_report();
  EXPECT_EQ(r.free_parameters, 1);
  EXPECT_EQ(r.dof, 13);
  EXPECT_TRUE(r.parameters[0].fixed);
  EXPECT_EQ(r.parameters[0].value, 2.3894212918E+02);
  EXPECT_EQ(r.parameters[0].std_error, 0.0);
  EXPECT_EQ(r.covariance(0, 0), 0.0);
  EXPECT_EQ(r.covariance(0, 1), 0.0);
  // 11 certified digits of b1 leave b2 certain to ~9; ask for 7.
  EXPECT_GE(testing_util::log_relative_error(r.value("b2"), 5.5015643181E-04), 7.0);
  // Conditional variance < marginal variance (certified sd 7.27e-6, correlation ~ -1).
  EXPECT_LT(r.parameters[1].std_error, 7.2668688436E-06);
  EXPECT_GT(r.parameters[1].std_error, 0.0);
}

TEST(LeastSquares, ModelExceptionsBecomeInvalidInput) {
  const Model throwing{.parameter_names = {"a"},
                       .value = [](double x, std::span<const double> p) -> double {
                         if (p[0] > 2.0) throw std::runtime_error("out of table");
                         return p[0] * x;
                       }};
  const FitResult r = fit_least_squares({.model = throwing, .x = kX, .y = kY, .initial = {1.0}});
  EXPECT_EQ(r.status, FitStatus::invalid_input);
  EXPECT_NE(r.message.find("out of table"), std::string::npos) << r.message;
}

TEST(FitResult, StatusStringsRoundTripAndRejectUnknown) {
  for (FitStatus s : {FitStatus::converged, FitStatus::too_few_points, FitStatus::no_convergence,
                      FitStatus::singular, FitStatus::invalid_input}) {
    EXPECT_EQ(fit_status_from_string(to_string(s)), s);
  }
  EXPECT_EQ(to_string(FitStatus::too_few_points), "too_few_points");
  EXPECT_FALSE(fit_status_from_string("Converged").has_value());
  EXPECT_FALSE(fit_status_from_string("").has_value());
  EXPECT_EQ(trust_region_method_from_string("levenberg_marquardt"),
            TrustRegionMethod::levenberg_marquardt);
  EXPECT_EQ(
      trust_region_method_from_string(to_string(TrustRegionMethod::levenberg_marquardt_geodesic)),
      TrustRegionMethod::levenberg_marquardt_geodesic);
  EXPECT_FALSE(trust_region_method_from_string("lm").has_value());
}

}  // namespace
}  // namespace gcm::fitting
