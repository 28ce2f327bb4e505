#include "gcm/fitting/least_squares.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <initializer_list>
#include <limits>
#include <memory>
#include <numbers>

#include "common.hpp"

namespace gcm::fitting {
namespace {

using detail::in_closed;
using detail::in_open_closed;

// Residuals and Jacobian of chi2 in the free parameters, shared by the GSL callbacks
// and the final covariance.
class Residuals {
 public:
  Residuals(const LeastSquaresProblem& problem, const detail::ParameterMap& map,
            const LeastSquaresOptions& options)
      : model_(problem.model),
        x_(problem.x),
        y_(problem.y),
        map_(map),
        step_(options.finite_difference_step),
        weight_(problem.x.size(), 1.0),
        full_(map.full()),
        gradient_(map.full().size()) {
    for (std::size_t i = 0; i < problem.sigma.size(); ++i) weight_[i] = 1.0 / problem.sigma[i];
  }

  long evaluations() const { return evaluations_; }
  const std::vector<double>& weight() const { return weight_; }

  /// Weighted residuals (f - y) / sigma; returns the index of the first non-finite one, or -1.
  long evaluate(std::span<const double> free_values, std::span<double> out) {
    set_free(free_values);
    long first_bad = -1;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      out[i] = (model_value(i, full_) - y_[i]) * weight_[i];
      if (!std::isfinite(out[i]) && first_bad < 0) first_bad = static_cast<long>(i);
    }
    return first_bad;
  }

  /// Weighted Jacobian d r_i / d p_free_k (row-major into `set(i, k, value)`).
  template <typename Setter>
  void jacobian(std::span<const double> free_values, Setter&& set) {
    set_free(free_values);
    const int k_count = map_.free_count();
    if (model_.gradient) {
      for (std::size_t i = 0; i < x_.size(); ++i) {
        model_.gradient(x_[i], full_, gradient_);
        ++evaluations_;
        for (int k = 0; k < k_count; ++k) {
          set(i, k, gradient_[static_cast<std::size_t>(map_.free_index(k))] * weight_[i]);
        }
      }
      return;
    }
    // Central differences; one-sided where the model is undefined on one side (a trial
    // value beyond a domain edge such as x_c > x).
    std::vector<double> centre(x_.size());
    for (std::size_t i = 0; i < x_.size(); ++i) centre[i] = model_value(i, full_);
    std::vector<double> shifted = full_;
    for (int k = 0; k < k_count; ++k) {
      const auto j = static_cast<std::size_t>(map_.free_index(k));
      const double p = full_[j];
      const double h = step_ * (std::abs(p) + step_);
      shifted[j] = p + h;
      const double h_plus = shifted[j] - p;  // the step actually represented
      std::vector<double> plus(x_.size()), minus(x_.size());
      for (std::size_t i = 0; i < x_.size(); ++i) plus[i] = model_value(i, shifted);
      shifted[j] = p - h;
      const double h_minus = p - shifted[j];
      for (std::size_t i = 0; i < x_.size(); ++i) minus[i] = model_value(i, shifted);
      shifted[j] = p;
      for (std::size_t i = 0; i < x_.size(); ++i) {
        double derivative = 0.0;
        if (std::isfinite(plus[i]) && std::isfinite(minus[i])) {
          derivative = (plus[i] - minus[i]) / (h_plus + h_minus);
        } else if (std::isfinite(plus[i])) {
          derivative = (plus[i] - centre[i]) / h_plus;
        } else if (std::isfinite(minus[i])) {
          derivative = (centre[i] - minus[i]) / h_minus;
        }
        set(i, k, derivative * weight_[i]);
      }
    }
  }

  /// An exception thrown by the model inside a GSL callback, kept until GSL returns.
  std::exception_ptr error;

 private:
  double model_value(std::size_t i, std::span<const double> p) {
    ++evaluations_;
    return model_.value(x_[i], p);
  }

  void set_free(std::span<const double> free_values) {
    for (int k = 0; k < map_.free_count(); ++k) {
      full_[static_cast<std::size_t>(map_.free_index(k))] =
          free_values[static_cast<std::size_t>(k)];
    }
  }

