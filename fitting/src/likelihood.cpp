#include "gcm/fitting/likelihood.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <nlopt.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <initializer_list>
#include <limits>
#include <memory>
#include <stdexcept>

#include "common.hpp"

namespace gcm::fitting {
namespace {

using detail::in_closed;
using detail::in_open_closed;

// An integral whose error estimate is below this relative level is accepted even when
// GSL flags round-off or the subdivision limit: the tolerance asked for (1e-12 by
// default) is often beyond what extrapolation can certify near a singularity.
constexpr double kAcceptableIntegrationError = 1e-8;
// Newton's check accepts the optimum when no parameter would move by more than this
// many standard errors.
constexpr double kNewtonAcceptance = 1e-3;
// Relative step of the first Hessian pass, which only estimates the standard errors
// that set the second pass's steps.
constexpr double kFirstHessianStep = 1e-4;

struct WorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};
using IntegrationWorkspace = std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter>;

struct Integrand {
  const Density* density;
  std::span<const double> theta;
  double shift;  // exp(ln f - shift) keeps the integrand away from overflow and underflow
  long* evaluations;
  std::exception_ptr* error;
};

double integrand(double x, void* data) {
  auto& d = *static_cast<Integrand*>(data);
  if (*d.error) return 0.0;
  try {
    ++*d.evaluations;
    return std::exp(d.density->log_density(x, d.theta) - d.shift);
  } catch (...) {
    *d.error = std::current_exception();
    return 0.0;
  }
}

struct LogIntegral {
  double log_value = kNaN;  // ln Z
  double value = kNaN;      // Z exp(-shift)
  double abs_error = kNaN;  // of `value`
  bool ok = false;
  std::string message;
};

// ln Z(theta) with Z split at the density's breakpoints: QAGS on finite pieces and QAGIU
// on a tail to +inf; both use Wynn extrapolation, which handles integrable end-point
// singularities such as x^(gamma - 1).
LogIntegral log_integral(const Density& density, std::span<const double> theta, double shift,
                         const LikelihoodOptions& options, gsl_integration_workspace* workspace,
                         long* evaluations, std::exception_ptr* error) {
  std::vector<double> edges{density.lower};
  if (density.breakpoints) {
    std::vector<double> inner = density.breakpoints(theta);
    std::sort(inner.begin(), inner.end());
    for (double b : inner) {
      if (std::isfinite(b) && b > edges.back() && b < density.upper) edges.push_back(b);
    }
  }
  edges.push_back(density.upper);

  Integrand data{&density, theta, shift, evaluations, error};
  gsl_function function{integrand, &data};
  LogIntegral out;
  double total = 0.0, total_error = 0.0;
  int worst_status = GSL_SUCCESS;
  for (std::size_t piece = 0; piece + 1 < edges.size(); ++piece) {
    double value = 0.0, abs_error = 0.0;
    const auto limit = static_cast<std::size_t>(options.integration_intervals);
    const int status =
        std::isinf(edges[piece + 1])
            ? gsl_integration_qagiu(&function, edges[piece], 0.0, options.integration_tolerance,
                                    limit, workspace, &value, &abs_error)
            : gsl_integration_qags(&function, edges[piece], edges[piece + 1], 0.0,
                                   options.integration_tolerance, limit, workspace, &value,
                                   &abs_error);
    if (*error) {
      out.message = "the density threw";
      return out;
    }
    if (status != GSL_SUCCESS && worst_status == GSL_SUCCESS) worst_status = status;
    total += value;
    total_error += abs_error;
  }
  out.value = total;
  out.abs_error = total_error;
  const bool finite = std::isfinite(total) && std::isfinite(total_error) && total > 0.0;
  out.ok = finite && (worst_status == GSL_SUCCESS ||
                      ((worst_status == GSL_EROUND || worst_status == GSL_EMAXITER) &&
                       total_error <= kAcceptableIntegrationError * total));
  if (!out.ok) {
    out.message = !finite ? "the normalisation integral is not finite and positive"
                          : std::string("GSL integration: ") + gsl_strerror(worst_status);
    return out;
  }
  out.log_value = shift + std::log(total);
  return out;
}

IntegrationWorkspace make_workspace(const LikelihoodOptions& options) {
  return IntegrationWorkspace(
      gsl_integration_workspace_alloc(static_cast<std::size_t>(options.integration_intervals)));
}

// -ln L over the free parameters, with counters; +inf where it cannot be computed.
class NegativeLogLikelihood {
 public:
  NegativeLogLikelihood(const DensityProblem& problem, detail::ParameterMap& map,
                        const LikelihoodOptions& options)
      : problem_(problem), map_(map), options_(options), workspace_(make_workspace(options)) {}

