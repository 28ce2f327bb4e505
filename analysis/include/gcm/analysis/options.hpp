#pragma once
// Options of gcm-analyze: the thresholds that define the statistics (docs/physics.md §6)
// and the knobs that keep the fits affordable. The in-class defaults are the documented
// defaults of the command line.
#include <string>
#include <vector>

#include "gcm/analysis/bond_order.hpp"

namespace gcm::analysis {

struct AnalysisOptions {
  /// A contact is mechanical when (g + gNL) / (2 R_c) > eps_tol, R_c the mean radius of the
  /// pair (or the particle's radius for a wall contact). The paper's 0.005 %. (0, 0.1]
  double eps_tol = 5e-5;
  /// Bulk particles have their centre at least gap_radii x (mean radius) from every
  /// boundary. [0, 1000]
  double gap_radii = 4.0;
  /// eps_tol values of the sensitivity table, each in (0, 0.1] (the paper's 0.1 ... 0.005 %).
  std::vector<double> eps_tol_sensitivity = {1e-3, 5e-4, 1e-4, 5e-5};
  /// Gap values (in mean radii) of the sensitivity table, each in [0, 1000].
  std::vector<double> gap_sensitivity = {1.0, 2.0, 3.0, 4.0};

  /// Bin width of the f/f_av histograms (units of the mean). (0, 1]
  double histogram_bin_width = 0.1;
  /// Bin width of the a/a_av histograms: contact radii span a narrower range. (0, 1]
  double radius_bin_width = 0.05;
  /// Fewer contacts than this in a network: its distributions are not fitted. [10, 1e9]
  int min_distribution_samples = 50;
  /// Maximum-likelihood fits use at most this many samples, a deterministic systematic
  /// subsample (every (n / max)-th contact in file order, i.e. spread over the whole bed)
  /// when a network has more; 0 = always all. The report states the number used. 10,000
  /// samples estimate alpha to about +-0.03 (95 %), finer than its variation between
  /// frames, and keep the six likelihood fits of a 40,000-sphere frame near 0.25 s. [0, 1e9]
  int max_likelihood_samples = 10000;
  /// Fit the force and contact-radius distributions of every frame (the expensive part).
  bool fit_distributions = true;

  /// A frame is jammed when its mean punch pressure >= jamming_pressure x E/(1 - nu^2)
  /// (particle-mean plane-strain modulus). 1e-7 is a punch pressure that Hertz contacts
  /// reach about 1e-4 above rho_c, five orders of magnitude above the solver's force floor.
  /// (0, 1e-2]
  double jamming_pressure = 1e-7;

  /// The bond-orientational order of each frame (bond_order.hpp): l, k and the
  /// crystal-like criterion.
  BondOrderOptions bond_order{};

  /// The relative density of the force-chain plot (force_chains.hpp, plots.hpp): the
  /// converged frame nearest it, the densest one when the run stays below it. The paper's
  /// force-network figure shows 0.60, 0.67, 0.80 and 0.90. (0, 2]
  double chains_density = 0.8;
  /// The force-chain plot draws the contacts above chains_ratio x the frame's mean pair
  /// force; the paper's figure shows f / f_av > 2.5. (0, 1000]
  double chains_ratio = 2.5;

  /// Worker threads for the per-frame statistics; 0 = all cores. [0, 1024]
  int threads = 0;

  /// Empty when valid, else a message naming the first bad field and its allowed range.
  std::string validate() const;
};

}  // namespace gcm::analysis