  const Model& model_;
  std::span<const double> x_;
  std::span<const double> y_;
  const detail::ParameterMap& map_;
  double step_;
  std::vector<double> weight_;
  std::vector<double> full_;
  std::vector<double> gradient_;
  long evaluations_ = 0;
};

std::vector<double> to_vector(const gsl_vector* v) {
  std::vector<double> out(v->size);
  for (std::size_t i = 0; i < v->size; ++i) out[i] = gsl_vector_get(v, i);
  return out;
}

// GSL's trust-region test computes rho from ||f(x + dx)||; a NaN there makes every
// comparison false and the step is *accepted*. A residual that cannot be computed is
// therefore replaced by a finite value larger than any real one, so the step is rejected.
double unusable_residual(std::size_t n) {
  return std::sqrt(std::numeric_limits<double>::max()) / static_cast<double>(n + 1);
}

int gsl_residuals(const gsl_vector* v, void* data, gsl_vector* f) {
  auto& residuals = *static_cast<Residuals*>(data);
  try {
    std::vector<double> out(f->size);
    residuals.evaluate(to_vector(v), out);
    const double unusable = unusable_residual(f->size);
    for (std::size_t i = 0; i < f->size; ++i) {
      gsl_vector_set(f, i, std::isfinite(out[i]) ? out[i] : unusable);
    }
    return GSL_SUCCESS;
  } catch (...) {
    residuals.error = std::current_exception();
    return GSL_EBADFUNC;
  }
}

int gsl_jacobian(const gsl_vector* v, void* data, gsl_matrix* jac) {
  auto& residuals = *static_cast<Residuals*>(data);
  try {
    residuals.jacobian(to_vector(v), [jac](std::size_t i, int k, double value) {
      gsl_matrix_set(jac, i, static_cast<std::size_t>(k), value);
    });
    return GSL_SUCCESS;
  } catch (...) {
    residuals.error = std::current_exception();
    return GSL_EBADFUNC;
  }
}

// max_j |J_j . r| / (|J_j| |r|): the cosine between the residual vector and the Jacobian
// columns, zero at a stationary point whatever the units of the parameters and data.
double cosine_test(const gsl_matrix* jac, const gsl_vector* r) {
  double r_norm = 0.0;
  for (std::size_t i = 0; i < r->size; ++i) r_norm += gsl_vector_get(r, i) * gsl_vector_get(r, i);
  r_norm = std::sqrt(r_norm);
  if (r_norm == 0.0) return 0.0;
  double worst = 0.0;
  for (std::size_t j = 0; j < jac->size2; ++j) {
    double dot = 0.0, column = 0.0;
    for (std::size_t i = 0; i < jac->size1; ++i) {
      const double a = gsl_matrix_get(jac, i, j);
      dot += a * gsl_vector_get(r, i);
      column += a * a;
    }
    if (column > 0.0) worst = std::max(worst, std::abs(dot) / (std::sqrt(column) * r_norm));
  }
  return worst;
}

bool small_step(const gsl_vector* dx, const gsl_vector* x, double tolerance) {
  for (std::size_t i = 0; i < x->size; ++i) {
    if (std::abs(gsl_vector_get(dx, i)) >
        tolerance * (std::abs(gsl_vector_get(x, i)) + tolerance)) {
      return false;
    }
  }
  return true;
}

// |r| below this fraction of |W y| is a zero-residual fit: no real data are reproduced to
// 12 significant digits, while rounding in the model leaves ~1e-15.
constexpr double kZeroResidual = 1e-12;

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};

std::string sci(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

}  // namespace

std::string to_string(TrustRegionMethod method) {
  return method == TrustRegionMethod::levenberg_marquardt ? "levenberg_marquardt"
                                                          : "levenberg_marquardt_geodesic";
}

std::optional<TrustRegionMethod> trust_region_method_from_string(std::string_view name) {
  for (TrustRegionMethod method :
       {TrustRegionMethod::levenberg_marquardt, TrustRegionMethod::levenberg_marquardt_geodesic}) {
    if (to_string(method) == name) return method;
  }
  return std::nullopt;
}

std::string LeastSquaresOptions::validate() const {
  if (method != TrustRegionMethod::levenberg_marquardt &&
      method != TrustRegionMethod::levenberg_marquardt_geodesic) {
    return "method must be levenberg_marquardt or levenberg_marquardt_geodesic";
  }
  if (max_iterations < 1 || max_iterations > 1000000) return "max_iterations must be in [1, 1e6]";
  if (!in_open_closed(gradient_tolerance, 0.0, 1e-2)) {
    return "gradient_tolerance must be in (0, 1e-2]";
  }
  if (!in_open_closed(step_tolerance, 0.0, 1e-3)) return "step_tolerance must be in (0, 1e-3]";
  if (!in_closed(roundoff_tolerance, gradient_tolerance, 1e-2)) {
    return "roundoff_tolerance must be in [gradient_tolerance, 1e-2]";
  }
  if (!in_open_closed(max_acceleration_ratio, 0.0, 1.0)) {
    return "max_acceleration_ratio must be in (0, 1]";
  }
  if (!in_open_closed(finite_difference_step, 0.0, 0.1)) {
    return "finite_difference_step must be in (0, 0.1]";
  }
  if (!in_open_closed(rank_tolerance, 0.0, 1e-2)) return "rank_tolerance must be in (0, 1e-2]";
  return {};
}

