#include "gcm/fitting/power_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common.hpp"

namespace gcm::fitting {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// x_c grid: gaps below min x, geometric from kSmallestGap to kLargestGap times the x span.
// The paper's rho_c sits 0.01-0.03 spans below the first post-jamming frame.
constexpr int kGapNodes = 21;
constexpr double kSmallestGap = 1e-4;
constexpr double kLargestGap = 2.0;
// Exponent grid, logarithmic: covers the paper's 1/5 (alpha_PP), 1/2 (Z), 1.5-2.5 (pressure).
constexpr int kExponentNodes = 41;
constexpr double kSmallestExponent = 0.02;
constexpr double kLargestExponent = 20.0;
// Coarser grid per exponent when both terms of the two-term law are free (pairs b < c).
constexpr int kPairNodes = 25;
constexpr double kSmallestPairExponent = 0.05;
constexpr double kLargestPairExponent = 10.0;
// Two exponents closer than this ratio make the two columns nearly collinear.
constexpr double kDistinctExponents = 1.05;

std::vector<double> geometric(double low, double high, int count) {
  std::vector<double> nodes(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    nodes[static_cast<std::size_t>(i)] =
        low * std::pow(high / low, static_cast<double>(i) / static_cast<double>(count - 1));
  }
  return nodes;
}

struct Data {
  std::vector<double> x, y, w;
  double x_min = kInfinity, x_max = -kInfinity;
  bool ok = false;
};

Data prepare(std::span<const double> x, std::span<const double> y, std::span<const double> sigma) {
  Data data;
  if (x.size() != y.size() || (!sigma.empty() && sigma.size() != x.size()) || x.size() < 2) {
    return data;
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = sigma.empty() ? 1.0 : 1.0 / sigma[i];
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(w) || !(w > 0.0)) {
      return data;
    }
    data.x.push_back(x[i]);
    data.y.push_back(y[i]);
    data.w.push_back(w);
    data.x_min = std::min(data.x_min, x[i]);
    data.x_max = std::max(data.x_max, x[i]);
  }
  data.ok = data.x_max > data.x_min;
  return data;
}

std::vector<double> shift_candidates(const Data& data, std::optional<double> held) {
  if (held) return {*held};
  std::vector<double> candidates;
  const double span = data.x_max - data.x_min;
  for (double gap : geometric(kSmallestGap, kLargestGap, kGapNodes)) {
    candidates.push_back(data.x_min - gap * span);
  }
  return candidates;
}

// Weighted linear least squares target ~ a * u (one column, v == nullptr) or a * u + b * v,
// by the normal equations: the guess only ranks grid nodes, so their conditioning is good
// enough, and the closed form keeps the scan over hundreds of nodes cheap (raw pointers:
// this loop dominates the guess even in unoptimised builds). Returns the residual sum of
// squares, +inf when the columns are (numerically) dependent.
double linear_fit(std::size_t n, const double* u, const double* v, const double* target,
                  const double* w, double& a, double& b) {
  double suu = 0.0, suv = 0.0, svv = 0.0, sut = 0.0, svt = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w2 = w[i] * w[i];
    suu += w2 * u[i] * u[i];
    sut += w2 * u[i] * target[i];
    if (v != nullptr) {
      suv += w2 * u[i] * v[i];
      svv += w2 * v[i] * v[i];
      svt += w2 * v[i] * target[i];
    }
  }
  if (!(suu > 0.0) || !std::isfinite(suu)) return kInfinity;
  double rss = 0.0;
  if (v != nullptr) {
    const double det = suu * svv - suv * suv;
    if (!(det > 1e-12 * suu * svv) || !std::isfinite(det)) return kInfinity;
    a = (sut * svv - svt * suv) / det;
    b = (svt * suu - sut * suv) / det;
    // From the residuals: the shortcut t.t - a u.t - b v.t cancels badly for good fits.
    for (std::size_t i = 0; i < n; ++i) {
      const double r = (a * u[i] + b * v[i] - target[i]) * w[i];
      rss += r * r;
    }
  } else {
    a = sut / suu;
    b = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = (a * u[i] - target[i]) * w[i];
      rss += r * r;
    }
  }
  return std::isfinite(rss) ? rss : kInfinity;
}

