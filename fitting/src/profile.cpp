#include "gcm/fitting/profile.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include "common.hpp"

namespace gcm::fitting {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Evaluates inner fits and remembers the best one seen: BOBYQA's own answer is not
// trusted blindly when some inner fits fail (an infinite objective distorts its model).
class ProfileTracker {
 public:
  ProfileTracker(const ProfileProblem& problem, ProfileResult& out)
      : problem_(problem), out_(out) {}

  double operator()(double value) {
    FitResult fit = problem_.inner(value);
    ++out_.inner_fits;
    const double objective = fit.ok() && std::isfinite(fit.objective) ? fit.objective : kInfinity;
    if (objective < best_objective_) {
      best_objective_ = objective;
      best_value_ = value;
      best_fit_ = std::move(fit);
    }
    return objective;
  }

  double best_objective() const { return best_objective_; }
  double best_value() const { return best_value_; }
  const FitResult& best_fit() const { return best_fit_; }

  std::exception_ptr error;

 private:
  const ProfileProblem& problem_;
  ProfileResult& out_;
  double best_objective_ = kInfinity;
  double best_value_ = kNaN;
  FitResult best_fit_;
};

struct NloptContext {
  ProfileTracker* tracker;
  nlopt_opt opt;
};

double nlopt_profile(unsigned n, const double* x, double* gradient, void* data) {
  (void)n;
  (void)gradient;
  auto& context = *static_cast<NloptContext*>(data);
  try {
    const double value = (*context.tracker)(x[0]);
    // BOBYQA needs finite values; a failed inner fit is made merely very bad.
    return std::isfinite(value) ? value : std::numeric_limits<double>::max();
  } catch (...) {
    context.tracker->error = std::current_exception();
    nlopt_force_stop(context.opt);
    return std::numeric_limits<double>::max();
  }
}

struct NloptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};

FitResult failure(FitStatus status, std::string message) {
  FitResult result;
  result.status = status;
  result.message = std::move(message);
  return result;
}

}  // namespace

std::string ProfileOptions::validate() const {
  if (grid_points < 3 || grid_points > 100000) return "grid_points must be in [3, 100000]";
  if (!detail::in_open_closed(relative_tolerance, 0.0, 1e-2)) {
    return "relative_tolerance must be in (0, 1e-2]";
  }
  if (max_evaluations < 1 || max_evaluations > 1000000) {
    return "max_evaluations must be in [1, 1e6]";
  }
  return {};
}

