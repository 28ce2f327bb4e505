#include "gcm/analysis/distribution_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "gcm/fitting/least_squares.hpp"

namespace gcm::analysis {
namespace {

using fitting::FitResult;
using fitting::FitStatus;
using fitting::kNaN;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Box {
  std::vector<double> lower, upper;
};

Box bounds(DistributionForm form) {
  switch (form) {
    case DistributionForm::pp_force:
      return {{1.0, 0.05}, {4.0, 10.0}};
    case DistributionForm::pw_force:
      return {{0.5, 0.01}, {5.0, 50.0}};
    case DistributionForm::free_force:
      return {{0.5, 0.05, 0.01, 0.0}, {5.0, 10.0, 50.0, 5.0}};
    case DistributionForm::contact_radius:
      return {{0.5, 0.05, 0.01, 0.0}, {5.0, 10.0, 50.0, 3.0}};
  }
  throw std::logic_error("unknown distribution form");
}

// Start grid per parameter: covers exponential to Gaussian tails (alpha 1 to 2 and
// beyond), the paper's gamma 0.6-1 and lambda near 1.
std::vector<std::vector<double>> grid(DistributionForm form) {
  const std::vector<double> alpha{1.05, 1.3, 1.6, 2.0, 2.6};
  const std::vector<double> gamma{0.3, 0.6, 1.0, 1.6, 2.5};
  const std::vector<double> lambda{0.3, 0.6, 1.0, 1.6, 2.5};
  const std::vector<double> shift{0.0, 0.4, 0.8, 1.2};
  switch (form) {
    case DistributionForm::pp_force:
      return {alpha, gamma};
    case DistributionForm::pw_force:
      return {alpha, lambda};
    case DistributionForm::free_force:
    case DistributionForm::contact_radius:
      return {alpha, gamma, lambda, shift};
  }
  throw std::logic_error("unknown distribution form");
}

FitResult not_fitted(DistributionForm form, FitStatus status, std::string message,
                     bool with_amplitude) {
  FitResult result;
  result.status = status;
  result.message = std::move(message);
  result.model = formula(form);
  std::vector<std::string> names = parameter_names(form);
  if (with_amplitude) names.insert(names.begin(), "C");
  for (const std::string& name : names) result.parameters.push_back({.name = name});
  return result;
}

// Best grid node for the histogram: C solved in closed form (weighted linear least
// squares in one column) at each node.
std::vector<double> grid_start(DistributionForm form, const std::vector<double>& x,
                               const std::vector<double>& y, const std::vector<double>& w) {
  const std::vector<std::vector<double>> axes = grid(form);
  std::vector<std::size_t> index(axes.size(), 0);
  std::vector<double> p(axes.size()), best;
  double best_rss = kInfinity;
  std::vector<double> u(x.size());
  while (true) {
    for (std::size_t a = 0; a < axes.size(); ++a) p[a] = axes[a][index[a]];
    double suu = 0.0, suy = 0.0;
    bool finite = true;
    for (std::size_t k = 0; k < x.size(); ++k) {
      u[k] = std::exp(log_density(form, x[k], p));
      if (!std::isfinite(u[k])) {
        finite = false;
        break;
      }
      suu += w[k] * w[k] * u[k] * u[k];
      suy += w[k] * w[k] * u[k] * y[k];
    }
    if (finite && suu > 0.0) {
      const double c = suy / suu;
      double rss = 0.0;
      for (std::size_t k = 0; k < x.size(); ++k) {
        const double r = (c * u[k] - y[k]) * w[k];
        rss += r * r;
      }
      if (c > 0.0 && rss < best_rss) {
        best_rss = rss;
        best = p;
        best.insert(best.begin(), c);
      }
    }
    std::size_t a = 0;
    while (a < axes.size() && ++index[a] == axes[a].size()) index[a++] = 0;
    if (a == axes.size()) break;
  }
  return best;
}

FitResult fit_histogram(DistributionForm form, const Histogram& histogram,
                        std::vector<double>& start) {
  std::vector<double> x, y, sigma, w;
  for (int k = 0; k < histogram.bins(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    x.push_back(histogram.centre(k));
    y.push_back(histogram.density[s]);
    sigma.push_back(std::sqrt(std::max<double>(static_cast<double>(histogram.counts[s]), 1.0)) /
                    (static_cast<double>(histogram.total) * histogram.bin_width));
    w.push_back(1.0 / sigma.back());
  }
  start = grid_start(form, x, y, w);
  if (start.empty()) {
    return not_fitted(form, FitStatus::no_convergence,
                      "no start on the grid gives a finite positive model", true);
  }
  fitting::Model model;
  model.parameter_names = parameter_names(form);
  model.parameter_names.insert(model.parameter_names.begin(), "C");
  model.value = [form](double v, std::span<const double> p) {
    return p[0] * std::exp(log_density(form, v, p.subspan(1)));
  };
  model.formula = fmt::format("C {}", formula(form).substr(formula(form).find('~') + 2));
  FitResult fit = fitting::fit_least_squares(
      {.model = model, .x = x, .y = y, .sigma = sigma, .initial = start});
  fit.method = fmt::format("least squares on the histogram (Poisson weights), {}", fit.method);
  return fit;
}

}  // namespace

std::string to_string(DistributionForm form) {
  switch (form) {
    case DistributionForm::pp_force:
      return "pp_force";
    case DistributionForm::pw_force:
      return "pw_force";
    case DistributionForm::free_force:
      return "free_force";
    case DistributionForm::contact_radius:
      return "contact_radius";
  }
  throw std::logic_error("unknown distribution form");
}

std::vector<std::string> parameter_names(DistributionForm form) {
  switch (form) {
    case DistributionForm::pp_force:
      return {"alpha", "gamma"};
    case DistributionForm::pw_force:
      return {"alpha", "lambda"};
    case DistributionForm::free_force:
      return {"alpha", "gamma", "lambda", "f0"};
    case DistributionForm::contact_radius:
      return {"alpha", "gamma", "lambda", "a0"};
  }
  throw std::logic_error("unknown distribution form");
}

std::string formula(DistributionForm form) {
  switch (form) {
    case DistributionForm::pp_force:
      return "P(f) ~ f^(gamma-1) exp(-lambda^alpha |f - f0|^alpha), f0 = sqrt(alpha-1), "
             "lambda = sqrt(alpha) - 1/2";
    case DistributionForm::pw_force:
      return "P(f) ~ exp(-lambda^alpha |f - f0|^alpha), f0 = alpha - 1, gamma = 1";
    case DistributionForm::free_force:
      return "P(f) ~ f^(gamma-1) exp(-lambda^alpha |f - f0|^alpha)";
    case DistributionForm::contact_radius:
      return "P(a) ~ a^(3 gamma-1) exp(-lambda^alpha |a^3 - a0^3|^alpha)";
  }
  throw std::logic_error("unknown distribution form");
}

ShapeParameters shape_parameters(DistributionForm form, std::span<const double> p) {
  switch (form) {
    case DistributionForm::pp_force:
      return {.alpha = p[0],
              .gamma = p[1],
              .lambda = std::sqrt(p[0]) - 0.5,
              .shift = std::sqrt(p[0] - 1.0)};
    case DistributionForm::pw_force:
      return {.alpha = p[0], .gamma = 1.0, .lambda = p[1], .shift = p[0] - 1.0};
    case DistributionForm::free_force:
    case DistributionForm::contact_radius:
      return {.alpha = p[0], .gamma = p[1], .lambda = p[2], .shift = p[3]};
  }
  throw std::logic_error("unknown distribution form");
}

double log_density(DistributionForm form, double x, std::span<const double> free) {
  const ShapeParameters s = shape_parameters(form, free);
  if (!(s.alpha > 0.0) || !(s.lambda > 0.0) || !(s.gamma > 0.0) || std::isnan(s.shift)) {
    return kNaN;
  }
  if (form == DistributionForm::contact_radius) {
    const double u = x * x * x - s.shift * s.shift * s.shift;
    const double exponent = 3.0 * s.gamma - 1.0;
    const double power_term = exponent == 0.0 ? 0.0 : exponent * std::log(x);
    return power_term - std::pow(s.lambda * std::abs(u), s.alpha);
  }
  // gamma = 1 exactly (pw_force) must give a finite density at x = 0, not 0 * log(0).
  const double power_term = s.gamma == 1.0 ? 0.0 : (s.gamma - 1.0) * std::log(x);
  return power_term - std::pow(s.lambda * std::abs(x - s.shift), s.alpha);
}

fitting::Density density(DistributionForm form) {
  fitting::Density d;
  d.parameter_names = parameter_names(form);
  d.log_density = [form](double x, std::span<const double> p) { return log_density(form, x, p); };
  d.lower = 0.0;
  d.upper = kInfinity;
  d.breakpoints = [form](std::span<const double> p) {
    return std::vector<double>{shape_parameters(form, p).shift};
  };
  d.formula = formula(form);
  return d;
}

std::vector<double> systematic_subsample(std::span<const double> values, int max_samples) {
  const std::size_t n = values.size();
  if (max_samples <= 0 || static_cast<std::size_t>(max_samples) >= n) {
    return {values.begin(), values.end()};
  }
  const auto m = static_cast<std::size_t>(max_samples);
  std::vector<double> out(m);
  for (std::size_t k = 0; k < m; ++k) {
    // 64-bit product: k n stays far below 2^64 for any contact count.
    out[k] = values[static_cast<std::size_t>(static_cast<unsigned long long>(k) * n / m)];
  }
  return out;
}

DistributionFit fit_distribution(DistributionForm form, std::span<const double> samples,
                                 const Histogram& histogram,
                                 const DistributionFitOptions& options) {
  DistributionFit out;
  out.form = form;
  out.samples = static_cast<int>(samples.size());
  if (out.samples < options.min_samples || histogram.total == 0) {
    const std::string why = std::to_string(out.samples) + " contacts, fewer than the " +
                            std::to_string(options.min_samples) + " needed for a distribution fit";
    out.likelihood = not_fitted(form, FitStatus::too_few_points, why, false);
    out.histogram = not_fitted(form, FitStatus::too_few_points, why, true);
    return out;
  }

  std::vector<double> grid_best;
  out.histogram = fit_histogram(form, histogram, grid_best);

  // Likelihood start: the histogram fit if it converged inside the box, else the grid.
  const Box box = bounds(form);
  std::vector<double> start;
  if (out.histogram.ok()) {
    start = out.histogram.values();
  } else if (!grid_best.empty()) {
    start = grid_best;
  }
  if (start.empty()) {
    out.likelihood = not_fitted(form, FitStatus::no_convergence,
                                "no start on the grid gives a finite positive model", false);
    return out;
  }
  start.erase(start.begin());  // drop C
  for (std::size_t a = 0; a < start.size(); ++a) {
    // Strictly inside: BOBYQA's first steps need room on both sides.
    const double margin = 1e-3 * (box.upper[a] - box.lower[a]);
    start[a] = std::clamp(start[a], box.lower[a] + margin, box.upper[a] - margin);
  }

  const std::vector<double> used = systematic_subsample(samples, options.max_samples);
  out.samples_used = static_cast<int>(used.size());
  const fitting::Density d = density(form);
  fitting::LikelihoodOptions likelihood_options;
  likelihood_options.max_evaluations = options.max_evaluations;
  // Newton steps polish NLopt's point to 1e-3 standard errors anyway; a looser NLopt stop
  // saves about 10 % of the evaluations and moves no estimate by more than 0.002 of its
  // standard error (measured on a 40,000-sphere synthetic run).
  likelihood_options.relative_tolerance = 1e-5;
  out.likelihood = fitting::fit_density({.density = d,
                                         .samples = used,
                                         .initial = start,
                                         .lower_bounds = box.lower,
                                         .upper_bounds = box.upper},
                                        likelihood_options);
  if (out.samples_used < out.samples) {
    out.likelihood.message +=
        fmt::format("; systematic subsample of {} of {} contacts", out.samples_used, out.samples);
  }
  if (out.likelihood.ok()) {
    const std::vector<double> theta = out.likelihood.values();
    const fitting::Normalisation z = fitting::normalisation(d, theta);
    if (z.ok) out.log_normalisation = std::log(z.value);
  }
  return out;
}

double fitted_density(const DistributionFit& fit, double x) {
  if (!fit.likelihood.ok() || !std::isfinite(fit.log_normalisation)) return kNaN;
  return std::exp(log_density(fit.form, x, fit.likelihood.values()) - fit.log_normalisation);
}

double fitted_histogram_density(const DistributionFit& fit, double x) {
  if (!fit.histogram.ok()) return kNaN;
  const std::vector<double> p = fit.histogram.values();
  return p[0] * std::exp(log_density(fit.form, x, std::span<const double>(p).subspan(1)));
}

}  // namespace gcm::analysis
