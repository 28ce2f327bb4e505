#include "gcm/analysis/laws.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "gcm/analysis/held_uncertainty.hpp"
#include "gcm/analysis/law_diagnosis.hpp"
#include "gcm/fitting/power_law.hpp"
#include "gcm/fitting/profile.hpp"

namespace gcm::analysis {
namespace {

using fitting::FitResult;
using fitting::FitStatus;

FitResult failure(FitStatus status, std::string message, std::string model) {
  FitResult result;
  result.status = status;
  result.message = std::move(message);
  result.model = std::move(model);
  return result;
}

fitting::ParameterEstimate& estimate(FitResult& fit, std::string_view name) {
  return *std::find_if(fit.parameters.begin(), fit.parameters.end(),
                       [&](const fitting::ParameterEstimate& p) { return p.name == name; });
}

}  // namespace

FitResult fit_coordination_law(std::span<const double> rho, std::span<const double> z,
                               const CoordinationLawOptions& options) {
  const fitting::ShiftedPowerLawNames names{
      .shift = "rho_c", .offset = "Z_c", .amplitude = "Z_0", .exponent = "theta"};
  fitting::Model model = fitting::shifted_power_law_model(names);
  model.formula = "Z - Z_c = Z_0 (rho - rho_c)^theta";
  if (rho.size() != z.size() || rho.size() < 5) {
    return failure(FitStatus::too_few_points,
                   std::to_string(rho.size()) +
                       " jammed frames: the law has 4 parameters and needs at least 5",
                   model.formula);
  }
  const double lowest = *std::min_element(rho.begin(), rho.end());
  const double upper = lowest - 1e-9;
  double lower = lowest - options.bracket;
  if (options.floor && *options.floor > lower && *options.floor < upper) lower = *options.floor;
  // A start for the profile's warm starts: the automatic guess with rho_c free.
  std::vector<double> initial =
      fitting::shifted_power_law_guess({.x = rho, .y = z, .names = names});
  if (initial.empty()) initial = {lowest - 0.01, z[0], 1.0, 0.5};
  initial[0] = std::clamp(initial[0], lower, upper);
  fitting::ProfileOptions profile_options;
  profile_options.grid_points = options.grid_points;
  fitting::ProfileResult profile =
      fitting::profile_least_squares({.model = model, .x = rho, .y = z, .initial = initial},
                                     "rho_c", lower, upper, {}, profile_options);
  // rho_c lies in [floor, min rho): the punch carried no load at the floor's frame and
  // carried it at every frame of the window. The schedule's load steps resolve rho_c no
  // finer, so an interval reaching beyond that bracket is cut to it.
  const double physical_lower =
      lower == options.floor ? lower : -std::numeric_limits<double>::infinity();
  if (!profile.fit.ok() && profile.inner.ok()) {
    // The free refit failed: it left the bracket (the data prefer rho_c beyond it, which
    // the bracket rules out) or did not converge. Report the profile optimum; with a floor
    // its interval is the bracket, and the other parameters' intervals the union of theirs
    // with rho_c at either end of it. Without a floor the bracket is no measurement and
    // rho_c is held there.
    FitResult held = profile.inner;
    held.method = profile.fit.method;
    held.model = model.formula;
    if (!std::isfinite(physical_lower)) {
      held.message = fmt::format(
          "rho_c held at the profile optimum {:.6g} in its bracket [{:.6g}, {:.6g}] (the free "
          "refit failed: {}); no interval for rho_c",
          profile.optimum, lower, upper, profile.fit.message);
      return held;
    }
    held.message = fmt::format(
        "rho_c at the profile optimum {:.6g}, its interval the bracket [{:.6g}, {:.6g}] between "
        "the last unjammed frame and the first jammed one (the free refit failed: {})",
        profile.optimum, lower, upper, profile.fit.message);
    held = widen_by_held(
        std::move(held), {.name = "rho_c", .low = lower, .high = upper}, [&](double rho_c) {
          return fitting::fit_shifted_power_law({.x = rho, .y = z, .names = names, .shift = rho_c});
        });
    fitting::ParameterEstimate& rho_c = estimate(held, "rho_c");
    rho_c.fixed = false;
    rho_c.std_error = fitting::kNaN;  // a bracket, not a curvature
    rho_c.ci95_low = lower;
    rho_c.ci95_high = upper;
    rho_c.ci95_percent = 50.0 * (upper - lower) / std::abs(rho_c.value);
    return held;
  }
  profile.fit.model = model.formula;
  profile.fit.message += fmt::format("; rho_c profiled over [{:.6g}, {:.6g}]", lower, upper);
  if (profile.fit.ok()) {
    fitting::ParameterEstimate& rho_c = estimate(profile.fit, "rho_c");
    if (rho_c.ci95_low < physical_lower || rho_c.ci95_high > upper) {
      rho_c.ci95_low = std::max(rho_c.ci95_low, physical_lower);
      rho_c.ci95_high = std::min(rho_c.ci95_high, upper);
      rho_c.ci95_percent = 50.0 * (rho_c.ci95_high - rho_c.ci95_low) / std::abs(rho_c.value);
      profile.fit.message += "; rho_c's interval cut to that bracket";
    }
  }
  return profile.fit;
}

FitResult fit_neighbour_law(std::span<const double> z, std::span<const double> n, double z_c) {
  FitResult fit = fitting::fit_shifted_power_law(
      {.x = z,
       .y = n,
       .names = {.shift = "Z_c", .offset = "N_c", .amplitude = "N_0", .exponent = "epsilon"},
       .shift = z_c});
  fit.model = "N - N_c = N_0 (Z - Z_c)^epsilon";
  if (fit.status == FitStatus::no_convergence) {
    fit.message += "; " + diagnose_power_law(z, n, z_c, "N", "Z", "Z_c");
  }
  return fit;
}

FitResult fit_hertz_pressure(std::span<const double> rho, std::span<const double> sigma,
                             double rho_c) {
  FitResult fit = fitting::fit_shifted_power_law(
      {.x = rho,
       .y = sigma,
       .names = {.shift = "rho_c", .offset = "sigma_c", .amplitude = "K_H", .exponent = "beta_H"},
       .shift = rho_c,
       .offset = 0.0});
  fit.model = "sigma = K_H (rho - rho_c)^beta_H";
  return fit;
}

FitResult fit_nonlocal_pressure(std::span<const double> rho, std::span<const double> sigma,
                                double rho_c, std::optional<HertzTerm> hertz) {
  fitting::TwoTermPowerLawProblem problem{
      .x = rho, .y = sigma, .names = {"rho_c", "K_H", "beta_H", "K_NL", "beta_NL"}, .shift = rho_c};
  if (hertz) {
    problem.amplitude = hertz->k_h;
    problem.exponent = hertz->beta_h;
  }
  FitResult fit = fitting::fit_two_term_power_law(problem);
  fit.model = "sigma = K_H (rho - rho_c)^beta_H + K_NL (rho - rho_c)^beta_NL";
  if (!hertz) {
    fit.message += "; no Hertz reference of the same nu: K_H and beta_H fitted free";
  }
  return fit;
}

FitResult fit_alpha_law(std::span<const double> rho, std::span<const double> alpha, double rho_c) {
  FitResult fit = fitting::fit_shifted_power_law(
      {.x = rho,
       .y = alpha,
       .names = {.shift = "rho_c", .offset = "alpha_1", .amplitude = "A", .exponent = "kappa"},
       .shift = rho_c,
       .offset = 1.0});
  fit.model = "alpha_PP - 1 = A (rho - rho_c)^kappa";
  return fit;
}

}  // namespace gcm::analysis