ProfileResult profile_fit(const ProfileProblem& problem, const ProfileOptions& options) {
  const detail::Stopwatch clock;
  ProfileResult out;
  if (std::string bad = options.validate(); !bad.empty()) {
    out.fit = failure(FitStatus::invalid_input, "profile options: " + bad);
    return out;
  }
  if (problem.parameter.empty() || !problem.inner || !problem.full) {
    out.fit = failure(FitStatus::invalid_input, "the profile needs a parameter, inner and full");
    return out;
  }
  if (!std::isfinite(problem.lower) || !std::isfinite(problem.upper) ||
      !(problem.lower < problem.upper)) {
    out.fit = failure(FitStatus::invalid_input, "the bracket of '" + problem.parameter +
                                                    "' must be finite with lower < upper");
    return out;
  }

  ProfileTracker tracker(problem, out);
  std::string refinement = "not run";
  const double width = problem.upper - problem.lower;
  try {
    // Coarse scan: robust against several local minima of the profile.
    const int grid = options.grid_points;
    for (int i = 0; i < grid; ++i) {
      const double value =
          i == grid - 1 ? problem.upper : problem.lower + width * i / static_cast<double>(grid - 1);
      const double objective = tracker(value);
      out.scan_values.push_back(value);
      out.scan_objectives.push_back(std::isfinite(objective) ? objective : kNaN);
    }
    if (!std::isfinite(tracker.best_objective())) {
      out.fit = failure(FitStatus::no_convergence,
                        "every inner fit over the bracket of '" + problem.parameter + "' failed");
      return out;
    }
    // Refinement within the neighbouring cells of the best node.
    const double cell = width / static_cast<double>(grid - 1);
    const double local_lower = std::max(problem.lower, tracker.best_value() - cell);
    const double local_upper = std::min(problem.upper, tracker.best_value() + cell);
    const std::unique_ptr<nlopt_opt_s, NloptDeleter> opt(nlopt_create(NLOPT_LN_BOBYQA, 1));
    if (opt) {
      NloptContext context{&tracker, opt.get()};
      nlopt_set_min_objective(opt.get(), nlopt_profile, &context);
      nlopt_set_lower_bounds1(opt.get(), local_lower);
      nlopt_set_upper_bounds1(opt.get(), local_upper);
      const double tolerance = options.relative_tolerance * width;
      nlopt_set_xtol_abs1(opt.get(), tolerance);
      nlopt_set_maxeval(opt.get(), options.max_evaluations);
      const double step = 0.25 * (local_upper - local_lower);
      nlopt_set_initial_step(opt.get(), &step);
      double x = tracker.best_value();
      double value = 0.0;
      // Any outcome is usable: the tracker holds the best point seen, grid included.
      refinement = detail::nlopt_message(nlopt_optimize(opt.get(), &x, &value));
      if (tracker.error) std::rethrow_exception(tracker.error);
    }
  } catch (const std::exception& e) {
    out.fit = failure(FitStatus::invalid_input, std::string("an inner fit threw: ") + e.what());
    return out;
  } catch (...) {
    out.fit = failure(FitStatus::invalid_input, "an inner fit threw a non-standard exception");
    return out;
  }

  out.optimum = tracker.best_value();
  out.objective = tracker.best_objective();
  out.inner = tracker.best_fit();
  const bool at_edge =
      out.optimum - problem.lower <= 1e-9 * width || problem.upper - out.optimum <= 1e-9 * width;
  try {
    out.fit = problem.full(out.optimum, out.inner);
  } catch (const std::exception& e) {
    out.fit = failure(FitStatus::invalid_input, std::string("the full fit threw: ") + e.what());
    return out;
  }
  const std::string profile_note = "profile of '" + problem.parameter + "' (" +
                                   std::to_string(out.inner_fits) +
                                   " inner fits, BOBYQA refinement: " + refinement + "), then ";
  out.fit.method = profile_note + out.fit.method;
  if (out.fit.ok()) {
    const double value = out.fit.value(problem.parameter);
    if (!(value >= problem.lower && value <= problem.upper)) {
      const std::vector<std::string> names = [&] {
        std::vector<std::string> list;
        for (const ParameterEstimate& p : out.fit.parameters) list.push_back(p.name);
        return list;
      }();
      FitResult left = detail::failed_result(
          FitStatus::no_convergence,
          "the full fit moved '" + problem.parameter + "' out of its bracket" +
              (at_edge ? " (the profile minimum is at the bracket edge: widen it)" : ""),
          names, nullptr);
      left.model = out.fit.model;
      left.method = out.fit.method;
      left.points = out.fit.points;
      left.free_parameters = out.fit.free_parameters;
      left.dof = out.fit.dof;
      out.fit = std::move(left);
    } else if (at_edge) {
      out.fit.message += "; note: the profile minimum is at the bracket edge";
    }
  }
  out.fit.seconds = clock.seconds();
  return out;
}

ProfileResult profile_least_squares(const LeastSquaresProblem& problem,
                                    const std::string& parameter, double lower, double upper,
                                    const LeastSquaresOptions& options,
                                    const ProfileOptions& profile_options) {
  const std::vector<std::string>& names = problem.model.parameter_names;
  const auto it = std::find(names.begin(), names.end(), parameter);
  if (it == names.end() ||
      std::find(problem.fixed.begin(), problem.fixed.end(), parameter) != problem.fixed.end() ||
      problem.initial.size() != names.size()) {
    ProfileResult out;
    out.fit = failure(FitStatus::invalid_input,
                      "profiled parameter '" + parameter +
                          "' must be a free model parameter and initial must have one value per "
                          "parameter");
    return out;
  }
  const auto index = static_cast<std::size_t>(it - names.begin());

  // Warm start: neighbouring profile values have nearby optima.
  std::vector<double> warm = problem.initial;
  ProfileProblem profile;
  profile.parameter = parameter;
  profile.lower = lower;
  profile.upper = upper;
  profile.inner = [&](double value) {
    LeastSquaresProblem held = problem;
    held.fixed.push_back(parameter);
    held.initial = warm;
    held.initial[index] = value;
    FitResult fit = fit_least_squares(held, options);
    if (!fit.ok()) {  // the warm start can be worse than the user's: try that too
      held.initial = problem.initial;
      held.initial[index] = value;
      fit = fit_least_squares(held, options);
    }
    if (fit.ok()) warm = fit.values();
    return fit;
  };
  profile.full = [&](double value, const FitResult& inner) {
    LeastSquaresProblem free = problem;
    free.initial = inner.values();
    free.initial[index] = value;
    return fit_least_squares(free, options);
  };
  return profile_fit(profile, profile_options);
}

}  // namespace gcm::fitting
