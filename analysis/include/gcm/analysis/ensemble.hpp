#pragma once
// Realisations of one protocol: runs whose configs differ only in the bed's seed. The
// spread of each fitted parameter across them is the uncertainty that includes the
// quasi-static path, which one run's fit interval does not (a run's path through its
// rearrangements is chaotic: two runs differing only in the solver's floor moved K_H by
// 5-10 times its interval).
//
//   for (const Ensemble& e : find_ensembles(report.runs)) ...
//
// Statistics are over the realisations whose fit gave the parameter a value (converged
// or singular); s is the sample standard deviation (n - 1), t the Student quantile
// t_{0.975, n-1}. Cost: O(runs^2 + runs x parameters).
#include <cstdint>
#include <string>
#include <vector>

#include "gcm/analysis/run_analysis.hpp"

namespace gcm::analysis {

/// One fitted parameter over the realisations of an ensemble (the fit's units, SI).
struct ParameterSpread {
  std::string fit{};     ///< "coordination", "neighbours", "pressure_punch", ...
  std::string name{};    ///< the parameter, e.g. "rho_c"
  int realisations = 0;  ///< members whose fit gave it a value
  int held = 0;          ///< of those, members where it was held, not estimated
  double mean = fitting::kNaN;
  double std_dev = fitting::kNaN;  ///< s, NaN below two realisations
  double min = fitting::kNaN;
  double max = fitting::kNaN;
  /// t s / sqrt(n): the 95 % interval of the ensemble mean.
  double mean_half_width = fitting::kNaN;
  /// t s sqrt(1 + 1/n): the 95 % prediction interval of one more realisation, what a
  /// single run (the paper's, for example) is compared with.
  double prediction_half_width = fitting::kNaN;
  /// Median over the members of the fit's own 95 % half-width (held members left out).
  double fit_half_width = fitting::kNaN;
};

struct Ensemble {
  std::vector<int> runs{};                    ///< indices into the analysed runs, by seed
  std::vector<std::uint64_t> seeds{};         ///< the members' bed seeds, ascending
  std::vector<ParameterSpread> parameters{};  ///< fit by fit, in the first member's order
};

/// The fit names of RunLaws in report order, and the fit itself.
std::vector<std::pair<std::string, const fitting::FitResult*>> named_fits(const RunLaws& laws);

/// Groups the analysed runs (RunRole::analysed) with the same non-empty RunInfo::protocol
/// and distinct seeds; groups of two or more members, in the order of their first run.
/// A run whose seed repeats one already in its group is left out of it.
std::vector<Ensemble> find_ensembles(const std::vector<RunAnalysis>& runs);

}  // namespace gcm::analysis