// t[i] = exp(e * log_gap[i]) = (x_i - x_c)^e.
void powers(std::size_t n, const double* log_gap, double e, double* t) {
  for (std::size_t i = 0; i < n; ++i) t[i] = std::exp(e * log_gap[i]);
}

double power(double base, double exponent) {
  return std::pow(base, exponent);
}

}  // namespace

LogLogLine log_log_regression(std::span<const double> x, std::span<const double> y, double x_c,
                              double y_c) {
  LogLogLine line;
  if (x.size() != y.size()) return line;
  int positive = 0, negative = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > x_c)) continue;
    if (y[i] > y_c) ++positive;
    if (y[i] < y_c) ++negative;
  }
  const double sign = positive >= negative ? 1.0 : -1.0;
  double su = 0.0, sv = 0.0, suu = 0.0, suv = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > x_c) || !(sign * (y[i] - y_c) > 0.0)) continue;
    const double u = std::log(x[i] - x_c);
    const double v = std::log(sign * (y[i] - y_c));
    if (!std::isfinite(u) || !std::isfinite(v)) continue;
    su += u;
    sv += v;
    suu += u * u;
    suv += u * v;
    ++count;
  }
  line.points = count;
  if (count < 2) return line;
  const double mean_u = su / count, mean_v = sv / count;
  const double sxx = suu - count * mean_u * mean_u;
  if (!(sxx > 0.0)) return line;
  line.exponent = (suv - count * mean_u * mean_v) / sxx;
  line.amplitude = sign * std::exp(mean_v - line.exponent * mean_u);
  line.ok = std::isfinite(line.exponent) && std::isfinite(line.amplitude);
  return line;
}

Model shifted_power_law_model(const ShiftedPowerLawNames& names) {
  Model model;
  model.parameter_names = {names.shift, names.offset, names.amplitude, names.exponent};
  model.value = [](double x, std::span<const double> p) {
    const double d = x - p[0];
    if (!(d > 0.0)) return kNaN;
    return p[1] + p[2] * power(d, p[3]);
  };
  model.gradient = [](double x, std::span<const double> p, std::span<double> g) {
    const double d = x - p[0];
    if (!(d > 0.0)) {
      std::fill(g.begin(), g.end(), kNaN);
      return;
    }
    const double t = power(d, p[3]);
    g[0] = -p[2] * p[3] * t / d;
    g[1] = 1.0;
    g[2] = t;
    g[3] = p[2] * t * std::log(d);
  };
  model.formula = "y - " + names.offset + " = " + names.amplitude + " (x - " + names.shift + ")^" +
                  names.exponent;
  return model;
}

std::vector<double> shifted_power_law_guess(const ShiftedPowerLawProblem& problem) {
  const Data data = prepare(problem.x, problem.y, problem.sigma);
  if (!data.ok) return {};
  if (problem.shift && !(*problem.shift < data.x_min)) return {};
  const std::size_t n = data.x.size();
  const std::vector<double> exponents =
      geometric(kSmallestExponent, kLargestExponent, kExponentNodes);
  const std::vector<double> ones(n, 1.0);
  std::vector<double> target = data.y;
  if (problem.offset) {
    for (double& value : target) value -= *problem.offset;
  }

  double best = kInfinity;
  std::vector<double> guess;
  std::vector<double> log_gap(n), t(n);
  for (double x_c : shift_candidates(data, problem.shift)) {
    for (std::size_t i = 0; i < n; ++i) log_gap[i] = std::log(data.x[i] - x_c);
    for (double b : exponents) {
      powers(n, log_gap.data(), b, t.data());
      double a = 0.0, c = 0.0;
      // Offset held: target = A t. Free: target = A t + y_c 1.
      const double rss = linear_fit(n, t.data(), problem.offset ? nullptr : ones.data(),
                                    target.data(), data.w.data(), a, c);
      if (rss < best) {
        best = rss;
        guess = {x_c, problem.offset ? *problem.offset : c, a, b};
      }
    }
    if (problem.offset) {
      // With the offset known, the law is a straight line in log-log coordinates.
      const LogLogLine line = log_log_regression(data.x, data.y, x_c, *problem.offset);
      if (line.ok) {
        double rss = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const double r =
              (line.amplitude * std::exp(line.exponent * log_gap[i]) - target[i]) * data.w[i];
          rss += r * r;
        }
        if (rss < best) {
          best = rss;
          guess = {x_c, *problem.offset, line.amplitude, line.exponent};
        }
      }
    }
  }
  return guess;
}

