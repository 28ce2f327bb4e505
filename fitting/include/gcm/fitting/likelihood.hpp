#pragma once
// Maximum-likelihood fit of a one-dimensional probability density known up to
// its normalisation, on raw samples (no histogram):
//
//   p(x; theta) = f(x; theta) / Z(theta),   Z(theta) = int_lower^upper f(x; theta) dx,
//   ln L(theta) = sum_i ln f(x_i; theta) - n ln Z(theta).
//
// Z is integrated numerically with GSL (QAGS on finite pieces, QAGIU on a tail to
// +inf): both extrapolate, so integrable end-point singularities such as
// x^(gamma-1) with 0 < gamma < 1 at x = 0 are handled. The likelihood is maximised
// with NLopt (BOBYQA within the parameter bounds by default), then checked and
// polished by Newton steps on the numerical Hessian of -ln L. The covariance is the
// inverse of that observed information; 95 % intervals use the normal quantile
// 1.959964, which is the right one for the large samples this is meant for
// (tens of thousands of contact forces), where the MLE is asymptotically normal.
//
// Cost: each objective evaluation is n log-density calls plus one integration
// (typically 100-1000 calls); a fit takes some tens to a few hundred evaluations.
//
//   // Paper's particle-wall force density with gamma = 1:
//   // f(x) = exp(-lambda^alpha |x - (alpha - 1)|^alpha) on [0, inf)
//   Density pw{.parameter_names = {"alpha", "lambda"},
//              .log_density = [](double x, std::span<const double> p) {
//                return -std::pow(p[1] * std::abs(x - (p[0] - 1.0)), p[0]);
//              },
//              .breakpoints = [](std::span<const double> p) {
//                return std::vector<double>{p[0] - 1.0};
//              }};
//   FitResult r = fit_density({.density = pw, .samples = forces, .initial = {1.5, 1.0},
//                              .lower_bounds = {1.0, 1e-3}, .upper_bounds = {3.0, 10.0}});
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/fitting/fit_result.hpp"

namespace gcm::fitting {

/// An unnormalised density on [lower, upper).
struct Density {
  /// One name per parameter, unique and non-empty.
  std::vector<std::string> parameter_names = {};
  /// ln f(x; theta), -inf where f = 0. f must be >= 0 and integrable on the support.
  /// Working in logs keeps far-tail samples from underflowing.
  std::function<double(double x, std::span<const double> theta)> log_density = {};
  /// Support [lower, upper): lower finite, upper may be +inf.
  double lower = 0.0;
  double upper = std::numeric_limits<double>::infinity();
  /// Optional: points inside the support where f is not smooth (a kink such as
  /// |x - f0|^alpha at f0, or a sharp peak); the integral is split there.
  std::function<std::vector<double>(std::span<const double> theta)> breakpoints = {};
  /// The formula, for reports, e.g. "P(f) ~ f^(gamma-1) exp(-lambda^alpha |f - f0|^alpha)".
  std::string formula = {};
};

/// The samples and the start of one fit. The span must outlive the call.
struct DensityProblem {
  Density density = {};
  /// Raw samples, finite and inside [density.lower, density.upper).
  std::span<const double> samples = {};
  /// Start values, one per parameter; held parameters keep these values.
  std::vector<double> initial = {};
  /// Names of parameters held at their initial value.
  std::vector<std::string> fixed = {};
  /// Optional box for the parameters, one entry each (use -inf / +inf for no bound); empty
  /// means unbounded. Give bounds that keep f valid (e.g. gamma > 0): BOBYQA never
  /// evaluates outside them, while invalid points inside are only rejected.
  std::vector<double> lower_bounds = {};
  std::vector<double> upper_bounds = {};
};

/// NLopt algorithm for the maximisation.
enum class LikelihoodAlgorithm {
  bobyqa,   ///< NLOPT_LN_BOBYQA: quadratic models, few evaluations, needs a smooth objective
  subplex,  ///< NLOPT_LN_SBPLX: Nelder-Mead on subspaces, slower, tolerant of invalid regions
};
std::string to_string(LikelihoodAlgorithm algorithm);
/// Inverse of to_string; std::nullopt for any other string.
std::optional<LikelihoodAlgorithm> likelihood_algorithm_from_string(std::string_view name);

struct LikelihoodOptions {
  /// NLopt algorithm.
  LikelihoodAlgorithm algorithm = LikelihoodAlgorithm::bobyqa;
  /// NLopt stops when a step changes every parameter by less than this relative amount.
  /// Newton steps then finish the job, so NLopt need not be tight. (0, 1e-2]
  double relative_tolerance = 1e-7;
  /// Objective evaluations allowed to NLopt before no_convergence. [10, 1e7]
  int max_evaluations = 20000;
  /// Newton polish steps on the numerical Hessian after NLopt; the optimum is accepted
  /// when a Newton step moves every parameter by < 1e-3 of its standard error. [1, 100]
  int max_newton_steps = 10;
  /// Relative accuracy asked of the normalisation integral. The Hessian is built from
  /// differences of ln L, so integration noise times n must stay far below 1. [1e-14, 1e-4]
  double integration_tolerance = 1e-12;
  /// Subintervals of the adaptive integration workspace. [10, 1e6]
  int integration_intervals = 2000;
  /// Finite-difference step of the Hessian, in standard errors of each parameter (a first
  /// pass with relative steps 1e-4 estimates them). (0, 1]
  double hessian_step = 0.1;
  /// Rank test of the observed information: with its diagonal scaled to one, singular when
  /// its smallest eigenvalue < rank_tolerance x largest. (0, 1e-2]
  double rank_tolerance = 1e-10;

  /// Empty if valid, else a message naming the first bad field and its allowed range.
  std::string validate() const;
};

/// The normalisation integral Z(theta).
struct Normalisation {
  double value = kNaN;      ///< Z
  double abs_error = kNaN;  ///< GSL's error estimate
  bool ok = false;          ///< Z finite, > 0, and the integrator met (nearly) its tolerance
  std::string message;      ///< GSL's complaint when !ok
};

/// Z(theta) = int f dx over the support, split at the breakpoints.
Normalisation normalisation(const Density& density, std::span<const double> theta,
                            const LikelihoodOptions& options = {});

/// sum_i ln p(x_i; theta) with p normalised; NaN if the normalisation fails, -inf if a
/// sample has zero density.
double log_likelihood(const Density& density, std::span<const double> samples,
                      std::span<const double> theta, const LikelihoodOptions& options = {});

/// Maximum-likelihood fit. r2, reduced_chi2 and chi2 are NaN; log_likelihood, aic,
/// objective (= -log_likelihood), covariance and normal-quantile intervals are set.
/// A parameter whose optimum sits on a bound gets NaN error and interval (the normal
/// approximation does not hold there) and the message says so.
FitResult fit_density(const DensityProblem& problem, const LikelihoodOptions& options = {});

}  // namespace gcm::fitting