  bool ready() const { return static_cast<bool>(workspace_); }

  double operator()(std::span<const double> free_values) {
    ++calls_;
    const std::span<const double> theta = map_.expand(free_values);
    double sum = 0.0;
    double largest = -std::numeric_limits<double>::infinity();
    for (double x : problem_.samples) {
      const double lf = problem_.density.log_density(x, theta);
      ++evaluations_;
      if (!std::isfinite(lf)) return std::numeric_limits<double>::infinity();
      sum += lf;
      largest = std::max(largest, lf);
    }
    const LogIntegral z = log_integral(problem_.density, theta, largest, options_, workspace_.get(),
                                       &evaluations_, &error);
    if (error) throw std::runtime_error("the density threw");
    if (!z.ok) {
      last_integration_problem = z.message;
      return std::numeric_limits<double>::infinity();
    }
    return -sum + static_cast<double>(problem_.samples.size()) * z.log_value;
  }

  long calls() const { return calls_; }
  long evaluations() const { return evaluations_; }
  std::exception_ptr error;
  std::string last_integration_problem;

 private:
  const DensityProblem& problem_;
  detail::ParameterMap& map_;
  const LikelihoodOptions& options_;
  IntegrationWorkspace workspace_;
  long calls_ = 0;
  long evaluations_ = 0;
};

struct NloptContext {
  NegativeLogLikelihood* objective;
  nlopt_opt opt;
  std::exception_ptr error;
};

double nlopt_objective(unsigned n, const double* x, double* gradient, void* data) {
  (void)gradient;  // derivative-free algorithms only
  auto& context = *static_cast<NloptContext*>(data);
  try {
    return (*context.objective)(std::span<const double>(x, n));
  } catch (...) {
    context.error = std::current_exception();
    nlopt_force_stop(context.opt);
    return std::numeric_limits<double>::infinity();
  }
}

struct NloptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};

struct NloptOutcome {
  nlopt_result code = NLOPT_FAILURE;
  double value = kNaN;
  std::exception_ptr error;
};

NloptOutcome run_nlopt(nlopt_algorithm algorithm, NegativeLogLikelihood& objective,
                       std::vector<double>& x, const std::vector<double>& lower,
                       const std::vector<double>& upper, const std::vector<double>& step,
                       const LikelihoodOptions& options, int max_evaluations) {
  NloptOutcome outcome;
  const std::unique_ptr<nlopt_opt_s, NloptDeleter> opt(
      nlopt_create(algorithm, static_cast<unsigned>(x.size())));
  if (!opt) return outcome;
  NloptContext context{&objective, opt.get(), nullptr};
  nlopt_set_min_objective(opt.get(), nlopt_objective, &context);
  nlopt_set_lower_bounds(opt.get(), lower.data());
  nlopt_set_upper_bounds(opt.get(), upper.data());
  nlopt_set_xtol_rel(opt.get(), options.relative_tolerance);
  nlopt_set_maxeval(opt.get(), max_evaluations);
  nlopt_set_initial_step(opt.get(), step.data());
  double value = kNaN;
  outcome.code = nlopt_optimize(opt.get(), x.data(), &value);
  outcome.value = value;
  outcome.error = context.error;
  return outcome;
}

