#pragma once
// Every statistic of one frame (docs/physics.md §6): a pure function of the frame and
// the options. The frame's materials are not needed (they enter only the run-level laws).
//
//   FrameAnalysis a = analyze_frame(frame, options);
//   a.coordination.mean, a.binomial.p, a.pressure.punch, a.pp.mean_force, a.pp.force_fit ...
//
// Cost: O(N + M) for the statistics; the distribution fits (optional) dominate, each some
// hundreds of O(min(M, max_likelihood_samples)) likelihood evaluations.
#include <string>
#include <vector>

#include "gcm/analysis/binomial.hpp"
#include "gcm/analysis/bond_order.hpp"
#include "gcm/analysis/coordination.hpp"
#include "gcm/analysis/distribution_fit.hpp"
#include "gcm/analysis/histogram.hpp"
#include "gcm/analysis/options.hpp"
#include "gcm/analysis/pressure.hpp"
#include "gcm/core/frame.hpp"

namespace gcm::analysis {

/// One force network (PP or PW) of a frame.
struct NetworkAnalysis {
  int count = 0;                 ///< mechanical contacts in the network
  double mean_force = 0.0;       ///< f_av, N (NaN when empty)
  double mean_radius = 0.0;      ///< a_av, m (NaN when empty)
  Histogram force_histogram{};   ///< of f / f_av
  Histogram radius_histogram{};  ///< of a / a_av
  /// The reduced form (pp_force for PP, pw_force for PW), the free four-parameter force
  /// form and the contact-radius form. Not attempted (status invalid_input, "not fitted")
  /// when distributions are switched off or the frame did not converge.
  DistributionFit force_fit{};
  DistributionFit free_force_fit{};
  DistributionFit radius_fit{};
};

struct FrameAnalysis {
  int step = 0;
  double relative_density = 0.0;
  bool converged = false;  ///< false: flagged in the report and excluded from every fit
  double residual = 0.0;
  std::string law{};
  int particles = 0;
  int contacts = 0;
  double mean_radius = 0.0;            ///< m
  double gap = 0.0;                    ///< Gap used for the bulk, m
  std::vector<int> material_counts{};  ///< particles per material index

  CoordinationStatistics coordination{};
  BinomialModel binomial{};
  CoordinationSensitivity sensitivity{};
  Pressures pressure{};
  NetworkAnalysis pp{};
  NetworkAnalysis pw{};
  /// PW count / PP count, PP the bulk network; NaN without PP contacts.
  double pw_pp_ratio = 0.0;
  /// PW count / mechanical PP contacts of the whole bed, the other reading of the paper's
  /// "ratio between the number of each type of interaction ... 3 %"; NaN without any.
  double pw_pp_ratio_bed = 0.0;
  /// Bond-orientational order over the bulk and the boundary layer (bond_order.hpp).
  StructureStatistics structure{};
};

/// Statistics (and, if options.fit_distributions and the frame converged, distribution
/// fits) of one frame. The options must be valid (AnalysisOptions::validate); throws
/// std::invalid_argument otherwise or when the frame's sizes disagree.
FrameAnalysis analyze_frame(const Frame& frame, const AnalysisOptions& options);

}  // namespace gcm::analysis
