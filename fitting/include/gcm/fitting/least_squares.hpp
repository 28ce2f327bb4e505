#pragma once
// Nonlinear least squares y_i ~ f(x_i; p) with intervals, on GSL's
// gsl_multifit_nlinear trust-region solver (Levenberg-Marquardt, optionally
// with geodesic acceleration). Verified on NIST StRD nonlinear regression
// problems (tests/fitting/nist_test.cpp).
//
// Minimises chi2(p) = sum_i ((f(x_i; p) - y_i) / sigma_i)^2 (sigma_i = 1 without
// weights) over the free parameters. At the optimum the covariance is
// (J^T J)^-1 of the weighted Jacobian, scaled by chi2/dof (the residual
// variance) unless `absolute_sigma`; 95 % intervals use Student t on dof = n - k.
//
// Cost per iteration: n model evaluations plus the Jacobian (n gradient calls,
// or 2 k n evaluations by central differences), and an O(n k^2) QR.
//
//   const std::vector<double> rho = ..., z = ...;
//   Model model{.parameter_names = {"Z_c", "Z_0", "theta"},
//               .value = [](double x, std::span<const double> p) {
//                 return p[0] + p[1] * std::pow(x - 0.5878, p[2]);
//               },
//               .formula = "Z - Z_c = Z_0 (rho - 0.5878)^theta"};
//   FitResult r = fit_least_squares({.model = model, .x = rho, .y = z,
//                                    .initial = {5.0, 6.0, 0.5}});
//
// Thread safety: fits are independent; several may run concurrently as long as
// the model's callables are thread-safe.
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/fitting/fit_result.hpp"

namespace gcm::fitting {

/// A scalar model y = f(x; p) with named parameters.
struct Model {
  /// One name per parameter, unique and non-empty; p[k] below is parameter_names[k].
  std::vector<std::string> parameter_names = {};
  /// f(x; p). May return NaN or inf outside its domain: such trial steps are rejected.
  std::function<double(double x, std::span<const double> p)> value = {};
  /// Optional analytic gradient: gradient[k] = df/dp_k at (x, p), gradient.size() equal to
  /// the parameter count. Without it the Jacobian uses central differences.
  std::function<void(double x, std::span<const double> p, std::span<double> gradient)> gradient =
      {};
  /// The formula, for reports, e.g. "Z - Z_c = Z_0 (rho - rho_c)^theta".
  std::string formula = {};
};

/// The data and the start of one fit. Spans are views: the data must outlive the call.
struct LeastSquaresProblem {
  Model model = {};
  std::span<const double> x = {};
  std::span<const double> y = {};
  /// Standard deviations of y, all > 0 and finite; empty for an unweighted fit.
  std::span<const double> sigma = {};
  /// Start values, one per parameter; held parameters keep these values.
  std::vector<double> initial = {};
  /// Names of parameters held at their initial value (not estimated).
  std::vector<std::string> fixed = {};
};

/// Trust-region subproblem of GSL's solver.
enum class TrustRegionMethod {
  levenberg_marquardt,           ///< plain LM (gsl_multifit_nlinear_trs_lm)
  levenberg_marquardt_geodesic,  ///< LM with geodesic acceleration (trs_lmaccel): more robust
                                 ///< in long curved valleys; costs one more evaluation per step
};
std::string to_string(TrustRegionMethod method);
/// Inverse of to_string; std::nullopt for any other string.
std::optional<TrustRegionMethod> trust_region_method_from_string(std::string_view name);

struct LeastSquaresOptions {
  /// Trust-region subproblem.
  TrustRegionMethod method = TrustRegionMethod::levenberg_marquardt_geodesic;
  /// Accepted steps before giving up with no_convergence. [1, 1e6]
  int max_iterations = 1000;
  /// Converged when max_j |J_j . r| / (|J_j| |r|) <= gradient_tolerance: the residual is
  /// orthogonal to every Jacobian column (MINPACK's scale-free gtol test). (0, 1e-2]
  double gradient_tolerance = 1e-10;
  /// Also converged when every step component |dp_j| <= step_tolerance (|p_j| +
  /// step_tolerance) and the cosine test passes at roundoff_tolerance. (0, 1e-3]
  double step_tolerance = 1e-14;
  /// Looser cosine accepted when round-off stops progress (tiny steps, or GSL finds no
  /// step that lowers chi2): the point is stationary to working precision. [gradient_tolerance,
  /// 1e-2]
  double roundoff_tolerance = 1e-6;
  /// Geodesic acceleration only: largest |a| / |v| of a step (GSL's avmax). (0, 1]
  double max_acceleration_ratio = 0.75;
  /// Central differences (model without gradient): h_j = step (|p_j| + step).
  /// The default, about cbrt(machine epsilon), balances truncation and round-off. (0, 0.1]
  double finite_difference_step = 6e-6;
  /// Rank test at the optimum: with the Jacobian's columns scaled to unit length, the
  /// fit is `singular` when its smallest singular value < rank_tolerance x largest. (0, 1e-2]
  double rank_tolerance = 1e-9;
  /// With sigmas: true keeps the covariance (J^T W J)^-1 (sigmas are absolute); false
  /// scales it by reduced_chi2 like an unweighted fit (sigmas are relative weights).
  /// Ignored without sigmas.
  bool absolute_sigma = false;

  /// Empty if valid, else a message naming the first bad field and its allowed range.
  std::string validate() const;
};

/// Fits problem.model to the data. Never throws for numerical or input problems: the
/// status says what happened (see FitStatus). n <= k gives too_few_points.
FitResult fit_least_squares(const LeastSquaresProblem& problem,
                            const LeastSquaresOptions& options = {});

}  // namespace gcm::fitting