// NLopt's outcomes mapped to "a usable optimum": tolerances met, or round-off limited
// (NLopt documents that the point is then typically still useful; the Newton check
// below decides).
bool nlopt_usable(nlopt_result code) {
  return code == NLOPT_SUCCESS || code == NLOPT_STOPVAL_REACHED || code == NLOPT_FTOL_REACHED ||
         code == NLOPT_XTOL_REACHED || code == NLOPT_ROUNDOFF_LIMITED;
}

// Gradient and Hessian of the objective by central differences with steps h.
struct Derivatives {
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
  bool finite = false;
};

Derivatives differentiate(NegativeLogLikelihood& objective, const std::vector<double>& x,
                          double centre, const std::vector<double>& h,
                          const std::vector<bool>& active) {
  const auto k = static_cast<Eigen::Index>(x.size());
  Derivatives d;
  d.gradient = Eigen::VectorXd::Zero(k);
  d.hessian = Eigen::MatrixXd::Zero(k, k);
  std::vector<double> probe = x;
  auto at = [&](Eigen::Index a, double sa, Eigen::Index b, double sb) {
    probe = x;
    probe[static_cast<std::size_t>(a)] += sa * h[static_cast<std::size_t>(a)];
    if (b >= 0) probe[static_cast<std::size_t>(b)] += sb * h[static_cast<std::size_t>(b)];
    return objective(probe);
  };
  for (Eigen::Index a = 0; a < k; ++a) {
    if (!active[static_cast<std::size_t>(a)]) continue;
    const double ha = h[static_cast<std::size_t>(a)];
    const double plus = at(a, 1.0, -1, 0.0), minus = at(a, -1.0, -1, 0.0);
    d.gradient(a) = (plus - minus) / (2.0 * ha);
    d.hessian(a, a) = (plus - 2.0 * centre + minus) / (ha * ha);
    for (Eigen::Index b = 0; b < a; ++b) {
      if (!active[static_cast<std::size_t>(b)]) continue;
      const double hb = h[static_cast<std::size_t>(b)];
      const double value =
          (at(a, 1.0, b, 1.0) - at(a, 1.0, b, -1.0) - at(a, -1.0, b, 1.0) + at(a, -1.0, b, -1.0)) /
          (4.0 * ha * hb);
      d.hessian(a, b) = d.hessian(b, a) = value;
    }
  }
  for (Eigen::Index a = 0; a < k; ++a) {
    if (!active[static_cast<std::size_t>(a)]) d.hessian(a, a) = 1.0;  // decoupled placeholder
  }
  d.finite = d.gradient.allFinite() && d.hessian.allFinite();
  return d;
}

enum class Curvature { positive, singular, indefinite };

Curvature classify(const Eigen::MatrixXd& hessian, double rank_tolerance) {
  const Eigen::VectorXd diagonal = hessian.diagonal();
  if (!(diagonal.minCoeff() > 0.0)) return Curvature::indefinite;
  const Eigen::VectorXd scale = diagonal.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = scale.asDiagonal() * hessian * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd lambda = eigen.eigenvalues();
  if (!(lambda.minCoeff() > 0.0)) return Curvature::indefinite;
  if (lambda.minCoeff() < rank_tolerance * lambda.maxCoeff()) return Curvature::singular;
  return Curvature::positive;
}

std::string sci(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

}  // namespace

std::string to_string(LikelihoodAlgorithm algorithm) {
  return algorithm == LikelihoodAlgorithm::bobyqa ? "bobyqa" : "subplex";
}

std::optional<LikelihoodAlgorithm> likelihood_algorithm_from_string(std::string_view name) {
  for (LikelihoodAlgorithm algorithm :
       {LikelihoodAlgorithm::bobyqa, LikelihoodAlgorithm::subplex}) {
    if (to_string(algorithm) == name) return algorithm;
  }
  return std::nullopt;
}