FitResult fit_least_squares(const LeastSquaresProblem& problem,
                            const LeastSquaresOptions& options) {
  const detail::Stopwatch clock;
  detail::disable_gsl_abort();
  const Model& model = problem.model;
  const std::vector<std::string>& names = model.parameter_names;
  const std::size_t n = problem.x.size();
  const bool weighted = !problem.sigma.empty();
  const bool analytic = static_cast<bool>(model.gradient);
  std::string method = "least squares (GSL trust region, ";
  method += options.method == TrustRegionMethod::levenberg_marquardt
                ? "Levenberg-Marquardt"
                : "Levenberg-Marquardt with geodesic acceleration";
  method += analytic ? ", analytic Jacobian)" : ", central-difference Jacobian)";

  detail::ParameterMap map;
  bool map_ready = false;
  int iteration = 0;
  const Residuals* counters = nullptr;
  auto finish = [&](FitResult result) {
    if (result.iterations == 0) result.iterations = iteration;
    if (result.evaluations == 0 && counters != nullptr) {
      result.evaluations = static_cast<int>(counters->evaluations());
    }
    result.model = model.formula;
    result.method = method;
    result.points = static_cast<int>(n);
    if (map_ready) {
      result.free_parameters = map.free_count();
      result.dof = static_cast<int>(n) - map.free_count();
    }
    result.interval = IntervalQuantile::student_t;
    result.seconds = clock.seconds();
    return result;
  };
  auto fail = [&](FitStatus status, std::string message) {
    return finish(
        detail::failed_result(status, std::move(message), names, map_ready ? &map : nullptr));
  };

  // Input checks: every problem is reported by name, none aborts.
  if (std::string bad = options.validate(); !bad.empty()) {
    return fail(FitStatus::invalid_input, "options: " + bad);
  }
  if (std::string bad = detail::check_names(names); !bad.empty()) {
    return fail(FitStatus::invalid_input, bad);
  }
  if (!model.value) return fail(FitStatus::invalid_input, "the model has no value function");
  if (problem.initial.size() != names.size()) {
    return fail(FitStatus::invalid_input, "initial has " + std::to_string(problem.initial.size()) +
                                              " values for " + std::to_string(names.size()) +
                                              " parameters");
  }
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (!std::isfinite(problem.initial[j])) {
      return fail(FitStatus::invalid_input, "initial value of '" + names[j] + "' is not finite");
    }
  }
  if (std::string bad = map.init(names, problem.fixed, problem.initial); !bad.empty()) {
    return fail(FitStatus::invalid_input, bad);
  }
  map_ready = true;
  if (problem.y.size() != n) {
    return fail(FitStatus::invalid_input, "x has " + std::to_string(n) + " points but y has " +
                                              std::to_string(problem.y.size()));
  }
  if (weighted && problem.sigma.size() != n) {
    return fail(FitStatus::invalid_input, "sigma has " + std::to_string(problem.sigma.size()) +
                                              " entries for " + std::to_string(n) + " points");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(problem.x[i]) || !std::isfinite(problem.y[i])) {
      return fail(FitStatus::invalid_input, "data point " + std::to_string(i) + " is not finite");
    }
    if (weighted && !(std::isfinite(problem.sigma[i]) && problem.sigma[i] > 0.0)) {
      return fail(FitStatus::invalid_input,
                  "sigma of point " + std::to_string(i) + " must be finite and > 0");
    }
  }
  const int k = map.free_count();
  if (k == 0) return fail(FitStatus::invalid_input, "every parameter is fixed: nothing to fit");
  if (n <= static_cast<std::size_t>(k)) {
    return fail(FitStatus::too_few_points, std::to_string(n) + " points for " + std::to_string(k) +
                                               " free parameters (need at least " +
                                               std::to_string(k + 1) + ")");
  }

  Residuals residuals(problem, map, options);
  counters = &residuals;
  const std::vector<double> start = map.free_initial();
  std::vector<double> r(n);
  try {
    if (const long bad = residuals.evaluate(start, r); bad >= 0) {
      return fail(
          FitStatus::no_convergence,
          "the model is not finite at the initial parameters (point " + std::to_string(bad) +
              ", x = " + sci(problem.x[static_cast<std::size_t>(bad)]) + "): a hopeless start");
    }
  } catch (const std::exception& e) {
    return fail(FitStatus::invalid_input, std::string("the model threw: ") + e.what());
  }

  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = gsl_residuals;
  fdf.df = gsl_jacobian;
  fdf.fvv = nullptr;  // GSL differences f along the step for the geodesic correction
  fdf.n = n;
  fdf.p = static_cast<std::size_t>(k);
  fdf.params = &residuals;
  gsl_multifit_nlinear_parameters parameters = gsl_multifit_nlinear_default_parameters();
  parameters.trs = options.method == TrustRegionMethod::levenberg_marquardt
                       ? gsl_multifit_nlinear_trs_lm
                       : gsl_multifit_nlinear_trs_lmaccel;
  parameters.avmax = options.max_acceleration_ratio;
  const std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> workspace(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &parameters, n,
                                 static_cast<std::size_t>(k)));
  if (!workspace) return fail(FitStatus::no_convergence, "GSL could not allocate its workspace");
  gsl_multifit_nlinear_workspace* w = workspace.get();

  const gsl_vector_const_view start_view =
      gsl_vector_const_view_array(start.data(), static_cast<std::size_t>(k));
  int status = gsl_multifit_nlinear_init(&start_view.vector, &fdf, w);
  auto callback_failure = [&](int code) {
    if (residuals.error) {
      try {
        std::rethrow_exception(residuals.error);
      } catch (const std::exception& e) {
        return fail(FitStatus::invalid_input, std::string("the model threw: ") + e.what());
      } catch (...) {
        return fail(FitStatus::invalid_input, "the model threw a non-standard exception");
      }
    }
    return fail(FitStatus::no_convergence, std::string("GSL: ") + gsl_strerror(code));
  };
  if (status != GSL_SUCCESS) return callback_failure(status);

  // Where a failed fit was heading: parameters running off (an exponent to 0 with an
  // amplitude and an offset to +-infinity) mean the data do not have the model's shape,
  // which the bare failure would not tell.
  auto last_iterate = [&] {
    std::string text = "; last iterate";
    for (int free = 0; free < k; ++free) {
      text += (free == 0 ? " " : ", ") + names[static_cast<std::size_t>(map.free_index(free))] +
              " = " + sci(gsl_vector_get(w->x, static_cast<std::size_t>(free)));
    }
    return text;
  };

  // Iterate with our own stopping rules: GSL's gradient test is absolute when chi2 < 2
  // and its step test alone can stop on a slow stretch far from the optimum.
  // A model that reproduces the data to round-off (synthetic, noise-free data) has a
  // residual made of rounding noise, whose cosine with the Jacobian is meaningless.
  double data_norm = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double wy = problem.y[i] * residuals.weight()[i];
    data_norm += wy * wy;
  }
  data_norm = std::sqrt(data_norm);
  auto zero_residual = [&] { return gsl_blas_dnrm2(w->f) <= kZeroResidual * data_norm; };
  bool converged = false;
  std::string criterion;
  double cosine = cosine_test(w->J, w->f);
  if (cosine <= options.gradient_tolerance || zero_residual()) {
    converged = true;
    criterion = "the start is already an optimum";
  }
  while (!converged && iteration < options.max_iterations) {
    status = gsl_multifit_nlinear_iterate(w);
    ++iteration;
    if (status == GSL_ENOPROG) {
      cosine = cosine_test(w->J, w->f);
      if (zero_residual()) {
        converged = true;
        criterion = "the model reproduces the data to round-off";
        break;
      }
      if (cosine <= options.roundoff_tolerance) {
        converged = true;
        criterion = "round-off limited: no step lowers chi2 and the cosine test is " + sci(cosine);
        break;
      }
      return fail(FitStatus::no_convergence,
                  "no step lowers chi2 after " + std::to_string(iteration) +
                      " iterations, away from a stationary point (cosine " + sci(cosine) + ")" +
                      last_iterate());
    }
    if (status != GSL_SUCCESS) return callback_failure(status);
    cosine = cosine_test(w->J, w->f);
    if (cosine <= options.gradient_tolerance) {
      converged = true;
      criterion = "cosine test " + sci(cosine) + " <= gradient_tolerance";
    } else if (zero_residual()) {
      converged = true;
      criterion = "the model reproduces the data to round-off";
    } else if (small_step(w->dx, w->x, options.step_tolerance) &&
               cosine <= options.roundoff_tolerance) {
      converged = true;
      criterion = "step below step_tolerance, cosine test " + sci(cosine);
    }
  }
  if (!converged) {
    return fail(FitStatus::no_convergence,
                "max_iterations = " + std::to_string(options.max_iterations) +
                    " reached (cosine test " + sci(cosine) + ")" + last_iterate());
  }

  // The optimum: residuals and Jacobian recomputed at the final point.
  const std::vector<double> solution = to_vector(w->x);
  Eigen::MatrixXd jac(static_cast<Eigen::Index>(n), k);
  try {
    residuals.evaluate(solution, r);
    residuals.jacobian(solution, [&jac](std::size_t i, int c, double value) {
      jac(static_cast<Eigen::Index>(i), c) = value;
    });
  } catch (const std::exception& e) {
    return fail(FitStatus::invalid_input, std::string("the model threw: ") + e.what());
  }
  const std::span<const double> expanded = map.expand(solution);
  const std::vector<double> full(expanded.begin(), expanded.end());

  FitResult result;
  result.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  result.evaluations = static_cast<int>(residuals.evaluations());
  double chi2 = 0.0;
  for (double value : r) chi2 += value * value;
  result.chi2 = chi2;
  result.objective = chi2;
  const int dof = static_cast<int>(n) - k;
  result.reduced_chi2 = chi2 / dof;

  const std::vector<double>& weight = residuals.weight();
  double sum_w2 = 0.0, sum_w2y = 0.0, sum_log_w = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum_w2 += weight[i] * weight[i];
    sum_w2y += weight[i] * weight[i] * problem.y[i];
    sum_log_w += std::log(weight[i]);
  }
  const double mean = sum_w2y / sum_w2;
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    total += weight[i] * weight[i] * (problem.y[i] - mean) * (problem.y[i] - mean);
  }
  result.r2 = total > 0.0 ? 1.0 - chi2 / total : kNaN;
  const double dn = static_cast<double>(n);
  const bool absolute = weighted && options.absolute_sigma;
  if (absolute) {
    result.log_likelihood = -0.5 * dn * std::log(2.0 * std::numbers::pi) + sum_log_w - 0.5 * chi2;
    result.aic = 2.0 * k - 2.0 * result.log_likelihood;
  } else {
    // The error scale is estimated too (its MLE is chi2 / n): one more parameter.
    result.log_likelihood =
        -0.5 * dn * (std::log(2.0 * std::numbers::pi * chi2 / dn) + 1.0) + sum_log_w;
    result.aic = 2.0 * (k + 1) - 2.0 * result.log_likelihood;
  }

  // Covariance from the SVD of the Jacobian with unit columns, so that the rank test
  // measures collinearity, not the parameters' units.
  const Eigen::VectorXd norms = jac.colwise().norm();
  bool singular = !norms.allFinite() || norms.minCoeff() == 0.0;
  Eigen::MatrixXd covariance;
  if (!singular) {
    const Eigen::MatrixXd scaled = jac * norms.cwiseInverse().asDiagonal();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinV);
    const Eigen::VectorXd s = svd.singularValues();
    singular = !(s.minCoeff() >= options.rank_tolerance * s.maxCoeff());
    if (!singular) {
      const Eigen::MatrixXd v = svd.matrixV() * s.cwiseInverse().asDiagonal();
      const Eigen::MatrixXd unscaled = v * v.transpose();
      covariance = norms.cwiseInverse().asDiagonal() * unscaled * norms.cwiseInverse().asDiagonal();
      if (!absolute) covariance *= result.reduced_chi2;
    }
  }
  if (singular) {
    detail::fill_values(result, names, map, full);
    result.status = FitStatus::singular;
    result.message = "converged (" + criterion +
                     "), but the Jacobian is rank deficient at the optimum: the parameters are "
                     "not identifiable from these data";
    return finish(std::move(result));
  }
  detail::fill_estimates(result, names, map, full, covariance, detail::student_t_975(dof));
  result.status = FitStatus::converged;
  result.message =
      "converged: " + criterion + " after " + std::to_string(result.iterations) + " iterations";
  return finish(std::move(result));
}

}  // namespace gcm::fitting
