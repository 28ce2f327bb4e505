#pragma once
// Helpers shared by the fitters (not installed): parameter bookkeeping between
// the full model vector and the free subset the optimisers see, validation of
// names, quantiles and the filling of FitResult.
#include <Eigen/Core>
#include <chrono>
#include <span>
#include <string>
#include <vector>

#include "gcm/fitting/fit_result.hpp"

namespace gcm::fitting::detail {

/// GSL's default handler aborts the process; gcm maps GSL status codes itself.
/// Idempotent and thread-safe; called by every entry point that uses GSL.
void disable_gsl_abort();

/// Two-sided 95 % critical values.
double student_t_975(int dof);
double normal_975();

/// Which model parameters are estimated, and how the free vector maps into the full one.
class ParameterMap {
 public:
  /// Fails (returns a message) on unknown or repeated names in `fixed`.
  std::string init(const std::vector<std::string>& names, const std::vector<std::string>& fixed,
                   std::span<const double> initial);

  int size() const { return static_cast<int>(full_.size()); }
  int free_count() const { return static_cast<int>(free_index_.size()); }
  /// Model index of the k-th free parameter.
  int free_index(int k) const { return free_index_[static_cast<std::size_t>(k)]; }
  bool is_fixed(int j) const { return fixed_[static_cast<std::size_t>(j)]; }
  /// Full vector with the free entries replaced by `free_values`.
  std::span<const double> expand(std::span<const double> free_values);
  std::vector<double> free_initial() const;
  const std::vector<double>& full() const { return full_; }

 private:
  std::vector<double> full_;
  std::vector<int> free_index_;
  std::vector<bool> fixed_;
};

/// Empty if names are non-empty and unique, else a message.
std::string check_names(const std::vector<std::string>& names);

/// A result that estimated nothing: every value NaN (held ones keep their value).
FitResult failed_result(FitStatus status, std::string message,
                        const std::vector<std::string>& names, const ParameterMap* map);

/// Fills parameters and covariance from the full value vector and the covariance of the free
/// parameters (k x k). A NaN diagonal entry gives NaN error and interval for that parameter.
void fill_estimates(FitResult& result, const std::vector<std::string>& names,
                    const ParameterMap& map, std::span<const double> full_values,
                    const Eigen::MatrixXd& free_covariance, double quantile);

/// Values only (singular fits): NaN errors, empty covariance.
void fill_values(FitResult& result, const std::vector<std::string>& names, const ParameterMap& map,
                 std::span<const double> full_values);

/// Wall-clock stopwatch for FitResult::seconds.
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// NLopt's result code (an nlopt_result) in words.
std::string nlopt_message(int result);

/// Range checks for validate(): finite and in (low, high], or in [low, high].
bool in_open_closed(double value, double low, double high);
bool in_closed(double value, double low, double high);

}  // namespace gcm::fitting::detail