std::string LikelihoodOptions::validate() const {
  if (algorithm != LikelihoodAlgorithm::bobyqa && algorithm != LikelihoodAlgorithm::subplex) {
    return "algorithm must be bobyqa or subplex";
  }
  if (!in_open_closed(relative_tolerance, 0.0, 1e-2)) {
    return "relative_tolerance must be in (0, 1e-2]";
  }
  if (max_evaluations < 10 || max_evaluations > 10000000) {
    return "max_evaluations must be in [10, 1e7]";
  }
  if (max_newton_steps < 1 || max_newton_steps > 100) return "max_newton_steps must be in [1, 100]";
  if (!in_closed(integration_tolerance, 1e-14, 1e-4)) {
    return "integration_tolerance must be in [1e-14, 1e-4]";
  }
  if (integration_intervals < 10 || integration_intervals > 1000000) {
    return "integration_intervals must be in [10, 1e6]";
  }
  if (!in_open_closed(hessian_step, 0.0, 1.0)) return "hessian_step must be in (0, 1]";
  if (!in_open_closed(rank_tolerance, 0.0, 1e-2)) return "rank_tolerance must be in (0, 1e-2]";
  return {};
}

Normalisation normalisation(const Density& density, std::span<const double> theta,
                            const LikelihoodOptions& options) {
  detail::disable_gsl_abort();
  Normalisation result;
  if (std::string bad = options.validate(); !bad.empty()) {
    result.message = "options: " + bad;
    return result;
  }
  if (!density.log_density || !std::isfinite(density.lower) || !(density.upper > density.lower)) {
    result.message = "the density needs log_density and a support lower < upper, lower finite";
    return result;
  }
  const IntegrationWorkspace workspace = make_workspace(options);
  if (!workspace) {
    result.message = "GSL could not allocate the integration workspace";
    return result;
  }
  long evaluations = 0;
  std::exception_ptr error;
  const LogIntegral z =
      log_integral(density, theta, 0.0, options, workspace.get(), &evaluations, &error);
  result.value = z.value;
  result.abs_error = z.abs_error;
  result.ok = z.ok;
  result.message = z.message;
  return result;
}

double log_likelihood(const Density& density, std::span<const double> samples,
                      std::span<const double> theta, const LikelihoodOptions& options) {
  detail::disable_gsl_abort();
  if (!density.log_density || !options.validate().empty()) return kNaN;
  const IntegrationWorkspace workspace = make_workspace(options);
  if (!workspace) return kNaN;
  double sum = 0.0;
  double largest = -std::numeric_limits<double>::infinity();
  for (double x : samples) {
    const double lf = density.log_density(x, theta);
    if (std::isnan(lf)) return kNaN;
    sum += lf;
    largest = std::max(largest, lf);
  }
  if (!std::isfinite(largest)) largest = 0.0;
  long evaluations = 0;
  std::exception_ptr error;
  const LogIntegral z =
      log_integral(density, theta, largest, options, workspace.get(), &evaluations, &error);
  if (!z.ok) return kNaN;
  return sum - static_cast<double>(samples.size()) * z.log_value;
}

