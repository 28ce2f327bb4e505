#pragma once
// The paper's fitted laws, as models with analytic gradients and an automatic
// initial guess (still particle-agnostic: x is e.g. the relative density, y the
// coordination number or a pressure):
//
//   shifted power law   y - y_c = A (x - x_c)^b                  parameters x_c, y_c, A, b
//   two-term power law  y = A (x - x_c)^b + B (x - x_c)^c        parameters x_c, A, b, B, c
//
// Both are defined for x > x_c only (NaN otherwise), so x_c must stay below the
// smallest x. The guess scans x_c (if free) on a geometric grid of gaps below
// min x and the exponents on a logarithmic grid, solving for the amplitudes (and
// y_c) by linear least squares at each node (variable projection); where the
// offset is known the log-log regression ln|y - y_c| = ln|A| + b ln(x - x_c) is a
// further candidate. The best node starts a full Levenberg-Marquardt fit.
//
//   // Z - Z_c = Z_0 (rho - rho_c)^theta, all four free:
//   FitResult z = fit_shifted_power_law(
//       {.x = rho, .y = zbar,
//        .names = {.shift = "rho_c", .offset = "Z_c", .amplitude = "Z_0", .exponent = "theta"}});
//   // Nonlocal pressure with rho_c and the Hertz term held:
//   FitResult s = fit_two_term_power_law(
//       {.x = rho, .y = sigma, .names = {"rho_c", "K_H", "beta_H", "K_NL", "beta_NL"},
//        .shift = z.value("rho_c"), .amplitude = k_h, .exponent = beta_h});
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gcm/fitting/fit_result.hpp"
#include "gcm/fitting/least_squares.hpp"

namespace gcm::fitting {

/// Parameter names of y - y_c = A (x - x_c)^b, in model order.
struct ShiftedPowerLawNames {
  std::string shift = "x_c";
  std::string offset = "y_c";
  std::string amplitude = "A";
  std::string exponent = "b";
};

/// The model y = y_c + A (x - x_c)^b with parameters {x_c, y_c, A, b} and analytic gradient.
Model shifted_power_law_model(const ShiftedPowerLawNames& names = {});

struct ShiftedPowerLawProblem {
  std::span<const double> x = {};
  std::span<const double> y = {};
  std::span<const double> sigma = {};  ///< empty: unweighted
  ShiftedPowerLawNames names = {};
  std::optional<double> shift = {};   ///< hold x_c at this value (e.g. rho_c of another fit)
  std::optional<double> offset = {};  ///< hold y_c at this value (0 gives y = A (x - x_c)^b)
};

/// Initial values {x_c, y_c, A, b} (held ones as given); empty if the data cannot support a
/// guess (fewer than 2 usable points, a held x_c not below every x, non-finite data).
std::vector<double> shifted_power_law_guess(const ShiftedPowerLawProblem& problem);

/// Guess, then fit_least_squares with the held parameters fixed.
FitResult fit_shifted_power_law(const ShiftedPowerLawProblem& problem,
                                const LeastSquaresOptions& options = {});

/// Parameter names of y = A (x - x_c)^b + B (x - x_c)^c, in model order.
struct TwoTermPowerLawNames {
  std::string shift = "x_c";
  std::string amplitude = "A";
  std::string exponent = "b";
  std::string second_amplitude = "B";
  std::string second_exponent = "c";
};

/// The model y = A (x - x_c)^b + B (x - x_c)^c with parameters {x_c, A, b, B, c}.
Model two_term_power_law_model(const TwoTermPowerLawNames& names = {});

struct TwoTermPowerLawProblem {
  std::span<const double> x = {};
  std::span<const double> y = {};
  std::span<const double> sigma = {};
  TwoTermPowerLawNames names = {};
  std::optional<double> shift = {};      ///< hold x_c
  std::optional<double> amplitude = {};  ///< hold A (with exponent: the paper's Hertz term K_H)
  std::optional<double> exponent = {};   ///< hold b (beta_H)
};

/// Initial values {x_c, A, b, B, c}; when both terms are free the guess has b < c.
/// Empty if the data cannot support a guess.
std::vector<double> two_term_power_law_guess(const TwoTermPowerLawProblem& problem);

/// Guess, then fit_least_squares with the held parameters fixed.
FitResult fit_two_term_power_law(const TwoTermPowerLawProblem& problem,
                                 const LeastSquaresOptions& options = {});

/// Straight line through (ln(x - x_c), ln|y - y_c|): y - y_c = amplitude (x - x_c)^exponent.
struct LogLogLine {
  double amplitude = kNaN;
  double exponent = kNaN;
  int points = 0;   ///< points used: x > x_c and y - y_c of the majority sign
  bool ok = false;  ///< at least two points with distinct x
};

/// Unweighted log-log linear regression. Taking logs distorts the errors of y, so this is a
/// starting value, not an estimate to report.
LogLogLine log_log_regression(std::span<const double> x, std::span<const double> y, double x_c,
                              double y_c);

}  // namespace gcm::fitting
