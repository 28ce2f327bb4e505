#include "gcm/analysis/ensemble.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gcm::analysis {
namespace {

using fitting::FitResult;
using fitting::ParameterEstimate;

double median(std::vector<double> values) {
  if (values.empty()) return fitting::kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// A parameter's value in one member, if its fit gave it one.
const ParameterEstimate* estimate(const FitResult& fit, const std::string& name) {
  const bool has_values =
      fit.status == fitting::FitStatus::converged || fit.status == fitting::FitStatus::singular;
  const ParameterEstimate* p = has_values ? fit.find(name) : nullptr;
  return p != nullptr && std::isfinite(p->value) ? p : nullptr;
}

ParameterSpread spread(const std::vector<RunAnalysis>& runs, const Ensemble& ensemble,
                       const std::string& fit_name, const std::string& name) {
  ParameterSpread s;
  s.fit = fit_name;
  s.name = name;
  std::vector<double> values;
  std::vector<double> fit_half_widths;
  for (int index : ensemble.runs) {
    for (const auto& [fit_key, fit] : named_fits(runs[static_cast<std::size_t>(index)].laws)) {
      if (fit_key != fit_name) continue;
      const ParameterEstimate* p = estimate(*fit, name);
      if (p == nullptr) continue;
      values.push_back(p->value);
      if (p->fixed) {
        ++s.held;
      } else if (fit->ok() && std::isfinite(p->ci95_high - p->ci95_low)) {
        fit_half_widths.push_back(0.5 * (p->ci95_high - p->ci95_low));
      }
    }
  }
  s.realisations = static_cast<int>(values.size());
  s.fit_half_width = median(fit_half_widths);
  if (values.empty()) return s;
  const double n = static_cast<double>(values.size());
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  if (values.size() < 2) return s;
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.std_dev = std::sqrt(squares / (n - 1.0));
  const double t = gsl_cdf_tdist_Pinv(0.975, n - 1.0);
  s.mean_half_width = t * s.std_dev / std::sqrt(n);
  s.prediction_half_width = t * s.std_dev * std::sqrt(1.0 + 1.0 / n);
  return s;
}

// The parameters of an ensemble: fit by fit, each name in the order members first give it.
void add_parameters(const std::vector<RunAnalysis>& runs, Ensemble& ensemble) {
  const std::size_t fit_count = named_fits(RunLaws{}).size();
  for (std::size_t f = 0; f < fit_count; ++f) {
    std::vector<std::string> names;
    std::string fit_name;
    for (int index : ensemble.runs) {
      const auto [key, fit] = named_fits(runs[static_cast<std::size_t>(index)].laws)[f];
      fit_name = key;
      for (const ParameterEstimate& p : fit->parameters) {
        if (estimate(*fit, p.name) != nullptr &&
            std::find(names.begin(), names.end(), p.name) == names.end()) {
          names.push_back(p.name);
        }
      }
    }
    for (const std::string& name : names) {
      ensemble.parameters.push_back(spread(runs, ensemble, fit_name, name));
    }
  }
}

}  // namespace

std::vector<std::pair<std::string, const FitResult*>> named_fits(const RunLaws& laws) {
  return {{"coordination", &laws.coordination},
          {"neighbours", &laws.neighbours},
          {"pressure_punch", &laws.pressure_punch},
          {"pressure_wall", &laws.pressure_wall},
          {"alpha_pp", &laws.alpha_pp}};
}

std::vector<Ensemble> find_ensembles(const std::vector<RunAnalysis>& runs) {
  std::vector<Ensemble> ensembles;
  std::vector<bool> taken(runs.size(), false);
  for (std::size_t first = 0; first < runs.size(); ++first) {
    const RunInfo& key = runs[first].info;
    if (taken[first] || key.protocol.empty() || key.role != RunRole::analysed) continue;
    Ensemble ensemble;
    for (std::size_t k = first; k < runs.size(); ++k) {
      const RunInfo& info = runs[k].info;
      if (info.role != RunRole::analysed || info.protocol != key.protocol) continue;
      taken[k] = true;
      if (std::find(ensemble.seeds.begin(), ensemble.seeds.end(), info.bed_seed) !=
          ensemble.seeds.end()) {
        continue;
      }
      ensemble.runs.push_back(static_cast<int>(k));
      ensemble.seeds.push_back(info.bed_seed);
    }
    if (ensemble.runs.size() < 2) continue;
    std::vector<std::size_t> order(ensemble.runs.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return ensemble.seeds[a] < ensemble.seeds[b]; });
    Ensemble sorted;
    for (std::size_t k : order) {
      sorted.runs.push_back(ensemble.runs[k]);
      sorted.seeds.push_back(ensemble.seeds[k]);
    }
    add_parameters(runs, sorted);
    ensembles.push_back(std::move(sorted));
  }
  return ensembles;
}

}  // namespace gcm::analysis