FitResult fit_density(const DensityProblem& problem, const LikelihoodOptions& options) {
  const detail::Stopwatch clock;
  detail::disable_gsl_abort();
  const Density& density = problem.density;
  const std::vector<std::string>& names = density.parameter_names;
  const std::size_t n = problem.samples.size();
  const std::string method = "maximum likelihood (NLopt " + to_string(options.algorithm) +
                             ", Newton check on the numerical Hessian, GSL QAGS/QAGIU "
                             "normalisation)";
  detail::ParameterMap map;
  bool map_ready = false;
  NegativeLogLikelihood* objective_ptr = nullptr;
  auto finish = [&](FitResult result) {
    result.model = density.formula;
    result.method = method;
    result.points = static_cast<int>(n);
    if (map_ready) {
      result.free_parameters = map.free_count();
      result.dof = static_cast<int>(n) - map.free_count();
    }
    if (objective_ptr != nullptr) {
      result.iterations = static_cast<int>(objective_ptr->calls());
      result.evaluations = static_cast<int>(objective_ptr->evaluations());
    }
    result.interval = IntervalQuantile::normal;
    result.seconds = clock.seconds();
    return result;
  };
  auto fail = [&](FitStatus status, std::string message) {
    return finish(
        detail::failed_result(status, std::move(message), names, map_ready ? &map : nullptr));
  };

  if (std::string bad = options.validate(); !bad.empty()) {
    return fail(FitStatus::invalid_input, "options: " + bad);
  }
  if (std::string bad = detail::check_names(names); !bad.empty()) {
    return fail(FitStatus::invalid_input, bad);
  }
  if (!density.log_density) return fail(FitStatus::invalid_input, "the density has no log_density");
  if (!std::isfinite(density.lower) || !(density.upper > density.lower)) {
    return fail(FitStatus::invalid_input, "the support must have a finite lower < upper");
  }
  const std::size_t p = names.size();
  if (problem.initial.size() != p) {
    return fail(FitStatus::invalid_input, "initial has " + std::to_string(problem.initial.size()) +
                                              " values for " + std::to_string(p) + " parameters");
  }
  for (const auto* bounds : {&problem.lower_bounds, &problem.upper_bounds}) {
    if (!bounds->empty() && bounds->size() != p) {
      return fail(FitStatus::invalid_input, "bounds need one entry per parameter");
    }
  }
  std::vector<double> lower(p, -std::numeric_limits<double>::infinity());
  std::vector<double> upper(p, std::numeric_limits<double>::infinity());
  if (!problem.lower_bounds.empty()) lower = problem.lower_bounds;
  if (!problem.upper_bounds.empty()) upper = problem.upper_bounds;
  for (std::size_t j = 0; j < p; ++j) {
    if (!std::isfinite(problem.initial[j])) {
      return fail(FitStatus::invalid_input, "initial value of '" + names[j] + "' is not finite");
    }
    if (std::isnan(lower[j]) || std::isnan(upper[j]) || !(lower[j] < upper[j])) {
      return fail(FitStatus::invalid_input, "bounds of '" + names[j] + "' need lower < upper");
    }
  }
  if (std::string bad = map.init(names, problem.fixed, problem.initial); !bad.empty()) {
    return fail(FitStatus::invalid_input, bad);
  }
  map_ready = true;
  for (std::size_t j = 0; j < p; ++j) {
    if (!map.is_fixed(static_cast<int>(j)) &&
        !(problem.initial[j] >= lower[j] && problem.initial[j] <= upper[j])) {
      return fail(FitStatus::invalid_input,
                  "initial value of '" + names[j] + "' is outside its bounds");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double x = problem.samples[i];
    if (!std::isfinite(x)) {
      return fail(FitStatus::invalid_input, "sample " + std::to_string(i) + " is not finite");
    }
    if (x < density.lower || x >= density.upper) {
      return fail(FitStatus::invalid_input,
                  "sample " + std::to_string(i) + " = " + sci(x) + " is outside the support");
    }
  }
  const int k = map.free_count();
  if (k == 0) return fail(FitStatus::invalid_input, "every parameter is fixed: nothing to fit");
  if (n <= static_cast<std::size_t>(k)) {
    return fail(FitStatus::too_few_points,
                std::to_string(n) + " samples for " + std::to_string(k) + " free parameters");
  }

  NegativeLogLikelihood objective(problem, map, options);
  if (!objective.ready()) {
    return fail(FitStatus::no_convergence, "GSL could not allocate the integration workspace");
  }
  objective_ptr = &objective;
  auto threw = [&](std::exception_ptr error) {
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      return fail(FitStatus::invalid_input, std::string("the density threw: ") + e.what());
    } catch (...) {
      return fail(FitStatus::invalid_input, "the density threw a non-standard exception");
    }
  };

  std::vector<double> x = map.free_initial();
  std::vector<double> free_lower, free_upper, step;
  for (int a = 0; a < k; ++a) {
    const auto j = static_cast<std::size_t>(map.free_index(a));
    free_lower.push_back(lower[j]);
    free_upper.push_back(upper[j]);
    double s = x[static_cast<std::size_t>(a)] != 0.0
                   ? 0.1 * std::abs(x[static_cast<std::size_t>(a)])
                   : 0.1;
    if (std::isfinite(upper[j] - lower[j])) s = std::min(s, 0.25 * (upper[j] - lower[j]));
    step.push_back(s);
  }
  double value = 0.0;
  try {
    value = objective(x);
  } catch (...) {
    return threw(objective.error ? objective.error : std::current_exception());
  }
  if (!std::isfinite(value)) {
    std::string why = objective.last_integration_problem.empty()
                          ? "a sample has zero or undefined density"
                          : objective.last_integration_problem;
    return fail(FitStatus::no_convergence,
                "the likelihood is not finite at the initial parameters (" + why + ")");
  }

  const nlopt_algorithm algorithm =
      options.algorithm == LikelihoodAlgorithm::bobyqa ? NLOPT_LN_BOBYQA : NLOPT_LN_SBPLX;
  NloptOutcome outcome = run_nlopt(algorithm, objective, x, free_lower, free_upper, step, options,
                                   options.max_evaluations);
  if (outcome.error) return threw(objective.error ? objective.error : outcome.error);
  if (!nlopt_usable(outcome.code)) {
    return fail(FitStatus::no_convergence, "NLopt: " + detail::nlopt_message(outcome.code));
  }
  const std::string nlopt_outcome = detail::nlopt_message(outcome.code);
  value = outcome.value;

  // Newton check and polish. BOBYQA can stop short when its quadratic model meets a
  // region where the objective is infinite; a Newton step on the numerical Hessian then
  // finishes the job, and passing its test certifies the optimum.
  std::vector<bool> active(static_cast<std::size_t>(k), true);
  std::vector<std::string> at_bound;
  Derivatives d;
  Eigen::VectorXd sigma_estimate;  // standard errors setting the Hessian steps
  Eigen::MatrixXd covariance;
  bool accepted = false;
  bool tried_subplex = false;
  enum class Failure { none, singular, indefinite, stalled };
  Failure failure = Failure::none;
  try {
    for (int newton = 0; newton <= options.max_newton_steps && !accepted; ++newton) {
      // Parameters on a bound are not at an interior optimum: excluded from the Hessian.
      at_bound.clear();
      std::vector<double> room(static_cast<std::size_t>(k));
      for (int a = 0; a < k; ++a) {
        const auto s = static_cast<std::size_t>(a);
        room[s] = std::min(x[s] - free_lower[s], free_upper[s] - x[s]);
        const double scale = std::max(std::abs(x[s]), 1e-2);
        active[s] = room[s] > 1e-9 * scale;
        if (!active[s]) at_bound.push_back(names[static_cast<std::size_t>(map.free_index(a))]);
      }
      // Pass 1 (once): small relative steps, to estimate the standard errors.
      std::vector<double> h(static_cast<std::size_t>(k));
      if (sigma_estimate.size() == 0) {
        for (std::size_t s = 0; s < h.size(); ++s) {
          h[s] = std::min(kFirstHessianStep * std::max(std::abs(x[s]), 1e-2), 0.5 * room[s]);
        }
        d = differentiate(objective, x, value, h, active);
        if (!d.finite || classify(d.hessian, options.rank_tolerance) != Curvature::positive) {
          if (!tried_subplex) {
            // Not at a clean minimum: restart with the derivative-free simplex, which
            // tolerates infinite regions, then check again.
            tried_subplex = true;
            outcome = run_nlopt(NLOPT_LN_SBPLX, objective, x, free_lower, free_upper, step, options,
                                options.max_evaluations);
            if (outcome.error) return threw(objective.error ? objective.error : outcome.error);
            value = objective(x);
            continue;
          }
          const Curvature c =
              d.finite ? classify(d.hessian, options.rank_tolerance) : Curvature::indefinite;
          failure = c == Curvature::singular ? Failure::singular : Failure::indefinite;
          break;
        }
        sigma_estimate = d.hessian.inverse().diagonal().cwiseSqrt();
      }
      // Pass 2: steps of hessian_step standard errors, where -ln L is quadratic to good
      // accuracy and integration noise is negligible against the curvature.
      for (std::size_t s = 0; s < h.size(); ++s) {
        const double wanted = options.hessian_step * sigma_estimate(static_cast<Eigen::Index>(s));
        h[s] = std::min(std::max(wanted, 1e-10 * std::max(std::abs(x[s]), 1.0)), 0.5 * room[s]);
      }
      d = differentiate(objective, x, value, h, active);
      const Curvature c =
          d.finite ? classify(d.hessian, options.rank_tolerance) : Curvature::indefinite;
      if (c != Curvature::positive) {
        failure = c == Curvature::singular ? Failure::singular : Failure::indefinite;
        break;
      }
      sigma_estimate = d.hessian.inverse().diagonal().cwiseSqrt();
      const Eigen::LLT<Eigen::MatrixXd> llt(d.hessian);
      Eigen::VectorXd newton_step = -llt.solve(d.gradient);
      covariance = llt.solve(Eigen::MatrixXd::Identity(k, k));
      bool small = true;
      for (int a = 0; a < k; ++a) {
        if (!active[static_cast<std::size_t>(a)]) {
          newton_step(a) = 0.0;
          continue;
        }
        if (std::abs(newton_step(a)) > kNewtonAcceptance * std::sqrt(covariance(a, a)))
          small = false;
      }
      if (small) {
        accepted = true;
        break;
      }
      // Damped Newton step inside the bounds.
      bool improved = false;
      for (double t = 1.0; t > 1e-3 && !improved; t *= 0.5) {
        std::vector<double> trial = x;
        for (int a = 0; a < k; ++a) {
          const auto s = static_cast<std::size_t>(a);
          trial[s] = std::clamp(x[s] + t * newton_step(a), free_lower[s], free_upper[s]);
        }
        const double trial_value = objective(trial);
        if (trial_value < value) {
          x = trial;
          value = trial_value;
          improved = true;
        }
      }
      if (!improved) {
        // Round-off: no step lowers -ln L. Accept if the step was within a tenth of the
        // standard errors, which no longer changes any reported digit of the intervals.
        bool tiny = true;
        for (int a = 0; a < k; ++a) {
          if (std::abs(newton_step(a)) > 0.1 * std::sqrt(covariance(a, a))) tiny = false;
        }
        if (tiny) {
          accepted = true;
        } else {
          failure = Failure::stalled;
        }
        break;
      }
    }
  } catch (...) {
    return threw(objective.error ? objective.error : std::current_exception());
  }

  const std::span<const double> expanded = map.expand(x);
  const std::vector<double> full(expanded.begin(), expanded.end());
  if (failure == Failure::singular) {
    FitResult result;
    detail::fill_values(result, names, map, full);
    result.status = FitStatus::singular;
    result.message =
        "the observed information is rank deficient at the optimum: the parameters are not "
        "identifiable from these samples";
    result.log_likelihood = -value;
    result.objective = value;
    return finish(std::move(result));
  }
  if (!accepted) {
    return fail(
        FitStatus::no_convergence,
        failure == Failure::indefinite
            ? "the final point is not a minimum of -ln L (Hessian not positive definite)"
            : "Newton check did not settle within max_newton_steps (NLopt: " + nlopt_outcome + ")");
  }

  for (int a = 0; a < k; ++a) {
    if (active[static_cast<std::size_t>(a)]) continue;
    covariance.row(a).setConstant(kNaN);
    covariance.col(a).setConstant(kNaN);
  }
  FitResult result;
  detail::fill_estimates(result, names, map, full, covariance, detail::normal_975());
  result.status = FitStatus::converged;
  result.log_likelihood = -value;
  result.objective = value;
  result.aic = 2.0 * k + 2.0 * value;
  result.message = "converged: NLopt " + nlopt_outcome + ", Newton check passed";
  if (!at_bound.empty()) {
    result.message += "; at a bound (no interval):";
    for (const std::string& name : at_bound) result.message += " " + name;
  }
  return finish(std::move(result));
}

}  // namespace gcm::fitting
