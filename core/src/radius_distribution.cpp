// Radius distributions of generated beds and the standard normal law (see
// gcm/core/radius_distribution.hpp).
#include "gcm/core/radius_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "gcm/core/error.hpp"

namespace gcm {
namespace {

/// The fractions of a radius table must sum to 1 within this (they are typed by hand;
/// the message below quotes it).
constexpr double kFractionSumTolerance = 1e-9;
/// Least probability of the untruncated law inside [min, max].
constexpr double kMinTruncatedMass = 1e-6;

bool positive(double value) {
  return std::isfinite(value) && value > 0.0;
}

double standard_normal_density(double x) {
  return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
}

// Phi(b) - Phi(a) for a <= b, from the tail that keeps it accurate.
double normal_mass(double a, double b) {
  if (a + b > 0.0) return standard_normal_cdf(-a) - standard_normal_cdf(-b);
  return standard_normal_cdf(b) - standard_normal_cdf(a);
}

// Inverse CDF of the standard normal truncated to [a, b] at u in (0, 1). The interval
// is reflected into the lower half line when it lies mostly above 0, so the CDF values
// stay small there and keep their relative precision.
double truncated_standard_normal_quantile(double a, double b, double u) {
  const bool reflect = a + b > 0.0;
  const double lo = reflect ? -b : a;
  const double hi = reflect ? -a : b;
  const double p_lo = standard_normal_cdf(lo);
  const double p_hi = standard_normal_cdf(hi);
  // Reflected, the quantile of u is minus the quantile of 1 - u.
  const double p = reflect ? p_hi - u * (p_hi - p_lo) : p_lo + u * (p_hi - p_lo);
  const double z = std::clamp(standard_normal_quantile(p), lo, hi);
  return reflect ? -z : z;
}

// Standardised truncation bounds of the normal and lognormal laws.
struct Bounds {
  double a = 0.0;
  double b = 0.0;
};

Bounds standardised(const RadiusDistribution& d) {
  if (d.type == RadiusDistributionType::normal) {
    return {(d.min - d.mean) / d.std_dev, (d.max - d.mean) / d.std_dev};
  }
  const double mu = std::log(d.median);
  return {(std::log(d.min) - mu) / d.sigma, (std::log(d.max) - mu) / d.sigma};
}

std::string validate_bounds(const RadiusDistribution& d) {
  if (!positive(d.min)) return "min must be a finite number > 0 (m)";
  if (!positive(d.max)) return "max must be a finite number > 0 (m)";
  if (!(d.min < d.max)) {
    std::ostringstream out;
    out << "max must be > min = " << d.min << " m";
    return out.str();
  }
  return {};
}

std::string validate_truncated_mass(const RadiusDistribution& d, const char* law,
                                    const char* parameters) {
  const Bounds bounds = standardised(d);
  const double mass = normal_mass(bounds.a, bounds.b);
  if (!(mass >= kMinTruncatedMass)) {
    std::ostringstream out;
    out << "[min, max] = [" << d.min << ", " << d.max << "] m holds only " << mass << " of the "
        << law << " law's probability (at least " << kMinTruncatedMass
        << " is required): check the units of " << parameters;
    return out.str();
  }
  return {};
}

}  // namespace

double standard_normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

double standard_normal_quantile(double p) {
  if (std::isnan(p)) return p;
  if (p <= 0.0) return -std::numeric_limits<double>::infinity();
  if (p >= 1.0) return std::numeric_limits<double>::infinity();
  // Wichura, M. J. (1988), Algorithm AS 241: The percentage points of the normal
  // distribution, Applied Statistics 37, 477-484 (PPND16).
  const double q = p - 0.5;
  if (std::abs(q) <= 0.425) {
    const double r = 0.180625 - q * q;
    return q *
           (((((((2.5090809287301226727e+3 * r + 3.3430575583588128105e+4) * r +
                 6.7265770927008700853e+4) *
                    r +
                4.5921953931549871457e+4) *
                   r +
               1.3731693765509461125e+4) *
                  r +
              1.9715909503065514427e+3) *
                 r +
             1.3314166789178437745e+2) *
                r +
            3.3871328727963666080e+0) /
           (((((((5.2264952788528545610e+3 * r + 2.8729085735721942674e+4) * r +
                 3.9307895800092710610e+4) *
                    r +
                2.1213794301586595867e+4) *
                   r +
               5.3941960214247511077e+3) *
                  r +
              6.8718700749205790830e+2) *
                 r +
             4.2313330701600911252e+1) *
                r +
            1.0);
  }
  double r = q < 0.0 ? p : 1.0 - p;
  r = std::sqrt(-std::log(r));
  double value = 0.0;
  if (r <= 5.0) {
    r -= 1.6;
    value = (((((((7.74545014278341407640e-4 * r + 2.27238449892691845833e-2) * r +
                  2.41780725177450611770e-1) *
                     r +
                 1.27045825245236838258e+0) *
                    r +
                3.64784832476320460504e+0) *
                   r +
               5.76949722146069140550e+0) *
                  r +
              4.63033784615654529590e+0) *
                 r +
             1.42343711074968357734e+0) /
            (((((((1.05075007164441684324e-9 * r + 5.47593808499534494600e-4) * r +
                  1.51986665636164571966e-2) *
                     r +
                 1.48103976427480074590e-1) *
                    r +
                6.89767334985100004550e-1) *
                   r +
               1.67638483018380384940e+0) *
                  r +
              2.05319162663775882187e+0) *
                 r +
             1.0);
  } else {
    r -= 5.0;
    value = (((((((2.01033439929228813265e-7 * r + 2.71155556874348757815e-5) * r +
                  1.24266094738807843860e-3) *
                     r +
                 2.65321895265761230930e-2) *
                    r +
                2.96560571828504891230e-1) *
                   r +
               1.78482653991729133580e+0) *
                  r +
              5.46378491116411436990e+0) *
                 r +
             6.65790464350110377720e+0) /
            (((((((2.04426310338993978564e-15 * r + 1.42151175831644588870e-7) * r +
                  1.84631831751005468180e-5) *
                     r +
                 7.86869131145613259100e-4) *
                    r +
                1.48753612908506148525e-2) *
                   r +
               1.36929880922735805310e-1) *
                  r +
              5.99832206555887937690e-1) *
                 r +
             1.0);
  }
  return q < 0.0 ? -value : value;
}

std::string to_string(RadiusDistributionType type) {
  switch (type) {
    case RadiusDistributionType::monodisperse:
      return "monodisperse";
    case RadiusDistributionType::uniform:
      return "uniform";
    case RadiusDistributionType::normal:
      return "normal";
    case RadiusDistributionType::lognormal:
      return "lognormal";
    case RadiusDistributionType::table:
      return "table";
  }
  return "?";
}

RadiusDistributionType radius_distribution_from_string(const std::string& name) {
  if (name == "monodisperse") return RadiusDistributionType::monodisperse;
  if (name == "uniform") return RadiusDistributionType::uniform;
  if (name == "normal") return RadiusDistributionType::normal;
  if (name == "lognormal") return RadiusDistributionType::lognormal;
  if (name == "table") return RadiusDistributionType::table;
  throw InputError("unknown radius distribution '" + name +
                   "' (allowed: monodisperse, uniform, normal, lognormal, table)");
}

RadiusDistribution RadiusDistribution::monodisperse_of(double radius) {
  RadiusDistribution d;
  d.type = RadiusDistributionType::monodisperse;
  d.radius = radius;
  return d;
}

std::string RadiusDistribution::validate() const {
  switch (type) {
    case RadiusDistributionType::monodisperse:
      if (!positive(radius)) return "radius must be > 0 (m)";
      return {};
    case RadiusDistributionType::uniform:
      return validate_bounds(*this);
    case RadiusDistributionType::normal: {
      if (!std::isfinite(mean)) return "mean must be a finite number (m)";
      if (!positive(std_dev)) return "std_dev must be a finite number > 0 (m)";
      if (std::string problem = validate_bounds(*this); !problem.empty()) return problem;
      return validate_truncated_mass(*this, "normal", "mean and std_dev");
    }
    case RadiusDistributionType::lognormal: {
      if (!positive(median)) return "median must be a finite number > 0 (m)";
      if (!positive(sigma)) return "sigma must be a finite number > 0 (standard deviation of ln R)";
      if (std::string problem = validate_bounds(*this); !problem.empty()) return problem;
      return validate_truncated_mass(*this, "lognormal", "median and sigma");
    }
    case RadiusDistributionType::table: {
      if (table.empty()) return "table must list at least one radius";
      double sum = 0.0;
      for (std::size_t k = 0; k < table.size(); ++k) {
        const std::string row = "table[" + std::to_string(k) + "]";
        if (!positive(table[k].radius)) return row + ".radius must be a finite number > 0 (m)";
        if (!(std::isfinite(table[k].fraction) && table[k].fraction > 0.0 &&
              table[k].fraction <= 1.0)) {
          return row + ".fraction must be in (0, 1]";
        }
        for (std::size_t j = 0; j < k; ++j) {
          if (table[j].radius == table[k].radius) {
            return row + ".radius repeats table[" + std::to_string(j) +
                   "].radius: list each radius once";
          }
        }
        sum += table[k].fraction;
      }
      if (std::abs(sum - 1.0) > kFractionSumTolerance) {
        std::ostringstream out;
        out.precision(12);
        out << "table fractions must sum to 1 (within 1e-9), got " << sum;
        return out.str();
      }
      return {};
    }
  }
  return "unknown distribution type";
}

double RadiusDistribution::smallest() const {
  switch (type) {
    case RadiusDistributionType::monodisperse:
      return radius;
    case RadiusDistributionType::table: {
      double r = std::numeric_limits<double>::infinity();
      for (const RadiusFraction& row : table) r = std::min(r, row.radius);
      return r;
    }
    default:
      return min;
  }
}

double RadiusDistribution::largest() const {
  switch (type) {
    case RadiusDistributionType::monodisperse:
      return radius;
    case RadiusDistributionType::table: {
      double r = 0.0;
      for (const RadiusFraction& row : table) r = std::max(r, row.radius);
      return r;
    }
    default:
      return max;
  }
}

double RadiusDistribution::moment(int k) const {
  if (k < 0) throw InputError("RadiusDistribution::moment: k must be >= 0");
  if (k == 0) return 1.0;
  switch (type) {
    case RadiusDistributionType::monodisperse:
      return std::pow(radius, k);
    case RadiusDistributionType::uniform:
      return (std::pow(max, k + 1) - std::pow(min, k + 1)) / ((k + 1) * (max - min));
    case RadiusDistributionType::normal: {
      // m_k = mean m_(k-1) + (k-1) s^2 m_(k-2) - s (b^(k-1) phi(beta) - a^(k-1) phi(alpha)) / Z,
      // by parts from (x - mean) f(x) = -s^2 f'(x); m_0 = 1, m_(-1) = 0.
      const Bounds bounds = standardised(*this);
      const double z = normal_mass(bounds.a, bounds.b);
      const double phi_a = standard_normal_density(bounds.a);
      const double phi_b = standard_normal_density(bounds.b);
      double previous = 0.0;  // m_(j-2)
      double current = 1.0;   // m_(j-1)
      for (int j = 1; j <= k; ++j) {
        const double next =
            mean * current + (j - 1) * std_dev * std_dev * previous -
            std_dev * (std::pow(max, j - 1) * phi_b - std::pow(min, j - 1) * phi_a) / z;
        previous = current;
        current = next;
      }
      return current;
    }
    case RadiusDistributionType::lognormal: {
      // E[R^k] = exp(k mu + k^2 sigma^2 / 2) Z(alpha - k sigma, beta - k sigma) / Z(alpha, beta).
      const Bounds bounds = standardised(*this);
      const double ks = k * sigma;
      return std::pow(median, k) * std::exp(0.5 * ks * ks) *
             normal_mass(bounds.a - ks, bounds.b - ks) / normal_mass(bounds.a, bounds.b);
    }
    case RadiusDistributionType::table: {
      double sum = 0.0;
      for (const RadiusFraction& row : table) sum += row.fraction * std::pow(row.radius, k);
      return sum;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double RadiusDistribution::variance() const {
  switch (type) {
    case RadiusDistributionType::monodisperse:
      return 0.0;
    case RadiusDistributionType::uniform:
      return (max - min) * (max - min) / 12.0;
    case RadiusDistributionType::normal: {
      const Bounds bounds = standardised(*this);
      const double z = normal_mass(bounds.a, bounds.b);
      const double phi_a = standard_normal_density(bounds.a);
      const double phi_b = standard_normal_density(bounds.b);
      const double shift = (phi_a - phi_b) / z;
      return std_dev * std_dev * (1.0 + (bounds.a * phi_a - bounds.b * phi_b) / z - shift * shift);
    }
    case RadiusDistributionType::table: {
      const double m = moment(1);
      double sum = 0.0;
      for (const RadiusFraction& row : table) {
        sum += row.fraction * (row.radius - m) * (row.radius - m);
      }
      return sum;
    }
    case RadiusDistributionType::lognormal:
      break;
  }
  const double m = moment(1);
  return moment(2) - m * m;
}

double RadiusDistribution::quantile(double u) const {
  double r = 0.0;
  switch (type) {
    case RadiusDistributionType::monodisperse:
      return radius;
    case RadiusDistributionType::uniform:
      r = min + u * (max - min);
      break;
    case RadiusDistributionType::normal: {
      const Bounds bounds = standardised(*this);
      r = mean + std_dev * truncated_standard_normal_quantile(bounds.a, bounds.b, u);
      break;
    }
    case RadiusDistributionType::lognormal: {
      const Bounds bounds = standardised(*this);
      r = median * std::exp(sigma * truncated_standard_normal_quantile(bounds.a, bounds.b, u));
      break;
    }
    case RadiusDistributionType::table: {
      std::vector<RadiusFraction> rows = table;
      std::sort(rows.begin(), rows.end(), [](const RadiusFraction& a, const RadiusFraction& b) {
        return a.radius < b.radius;
      });
      double cumulative = 0.0;
      for (const RadiusFraction& row : rows) {
        cumulative += row.fraction;
        if (u <= cumulative) return row.radius;
      }
      return rows.back().radius;
    }
  }
  return std::clamp(r, smallest(), largest());
}

std::string RadiusDistribution::describe() const {
  std::ostringstream out;
  out << to_string(type);
  switch (type) {
    case RadiusDistributionType::monodisperse:
      out << " (radius " << radius << " m)";
      break;
    case RadiusDistributionType::uniform:
      out << " (in [" << min << ", " << max << "] m)";
      break;
    case RadiusDistributionType::normal:
      out << " (mean " << mean << " m, std_dev " << std_dev << " m, in [" << min << ", " << max
          << "] m)";
      break;
    case RadiusDistributionType::lognormal:
      out << " (median " << median << " m, sigma " << sigma << ", in [" << min << ", " << max
          << "] m)";
      break;
    case RadiusDistributionType::table:
      out << " (" << table.size() << (table.size() == 1 ? " radius" : " radii") << " in ["
          << smallest() << ", " << largest() << "] m)";
      break;
  }
  return out.str();
}

}  // namespace gcm
