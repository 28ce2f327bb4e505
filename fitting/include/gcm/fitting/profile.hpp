#pragma once
// Profile fits: one parameter (e.g. the critical density rho_c of
// Z - Z_c = Z_0 (rho - rho_c)^theta) is located by minimising the objective of an
// inner fit, with that parameter held, over a bracket. The other parameters of such
// models are easy once it is known, while a joint fit from a poor start can wander
// out of the model's domain (rho_c above a data point).
//
// Algorithm: the bracket is scanned on a uniform grid of inner fits; NLopt's BOBYQA
// then refines the minimum within the neighbouring grid cells. Finally the full model
// is refitted with the parameter free, starting from the profile optimum, so that the
// reported covariance and intervals include the profiled parameter.
//
// Cost: grid_points + (typically 10-30) inner fits + one full fit.
//
//   ProfileResult p = profile_least_squares(
//       {.model = shifted_power_law_model(names), .x = rho, .y = z,
//        .initial = {0.58, 5.0, 6.0, 0.5}},
//       "rho_c", 0.55, rho.front() - 1e-6);
//   if (p.fit.ok()) use(p.fit);
#include <functional>
#include <string>
#include <vector>

#include "gcm/fitting/fit_result.hpp"
#include "gcm/fitting/least_squares.hpp"

namespace gcm::fitting {

struct ProfileOptions {
  /// Inner fits on a uniform grid over the bracket, ends included, before refining. [3, 100000]
  int grid_points = 21;
  /// Refinement stops when the profiled parameter moves by less than this fraction of the
  /// bracket width. (0, 1e-2]
  double relative_tolerance = 1e-10;
  /// Inner fits allowed to the refinement. [1, 1e6]
  int max_evaluations = 200;

  /// Empty if valid, else a message naming the first bad field and its allowed range.
  std::string validate() const;
};

/// A generic profile problem: the two callables do the fitting.
struct ProfileProblem {
  /// Name of the profiled parameter, as it appears in the full fit's parameters.
  std::string parameter = {};
  /// The bracket [lower, upper], finite, lower < upper; every value in it must be valid.
  double lower = kNaN;
  double upper = kNaN;
  /// Fit with the parameter held at `value`; its `objective` is minimised. A result that
  /// is not converged counts as +inf.
  std::function<FitResult(double value)> inner = {};
  /// Refit with the parameter free, starting from `value` and the other parameters of
  /// `inner_at_optimum`; provides the final intervals.
  std::function<FitResult(double value, const FitResult& inner_at_optimum)> full = {};
};

struct ProfileResult {
  /// The full fit at the profile optimum: intervals include the profiled parameter. Its
  /// status is no_convergence if the profile failed or the full fit left the bracket.
  FitResult fit;
  /// The inner fit at the profile optimum (profiled parameter held).
  FitResult inner;
  double optimum = kNaN;    ///< minimiser of the profile
  double objective = kNaN;  ///< inner objective there
  /// The grid scan, for plots: values and objectives (NaN where an inner fit failed).
  std::vector<double> scan_values;
  std::vector<double> scan_objectives;
  int inner_fits = 0;  ///< inner fits done, grid included
};

/// Profiles problem.parameter over [lower, upper]. Never throws; failures are statuses.
ProfileResult profile_fit(const ProfileProblem& problem, const ProfileOptions& options = {});

/// Least-squares convenience: profiles `parameter` of problem.model over [lower, upper]
/// with fit_least_squares as the inner fit (warm-started from the previous inner
/// solution) and as the full refit. `parameter` must not be in problem.fixed.
ProfileResult profile_least_squares(const LeastSquaresProblem& problem,
                                    const std::string& parameter, double lower, double upper,
                                    const LeastSquaresOptions& options = {},
                                    const ProfileOptions& profile_options = {});

}  // namespace gcm::fitting