FitResult fit_shifted_power_law(const ShiftedPowerLawProblem& problem,
                                const LeastSquaresOptions& options) {
  LeastSquaresProblem lsq{.model = shifted_power_law_model(problem.names),
                          .x = problem.x,
                          .y = problem.y,
                          .sigma = problem.sigma,
                          .initial = shifted_power_law_guess(problem)};
  if (problem.shift) lsq.fixed.push_back(problem.names.shift);
  if (problem.offset) lsq.fixed.push_back(problem.names.offset);
  if (problem.shift && std::any_of(problem.x.begin(), problem.x.end(),
                                   [&](double x) { return !(x > *problem.shift); })) {
    FitResult result = detail::failed_result(FitStatus::invalid_input,
                                             "the held " + problem.names.shift +
                                                 " must lie below every x (the law needs x > " +
                                                 problem.names.shift + ")",
                                             lsq.model.parameter_names, nullptr);
    result.model = lsq.model.formula;
    result.points = static_cast<int>(problem.x.size());
    return result;
  }
  if (lsq.initial.empty()) {
    // No guess: bad or too little data. Let the engine name the problem with a neutral
    // start (it checks sizes, finiteness and the point count before using the start).
    lsq.initial = {problem.shift.value_or(0.0), problem.offset.value_or(0.0), 1.0, 1.0};
  }
  return fit_least_squares(lsq, options);
}

Model two_term_power_law_model(const TwoTermPowerLawNames& names) {
  Model model;
  model.parameter_names = {names.shift, names.amplitude, names.exponent, names.second_amplitude,
                           names.second_exponent};
  model.value = [](double x, std::span<const double> p) {
    const double d = x - p[0];
    if (!(d > 0.0)) return kNaN;
    return p[1] * power(d, p[2]) + p[3] * power(d, p[4]);
  };
  model.gradient = [](double x, std::span<const double> p, std::span<double> g) {
    const double d = x - p[0];
    if (!(d > 0.0)) {
      std::fill(g.begin(), g.end(), kNaN);
      return;
    }
    const double t = power(d, p[2]), s = power(d, p[4]), log_d = std::log(d);
    g[0] = -(p[1] * p[2] * t + p[3] * p[4] * s) / d;
    g[1] = t;
    g[2] = p[1] * t * log_d;
    g[3] = s;
    g[4] = p[3] * s * log_d;
  };
  model.formula = "y = " + names.amplitude + " (x - " + names.shift + ")^" + names.exponent +
                  " + " + names.second_amplitude + " (x - " + names.shift + ")^" +
                  names.second_exponent;
  return model;
}

