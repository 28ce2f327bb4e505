#include "gcm/fitting/fit_result.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

namespace gcm::fitting {
namespace {

constexpr std::array<std::pair<FitStatus, std::string_view>, 5> kStatusNames{{
    {FitStatus::converged, "converged"},
    {FitStatus::too_few_points, "too_few_points"},
    {FitStatus::no_convergence, "no_convergence"},
    {FitStatus::singular, "singular"},
    {FitStatus::invalid_input, "invalid_input"},
}};

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  std::array<char, 128> buffer{};
  std::snprintf(buffer.data(), buffer.size(), pattern, a, b, c);
  return buffer.data();
}

}  // namespace

std::string to_string(FitStatus status) {
  for (const auto& [value, name] : kStatusNames) {
    if (value == status) return std::string(name);
  }
  return "unknown";
}

std::optional<FitStatus> fit_status_from_string(std::string_view name) {
  for (const auto& [value, known] : kStatusNames) {
    if (known == name) return value;
  }
  return std::nullopt;
}

std::string to_string(IntervalQuantile quantile) {
  return quantile == IntervalQuantile::student_t ? "student_t" : "normal";
}

const ParameterEstimate* FitResult::find(std::string_view name) const {
  for (const ParameterEstimate& estimate : parameters) {
    if (estimate.name == name) return &estimate;
  }
  return nullptr;
}

double FitResult::value(std::string_view name) const {
  const ParameterEstimate* estimate = find(name);
  return estimate != nullptr ? estimate->value : kNaN;
}

std::vector<double> FitResult::values() const {
  std::vector<double> result;
  result.reserve(parameters.size());
  for (const ParameterEstimate& estimate : parameters) result.push_back(estimate.value);
  return result;
}

std::string FitResult::brief_report() const {
  std::string text = (model.empty() ? std::string("fit") : model) + ": " + to_string(status);
  if (!message.empty()) text += " (" + message + ")";
  text += "\n";
  for (const ParameterEstimate& p : parameters) {
    text += "  " + p.name + " = " + format("%.6g", p.value);
    if (p.fixed) {
      text += " (held)";
    } else if (std::isfinite(p.std_error)) {
      text += format(" +- %.3g (%.2g %%), stderr %.3g", p.ci95_high - p.value, p.ci95_percent,
                     p.std_error);
    }
    text += "\n";
  }
  text += "  points " + std::to_string(points) + ", dof " + std::to_string(dof);
  if (std::isfinite(r2)) text += format(", r2 %.6g, reduced chi2 %.4g", r2, reduced_chi2);
  if (std::isfinite(log_likelihood)) text += format(", log-likelihood %.8g", log_likelihood);
  if (std::isfinite(aic)) text += format(", AIC %.6g", aic);
  text += ", " + std::to_string(iterations) + " iterations" + format(", %.3g s\n", seconds);
  return text;
}

}  // namespace gcm::fitting
