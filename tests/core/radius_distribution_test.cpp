// Radius distributions (gcm/core/radius_distribution.hpp): the normal CDF and its inverse, the
// closed-form moments against quadrature of densities written out here, the inverse
// CDF against bisection on those densities' CDFs, and validation messages.
#include "gcm/core/radius_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "gcm/core/error.hpp"

namespace gcm {
namespace {

constexpr double kR = 1.25e-4;  // m
// Composite Simpson on the densities below (smooth on [min, max]): far below this.
constexpr double kQuadratureTol = 1e-10;

RadiusDistribution uniform(double min, double max) {
  RadiusDistribution d;
  d.type = RadiusDistributionType::uniform;
  d.min = min;
  d.max = max;
  return d;
}

RadiusDistribution normal(double mean, double std_dev, double min, double max) {
  RadiusDistribution d = uniform(min, max);
  d.type = RadiusDistributionType::normal;
  d.mean = mean;
  d.std_dev = std_dev;
  return d;
}

RadiusDistribution lognormal(double median, double sigma, double min, double max) {
  RadiusDistribution d = uniform(min, max);
  d.type = RadiusDistributionType::lognormal;
  d.median = median;
  d.sigma = sigma;
  return d;
}

// Unnormalised densities, written from the textbook definitions.
double normal_pdf(double x, double mean, double s) {
  const double z = (x - mean) / s;
  return std::exp(-0.5 * z * z);
}
double lognormal_pdf(double r, double median, double sigma) {
  const double z = std::log(r / median) / sigma;
  return std::exp(-0.5 * z * z) / r;
}

std::function<double(double)> density_of(const RadiusDistribution& d) {
  switch (d.type) {
    case RadiusDistributionType::uniform:
      return [](double) { return 1.0; };
    case RadiusDistributionType::normal:
      return [d](double x) { return normal_pdf(x, d.mean, d.std_dev); };
    case RadiusDistributionType::lognormal:
      return [d](double r) { return lognormal_pdf(r, d.median, d.sigma); };
    default:
      return nullptr;
  }
}

// integral of f over [a, b], composite Simpson with n (even) panels.
double simpson(const std::function<double(double)>& f, double a, double b, int n = 20000) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int k = 1; k < n; ++k) sum += (k % 2 == 1 ? 4.0 : 2.0) * f(a + k * h);
  return sum * h / 3.0;
}

// E[R^k] by quadrature of the density.
double quadrature_moment(const RadiusDistribution& d, int k) {
  const auto f = density_of(d);
  const double mass = simpson(f, d.min, d.max);
  return simpson([&](double r) { return std::pow(r, k) * f(r); }, d.min, d.max) / mass;
}

std::vector<RadiusDistribution> continuous_cases() {
  return {
      uniform(0.8 * kR, 1.2 * kR),
      uniform(0.1 * kR, 3.0 * kR),
      normal(kR, 0.1 * kR, 0.7 * kR, 1.3 * kR),  // lightly truncated
      normal(kR, 0.3 * kR, 0.9 * kR, 1.6 * kR),  // asymmetric truncation
      normal(kR, 0.2 * kR, 1.5 * kR, 1.8 * kR),  // upper tail only (reflected)
      normal(kR, 0.2 * kR, 0.3 * kR, 0.6 * kR),  // lower tail only
      lognormal(kR, 0.2, 0.5 * kR, 2.0 * kR),    // the reference polydisperse law
      lognormal(kR, 0.5, 0.3 * kR, 1.1 * kR),    // wide, cut above the median
      lognormal(kR, 0.1, 1.25 * kR, 1.5 * kR),   // far upper tail
  };
}

// ---- the standard normal ----------------------------------------------------------