std::vector<double> two_term_power_law_guess(const TwoTermPowerLawProblem& problem) {
  const Data data = prepare(problem.x, problem.y, problem.sigma);
  if (!data.ok) return {};
  if (problem.shift && !(*problem.shift < data.x_min)) return {};
  const std::size_t n = data.x.size();
  const bool amplitude_held = problem.amplitude.has_value();
  const bool exponent_held = problem.exponent.has_value();
  const bool both_free = !amplitude_held && !exponent_held;
  const std::vector<double> first_exponents =
      exponent_held ? std::vector<double>{*problem.exponent}
                    : geometric(kSmallestPairExponent, kLargestPairExponent, kPairNodes);
  const std::vector<double> second_exponents =
      both_free ? geometric(kSmallestPairExponent, kLargestPairExponent, kPairNodes)
                : geometric(kSmallestExponent, kLargestExponent, kExponentNodes);

  double best = kInfinity;
  std::vector<double> guess;
  std::vector<double> log_gap(n), target(n);
  // (x - x_c)^e for every grid exponent, computed once per x_c and reused by all pairs.
  std::vector<std::vector<double>> first(first_exponents.size(), std::vector<double>(n));
  std::vector<std::vector<double>> second(second_exponents.size(), std::vector<double>(n));
  for (double x_c : shift_candidates(data, problem.shift)) {
    for (std::size_t i = 0; i < n; ++i) log_gap[i] = std::log(data.x[i] - x_c);
    for (std::size_t e = 0; e < first_exponents.size(); ++e) {
      powers(n, log_gap.data(), first_exponents[e], first[e].data());
    }
    for (std::size_t e = 0; e < second_exponents.size(); ++e) {
      powers(n, log_gap.data(), second_exponents[e], second[e].data());
    }
    for (std::size_t eb = 0; eb < first_exponents.size(); ++eb) {
      const double b = first_exponents[eb];
      if (amplitude_held) {
        for (std::size_t i = 0; i < n; ++i)
          target[i] = data.y[i] - *problem.amplitude * first[eb][i];
      }
      for (std::size_t ec = 0; ec < second_exponents.size(); ++ec) {
        const double c = second_exponents[ec];
        if (both_free ? c < kDistinctExponents * b
                      : std::max(b, c) < kDistinctExponents * std::min(b, c)) {
          continue;
        }
        double a = 0.0, second_amplitude = 0.0;
        if (amplitude_held) {
          const double rss = linear_fit(n, second[ec].data(), nullptr, target.data(), data.w.data(),
                                        second_amplitude, a);
          if (rss < best) {
            best = rss;
            guess = {x_c, *problem.amplitude, b, second_amplitude, c};
          }
        } else {
          const double rss = linear_fit(n, first[eb].data(), second[ec].data(), data.y.data(),
                                        data.w.data(), a, second_amplitude);
          if (rss < best) {
            best = rss;
            guess = {x_c, a, b, second_amplitude, c};
          }
        }
      }
      if (amplitude_held) {
        // The first term known: the remainder is a pure power law, linear in log-log.
        const LogLogLine line = log_log_regression(data.x, target, x_c, 0.0);
        if (line.ok) {
          double rss = 0.0;
          for (std::size_t i = 0; i < n; ++i) {
            const double r =
                (line.amplitude * std::exp(line.exponent * log_gap[i]) - target[i]) * data.w[i];
            rss += r * r;
          }
          if (rss < best) {
            best = rss;
            guess = {x_c, *problem.amplitude, b, line.amplitude, line.exponent};
          }
        }
      }
    }
  }
  return guess;
}

FitResult fit_two_term_power_law(const TwoTermPowerLawProblem& problem,
                                 const LeastSquaresOptions& options) {
  LeastSquaresProblem lsq{.model = two_term_power_law_model(problem.names),
                          .x = problem.x,
                          .y = problem.y,
                          .sigma = problem.sigma,
                          .initial = two_term_power_law_guess(problem)};
  if (problem.shift) lsq.fixed.push_back(problem.names.shift);
  if (problem.amplitude) lsq.fixed.push_back(problem.names.amplitude);
  if (problem.exponent) lsq.fixed.push_back(problem.names.exponent);
  if (problem.shift && std::any_of(problem.x.begin(), problem.x.end(),
                                   [&](double x) { return !(x > *problem.shift); })) {
    FitResult result = detail::failed_result(FitStatus::invalid_input,
                                             "the held " + problem.names.shift +
                                                 " must lie below every x (the law needs x > " +
                                                 problem.names.shift + ")",
                                             lsq.model.parameter_names, nullptr);
    result.model = lsq.model.formula;
    result.points = static_cast<int>(problem.x.size());
    return result;
  }
  if (lsq.initial.empty()) {
    lsq.initial = {problem.shift.value_or(0.0), problem.amplitude.value_or(1.0),
                   problem.exponent.value_or(1.0), 1.0, 2.0};
  }
  return fit_least_squares(lsq, options);
}

}  // namespace gcm::fitting
