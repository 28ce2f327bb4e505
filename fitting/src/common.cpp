#include "common.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace gcm::fitting::detail {

void disable_gsl_abort() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

double student_t_975(int dof) {
  if (dof < 1) return kNaN;
  return gsl_cdf_tdist_Pinv(0.975, static_cast<double>(dof));
}

double normal_975() {
  return gsl_cdf_ugaussian_Pinv(0.975);
}

std::string ParameterMap::init(const std::vector<std::string>& names,
                               const std::vector<std::string>& fixed,
                               std::span<const double> initial) {
  full_.assign(initial.begin(), initial.end());
  fixed_.assign(names.size(), false);
  free_index_.clear();
  for (const std::string& name : fixed) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) return "fixed parameter '" + name + "' is not a model parameter";
    const auto j = static_cast<std::size_t>(it - names.begin());
    if (fixed_[j]) return "fixed parameter '" + name + "' is listed twice";
    fixed_[j] = true;
  }
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (!fixed_[j]) free_index_.push_back(static_cast<int>(j));
  }
  return {};
}

std::span<const double> ParameterMap::expand(std::span<const double> free_values) {
  for (std::size_t k = 0; k < free_index_.size(); ++k) {
    full_[static_cast<std::size_t>(free_index_[k])] = free_values[k];
  }
  return full_;
}

std::vector<double> ParameterMap::free_initial() const {
  std::vector<double> values;
  values.reserve(free_index_.size());
  for (int j : free_index_) values.push_back(full_[static_cast<std::size_t>(j)]);
  return values;
}

std::string check_names(const std::vector<std::string>& names) {
  if (names.empty()) return "the model has no parameters";
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (names[j].empty()) return "parameter " + std::to_string(j) + " has an empty name";
    for (std::size_t i = 0; i < j; ++i) {
      if (names[i] == names[j]) return "parameter name '" + names[j] + "' is used twice";
    }
  }
  return {};
}

FitResult failed_result(FitStatus status, std::string message,
                        const std::vector<std::string>& names, const ParameterMap* map) {
  FitResult result;
  result.status = status;
  result.message = std::move(message);
  result.parameters.reserve(names.size());
  for (std::size_t j = 0; j < names.size(); ++j) {
    ParameterEstimate estimate;
    estimate.name = names[j];
    if (map != nullptr && static_cast<int>(j) < map->size() && map->is_fixed(static_cast<int>(j))) {
      estimate.fixed = true;
      estimate.value = map->full()[j];
    }
    result.parameters.push_back(std::move(estimate));
  }
  return result;
}

void fill_values(FitResult& result, const std::vector<std::string>& names, const ParameterMap& map,
                 std::span<const double> full_values) {
  result.parameters.clear();
  for (std::size_t j = 0; j < names.size(); ++j) {
    ParameterEstimate estimate;
    estimate.name = names[j];
    estimate.value = full_values[j];
    estimate.fixed = map.is_fixed(static_cast<int>(j));
    if (estimate.fixed) {
      estimate.std_error = 0.0;
      estimate.ci95_low = estimate.ci95_high = estimate.value;
      estimate.ci95_percent = 0.0;
    }
    result.parameters.push_back(std::move(estimate));
  }
  result.covariance.resize(0, 0);
}

void fill_estimates(FitResult& result, const std::vector<std::string>& names,
                    const ParameterMap& map, std::span<const double> full_values,
                    const Eigen::MatrixXd& free_covariance, double quantile) {
  fill_values(result, names, map, full_values);
  const auto p = static_cast<Eigen::Index>(names.size());
  result.covariance = Eigen::MatrixXd::Zero(p, p);
  for (int a = 0; a < map.free_count(); ++a) {
    for (int b = 0; b < map.free_count(); ++b) {
      result.covariance(map.free_index(a), map.free_index(b)) = free_covariance(a, b);
    }
  }
  result.quantile = quantile;
  for (int a = 0; a < map.free_count(); ++a) {
    ParameterEstimate& estimate = result.parameters[static_cast<std::size_t>(map.free_index(a))];
    const double variance = free_covariance(a, a);
    if (!(variance >= 0.0)) continue;  // NaN (not estimable) or negative (not a minimum)
    estimate.std_error = std::sqrt(variance);
    const double half_width = quantile * estimate.std_error;
    estimate.ci95_low = estimate.value - half_width;
    estimate.ci95_high = estimate.value + half_width;
    estimate.ci95_percent =
        estimate.value != 0.0 ? half_width / std::abs(estimate.value) * 100.0 : kNaN;
  }
}

std::string nlopt_message(int result) {
  const auto code = static_cast<nlopt_result>(result);
  switch (code) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stopval reached";
    case NLOPT_FTOL_REACHED:
      return "ftol reached";
    case NLOPT_XTOL_REACHED:
      return "xtol reached";
    case NLOPT_MAXEVAL_REACHED:
      return "max_evaluations reached";
    case NLOPT_MAXTIME_REACHED:
      return "time limit reached";
    case NLOPT_FAILURE:
      return "generic failure";
    case NLOPT_INVALID_ARGS:
      return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY:
      return "out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "round-off limited";
    case NLOPT_FORCED_STOP:
      return "forced stop";
    default:
      return "unknown result " + std::to_string(static_cast<int>(code));
  }
}

bool in_open_closed(double value, double low, double high) {
  return std::isfinite(value) && value > low && value <= high;
}

bool in_closed(double value, double low, double high) {
  return std::isfinite(value) && value >= low && value <= high;
}

}  // namespace gcm::fitting::detail
