#pragma once
// Fits of the contact-force and contact-radius distributions (paper eqs. 5-8, docs/physics.md
// §6.4):
//
//   forces  P(f) ~ f^(gamma-1) exp(-lambda^alpha |f - f0|^alpha),           f = f / f_av
//   radii   P(a) ~ a^(3 gamma-1) exp(-lambda^alpha |a^3 - a0^3|^alpha),     a = a / a_av
//
// in four forms:
//
//   pp_force        free alpha, gamma; f0 = sqrt(alpha - 1), lambda = sqrt(alpha) - 1/2
//   pw_force        free alpha, lambda; f0 = alpha - 1, gamma = 1
//   free_force      free alpha, gamma, lambda, f0
//   contact_radius  free alpha, gamma, lambda, a0 (the reductions do not hold for radii)
//
// Each is fitted twice. (1) Maximum likelihood on the raw samples (fitting::fit_density,
// normalisation integrated numerically: the reductions do not force the mean to 1),
// within the bounds below; these are the estimates the report and the laws use.
// (2) Least squares on the density-normalised histogram, with a free amplitude C and
// Poisson weights sigma_k = sqrt(max(n_k, 1)) / (n w), for comparison. A coarse grid over
// the shape parameters (amplitude solved in closed form at each node) starts (2), and the
// better of (2) and the grid starts (1).
//
// Bounds (also the grid's box): alpha [1, 4] for pp_force (sqrt(alpha - 1)), [0.5, 5]
// otherwise; gamma [0.05, 10]; lambda [0.01, 50]; f0 [0, 5]; a0 [0, 3]. An estimate on a
// bound has no interval (fitting's rule) and the message says so.
//
// Cost: ML evaluations are O(samples) each and a fit takes some 100-400 of them, hence
// the optional deterministic subsample (every (n / max)-th sample in contact order).
#include <span>
#include <string>
#include <vector>

#include "gcm/analysis/histogram.hpp"
#include "gcm/fitting/fit_result.hpp"
#include "gcm/fitting/likelihood.hpp"

namespace gcm::analysis {

enum class DistributionForm { pp_force, pw_force, free_force, contact_radius };

/// "pp_force", "pw_force", "free_force", "contact_radius".
std::string to_string(DistributionForm form);

/// Free parameters in model order: pp_force {alpha, gamma}, pw_force {alpha, lambda},
/// free_force {alpha, gamma, lambda, f0}, contact_radius {alpha, gamma, lambda, a0}.
std::vector<std::string> parameter_names(DistributionForm form);

/// The formula, e.g. "P(f) ~ f^(gamma-1) exp(-lambda^alpha |f - f0|^alpha), f0 = ...".
std::string formula(DistributionForm form);

/// All four shape parameters, the reduced ones derived from the free ones.
struct ShapeParameters {
  double alpha = 0.0;
  double gamma = 0.0;
  double lambda = 0.0;
  double shift = 0.0;  ///< f0 (forces) or a0 (radii)
};
ShapeParameters shape_parameters(DistributionForm form, std::span<const double> free);

/// ln of the unnormalised density at x >= 0 (-inf where it is 0; NaN outside the domain,
/// e.g. alpha < 1 for pp_force).
double log_density(DistributionForm form, double x, std::span<const double> free);

/// The density for fitting::fit_density, support [0, inf), breakpoint at f0 (a0).
fitting::Density density(DistributionForm form);

struct DistributionFitOptions {
  /// Fewer samples: nothing is fitted (status too_few_points). >= 10
  int min_samples = 50;
  /// Likelihood subsample size; 0 = all samples. 0 or >= min_samples
  int max_samples = 10000;
  /// Likelihood evaluations allowed to NLopt (a fit that needs more is far from the
  /// family, e.g. parameters running to their bounds). [10, 1e7]
  int max_evaluations = 3000;
};

struct DistributionFit {
  DistributionForm form = DistributionForm::pp_force;
  fitting::FitResult likelihood{};  ///< maximum likelihood on the raw samples
  fitting::FitResult histogram{};   ///< least squares on the histogram; parameters C first
  int samples = 0;                  ///< in the network
  int samples_used = 0;             ///< by the likelihood fit
  /// ln of the normalisation integral at the likelihood estimate (NaN unless converged):
  /// the fitted density is exp(log_density - log_normalisation).
  double log_normalisation = fitting::kNaN;
};

/// Fits `form` to samples (already divided by their mean, all > 0) and their histogram.
/// Never throws for numerical trouble: statuses say what happened.
DistributionFit fit_distribution(DistributionForm form, std::span<const double> samples,
                                 const Histogram& histogram,
                                 const DistributionFitOptions& options = {});

/// The fitted, normalised density at x; NaN unless the likelihood fit converged.
double fitted_density(const DistributionFit& fit, double x);

/// The least-squares histogram model C exp(log_density) at x; NaN unless it converged.
double fitted_histogram_density(const DistributionFit& fit, double x);

/// A systematic sample of m = max_samples values: indices floor(k n / m), k = 0 ... m - 1
/// (all values when m == 0 or m >= n). Deterministic and spread over the whole input. O(m).
std::vector<double> systematic_subsample(std::span<const double> values, int max_samples);

}  // namespace gcm::analysis
