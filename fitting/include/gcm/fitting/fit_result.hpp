#pragma once
// The result every fit in gcm::fitting returns: least squares, likelihood and
// profile fits alike. It mirrors the FIT object of report.json (docs/design.md
// §3.6), so the analysis can write it without reshaping: status string,
// parameters with value, stderr, ci95 and ci95_percent, dof, r2, reduced_chi2
// and aic.
//
// Numerical outcomes are statuses, never exceptions: a fit that did not
// converge or had too few points carries NaN values and an explanation in
// `message`, so a long analysis can report it and carry on.
//
//   FitResult r = fit_least_squares(problem);
//   if (r.ok()) {
//     const ParameterEstimate& theta = *r.find("theta");
//     std::printf("theta = %.4f +- %.1f %%\n", theta.value, theta.ci95_percent);
//   } else {
//     std::printf("%s\n", r.brief_report().c_str());
//   }
#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gcm::fitting {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// How a fit ended. Only `converged` carries intervals; `singular` carries values.
enum class FitStatus {
  /// A local optimum passed the convergence test (least squares: the cosine between
  /// the residual vector and every Jacobian column is below the gradient tolerance;
  /// likelihood: NLopt's tolerance was met and a Newton check with the numerical
  /// Hessian confirmed the optimum). Values, standard errors and intervals are valid.
  converged,
  /// Not more data than free parameters (dof < 1): nothing was estimated, values NaN.
  too_few_points,
  /// The iteration limit was reached, no step could reduce the objective away from a
  /// stationary point, the model was not finite at the start, or the final point is not
  /// a minimum. Values NaN.
  no_convergence,
  /// Converged, but the Jacobian (information matrix) at the optimum is rank deficient:
  /// some parameters are not identifiable from the data. Values are reported, standard
  /// errors, intervals and the covariance are NaN.
  singular,
  /// Bad input: sizes that do not match, non-finite data, sigma <= 0, samples outside
  /// the support, unknown or duplicate parameter names, options failing validate().
  /// Values NaN; `message` names the offending item.
  invalid_input,
};

/// "converged", "too_few_points", "no_convergence", "singular", "invalid_input".
std::string to_string(FitStatus status);
/// Inverse of to_string; std::nullopt for any other string (no silent default).
std::optional<FitStatus> fit_status_from_string(std::string_view name);

/// The critical value used for the 95 % intervals.
enum class IntervalQuantile {
  student_t,  ///< t_{0.975} on the residual degrees of freedom (least squares)
  normal,     ///< z_{0.975} = 1.959964 (maximum likelihood: asymptotic normality)
};
std::string to_string(IntervalQuantile quantile);

/// One fitted (or held) parameter, in the model's units.
struct ParameterEstimate {
  std::string name = {};
  double value = kNaN;
  /// Standard error: sqrt of the covariance diagonal. 0 for a held parameter.
  double std_error = kNaN;
  /// 95 % confidence interval value -+ quantile x std_error.
  double ci95_low = kNaN;
  double ci95_high = kNaN;
  /// Half-width of the interval / |value| x 100: the paper's "+- %".
  double ci95_percent = kNaN;
  /// Held at its given value (not estimated, not counted in dof).
  bool fixed = false;
};

struct FitResult {
  FitStatus status = FitStatus::invalid_input;
  /// Human-readable outcome: the criterion met, or why the fit failed.
  std::string message = {};
  /// The model's formula (e.g. "y - y_c = A (x - x_c)^b"), empty if the model gave none.
  std::string model = {};
  /// The method used, e.g. "least squares (GSL trust region, LM + geodesic acceleration)".
  std::string method = {};
  /// Every model parameter in model order, held ones included (fixed = true).
  std::vector<ParameterEstimate> parameters = {};
  /// Covariance of all parameters in model order; rows and columns of held parameters
  /// are zero. Least squares: (J^T W J)^-1 scaled by reduced_chi2 unless absolute sigmas
  /// were asked for; likelihood: the inverse observed information. Empty unless converged.
  Eigen::MatrixXd covariance = {};

  int points = 0;           ///< data points or samples used
  int free_parameters = 0;  ///< estimated parameters k
  int dof = 0;              ///< points - free_parameters
  /// Least squares: sum of squared weighted residuals at the optimum. NaN for likelihood.
  double chi2 = kNaN;
  /// 1 - chi2 / (weighted total sum of squares about the weighted mean). NaN for likelihood.
  double r2 = kNaN;
  /// chi2 / dof. NaN for likelihood.
  double reduced_chi2 = kNaN;
  /// Maximised log-likelihood. Least squares: Gaussian errors, their scale estimated
  /// (or known, with absolute sigmas). Likelihood fits: sum of ln p(x_i) with p normalised.
  double log_likelihood = kNaN;
  /// Akaike information criterion 2 k' - 2 log_likelihood, k' = free parameters (+1 for the
  /// estimated error scale of a least-squares fit without absolute sigmas).
  double aic = kNaN;
  /// The minimised quantity: chi2 for least squares, -log_likelihood for likelihood fits.
  /// Profile fits minimise the inner fits' objective.
  double objective = kNaN;
  /// Critical value of the 95 % intervals and the distribution it comes from.
  double quantile = kNaN;
  IntervalQuantile interval = IntervalQuantile::student_t;
  int iterations = 0;    ///< optimiser iterations (least squares) or objective evaluations
  int evaluations = 0;   ///< model or density evaluations, finite differences included
  double seconds = 0.0;  ///< wall time of the fit

  bool ok() const { return status == FitStatus::converged; }
  /// The parameter called `name`, or nullptr.
  const ParameterEstimate* find(std::string_view name) const;
  /// Its value, NaN if absent or not estimated.
  double value(std::string_view name) const;
  /// Parameter values in model order (NaN when not estimated).
  std::vector<double> values() const;
  /// A few lines: status, message, each parameter as value +- half-width (percent), dof,
  /// r2, reduced chi2, AIC.
  std::string brief_report() const;
};

}  // namespace gcm::fitting