TEST(StandardNormal, QuantileKnownValues) {
  // Reference values from 40-digit arithmetic (mpmath).
  EXPECT_EQ(standard_normal_quantile(0.5), 0.0);
  EXPECT_NEAR(standard_normal_quantile(0.975), 1.959963984540054, 1e-15);
  EXPECT_NEAR(standard_normal_quantile(0.025), -1.959963984540054, 1e-15);
  EXPECT_NEAR(standard_normal_quantile(0.8413447460685429), 1.0, 1e-15);
  EXPECT_NEAR(standard_normal_quantile(1e-10), -6.361340902404056, 1e-14);
  EXPECT_NEAR(standard_normal_quantile(1e-300), -37.04709629936120, 1e-12);
  EXPECT_EQ(standard_normal_quantile(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(standard_normal_quantile(1.0), std::numeric_limits<double>::infinity());
}

// Phi(Phi^-1(p)) = p over 300 decades of the lower tail and the upper half: every
// branch of AS 241 and every coefficient is exercised. An error of one ulp in x moves
// Phi(x) by about x^2 ulps relative, so the bound is a few (1 + x^2) ulps.
TEST(StandardNormal, QuantileInvertsTheCdf) {
  double worst = 0.0;
  for (double e = -300.0; e <= -0.31; e += 0.01) {
    const double p = std::pow(10.0, e);
    const double x = standard_normal_quantile(p);
    const double back = standard_normal_cdf(x);
    worst = std::max(worst, std::abs(back - p) / p / (1.0 + x * x));
  }
  EXPECT_LT(worst, 8.0 * std::numeric_limits<double>::epsilon());
  for (double p = 0.5; p < 1.0 - 1e-6; p += 0.001) {
    EXPECT_NEAR(standard_normal_cdf(standard_normal_quantile(p)), p, 4e-16) << p;
  }
  EXPECT_NEAR(standard_normal_cdf(-1.0), 0.15865525393145705, 1e-16);
}

// ---- moments and quantiles ----------------------------------------------------------

TEST(RadiusDistribution, MomentsMatchQuadratureOfTheDensity) {
  for (const RadiusDistribution& d : continuous_cases()) {
    SCOPED_TRACE(d.describe());
    ASSERT_EQ(d.validate(), "");
    for (int k = 1; k <= 4; ++k) {
      const double expected = quadrature_moment(d, k);
      EXPECT_NEAR(d.moment(k), expected, kQuadratureTol * expected) << "k = " << k;
    }
    const double m1 = quadrature_moment(d, 1);
    const double var = quadrature_moment(d, 2) - m1 * m1;
    EXPECT_NEAR(d.mean_radius(), m1, kQuadratureTol * m1);
    EXPECT_NEAR(d.variance(), var, 1e-7 * var);  // the quadrature loses digits to cancellation
  }
}

TEST(RadiusDistribution, QuantileInvertsTheCdfOfTheDensity) {
  for (const RadiusDistribution& d : continuous_cases()) {
    SCOPED_TRACE(d.describe());
    const auto f = density_of(d);
    const double mass = simpson(f, d.min, d.max);
    double previous = 0.0;
    for (const double u : {1e-12, 1e-6, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 1 - 1e-6}) {
      const double r = d.quantile(u);
      EXPECT_GE(r, d.min);
      EXPECT_LE(r, d.max);
      EXPECT_GT(r, previous);  // increasing
      previous = r;
      const double cdf = simpson(f, d.min, r, 4000) / mass;
      EXPECT_NEAR(cdf, u, 1e-9) << "u = " << u;
    }
    EXPECT_NEAR(d.quantile(1e-300), d.min, 1e-12 * d.min);
    EXPECT_NEAR(d.quantile(1.0 - 0x1.0p-53), d.max, 1e-6 * d.max);
  }
}

TEST(RadiusDistribution, TableMomentsAndQuantile) {
  RadiusDistribution d;
  d.type = RadiusDistributionType::table;
  d.table = {{.radius = 2.0 * kR, .fraction = 0.25}, {.radius = kR, .fraction = 0.75}};
  ASSERT_EQ(d.validate(), "");
  EXPECT_DOUBLE_EQ(d.mean_radius(), 1.25 * kR);
  EXPECT_DOUBLE_EQ(d.variance(), 0.1875 * kR * kR);
  EXPECT_DOUBLE_EQ(d.moment(3), (0.25 * 8.0 + 0.75) * kR * kR * kR);
  EXPECT_EQ(d.smallest(), kR);
  EXPECT_EQ(d.largest(), 2.0 * kR);
  EXPECT_EQ(d.quantile(0.7), kR);  // radii in increasing order: kR up to 0.75
  EXPECT_EQ(d.quantile(0.8), 2.0 * kR);
}

TEST(RadiusDistribution, MonodisperseIsOneRadius) {
  const RadiusDistribution d = RadiusDistribution::monodisperse_of(kR);
  EXPECT_EQ(d.validate(), "");
  EXPECT_EQ(d.mean_radius(), kR);
  EXPECT_EQ(d.variance(), 0.0);
  EXPECT_EQ(d.quantile(0.3), kR);
  EXPECT_EQ(d.largest(), kR);
  EXPECT_EQ(d.describe(), "monodisperse (radius 0.000125 m)");
}

// ---- validation ---------------------------------------------------------------------

// validate() starts with the field (its config key): io reports it at that JSON path.
TEST(RadiusDistribution, ValidateNamesTheField) {
  const auto starts = [](const RadiusDistribution& d, const std::string& prefix) {
    const std::string problem = d.validate();
    EXPECT_TRUE(problem.starts_with(prefix))
        << "'" << problem << "' should start with '" << prefix << "'";
  };
  starts(RadiusDistribution::monodisperse_of(0.0), "radius must be > 0");
  starts(RadiusDistribution::monodisperse_of(std::nan("")), "radius must be > 0");
  starts(uniform(0.0, kR), "min must be a finite number > 0");
  starts(uniform(-kR, kR), "min must be");
  starts(uniform(kR, kR), "max must be > min");
  starts(uniform(kR, std::numeric_limits<double>::infinity()), "max must be a finite number");
  starts(normal(kR, 0.0, 0.5 * kR, 2 * kR), "std_dev must be");
  starts(normal(std::nan(""), kR, 0.5 * kR, 2 * kR), "mean must be");
  starts(lognormal(0.0, 0.2, 0.5 * kR, 2 * kR), "median must be");
  starts(lognormal(kR, -0.2, 0.5 * kR, 2 * kR), "sigma must be");
  // A unit slip: mean in mm, bounds in m.
  starts(normal(0.125, 0.01, 0.5 * kR, 2 * kR), "[min, max] = [");
  starts(lognormal(0.125, 0.2, 0.5 * kR, 2 * kR), "[min, max] = [");
  EXPECT_NE(normal(0.125, 0.01, 0.5 * kR, 2 * kR).validate().find("check the units"),
            std::string::npos);

  RadiusDistribution table;
  table.type = RadiusDistributionType::table;
  starts(table, "table must list at least one radius");
  table.table = {{.radius = kR, .fraction = 0.5}, {.radius = 2 * kR, .fraction = 0.4}};
  starts(table, "table fractions must sum to 1");
  table.table[1] = {.radius = kR, .fraction = 0.5};
  starts(table, "table[1].radius repeats table[0].radius");
  table.table[1] = {.radius = 0.0, .fraction = 0.5};
  starts(table, "table[1].radius must be");
  table.table[1] = {.radius = 2 * kR, .fraction = 0.0};
  starts(table, "table[1].fraction must be in (0, 1]");
  table.table[1] = {.radius = 2 * kR, .fraction = 0.5 + 2e-9};
  starts(table, "table fractions must sum to 1");
  table.table[1] = {.radius = 2 * kR, .fraction = 0.5 + 5e-10};
  EXPECT_EQ(table.validate(), "");
}

TEST(RadiusDistribution, NamesRoundTripAndUnknownNamesAreRejected) {
  for (const auto type : {RadiusDistributionType::monodisperse, RadiusDistributionType::uniform,
                          RadiusDistributionType::normal, RadiusDistributionType::lognormal,
                          RadiusDistributionType::table}) {
    EXPECT_EQ(radius_distribution_from_string(to_string(type)), type);
  }
  try {
    radius_distribution_from_string("log-normal");
    FAIL() << "accepted 'log-normal'";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("allowed: monodisperse, uniform, normal, lognormal"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(radius_distribution_from_string("Normal"), InputError);
}

}  // namespace
}  // namespace gcm
