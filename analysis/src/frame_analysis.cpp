#include "gcm/analysis/frame_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "gcm/analysis/bulk.hpp"
#include "gcm/analysis/force_network.hpp"

namespace gcm::analysis {
namespace {

void check_sizes(const Frame& frame) {
  const Packing& packing = frame.packing;
  const ContactSet& c = frame.contacts;
  const auto n = static_cast<std::size_t>(packing.size());
  const auto m = c.i.size();
  if (static_cast<std::size_t>(packing.positions.cols()) != n || packing.material.size() != n) {
    throw std::invalid_argument("analyze_frame: positions, radii and materials disagree in size");
  }
  if (c.j.size() != m || c.overlap.size() != m || c.nonlocal.size() != m || c.force.size() != m ||
      c.radius.size() != m) {
    throw std::invalid_argument("analyze_frame: contact arrays disagree in size");
  }
  for (std::size_t k = 0; k < m; ++k) {
    if (c.i[k] < 0 || static_cast<std::size_t>(c.i[k]) >= n || c.j[k] >= static_cast<int>(n) ||
        (c.j[k] < 0 && c.j[k] != kLowerPunch && c.j[k] != kUpperPunch && c.j[k] != kDieWall)) {
      throw std::invalid_argument(
          fmt::format("analyze_frame: contact {} refers to no particle or wall", k));
    }
  }
}

DistributionFit not_attempted(DistributionForm form, const std::string& why) {
  DistributionFit fit;
  fit.form = form;
  for (fitting::FitResult* r : {&fit.likelihood, &fit.histogram}) {
    r->status = fitting::FitStatus::invalid_input;
    r->message = fmt::format("not fitted: {}", why);
    r->model = formula(form);
  }
  return fit;
}

NetworkAnalysis analyze_network(const ForceNetwork& network, DistributionForm reduced,
                                const AnalysisOptions& options, const std::string& skip) {
  NetworkAnalysis a;
  a.count = network.count();
  a.mean_force = network.mean_force();
  a.mean_radius = network.mean_radius();
  const std::vector<double> f = normalised(network.forces);
  const std::vector<double> r = normalised(network.radii);
  a.force_histogram = make_histogram(f, options.histogram_bin_width);
  a.radius_histogram = make_histogram(r, options.radius_bin_width);
  if (!skip.empty()) {
    a.force_fit = not_attempted(reduced, skip);
    a.free_force_fit = not_attempted(DistributionForm::free_force, skip);
    a.radius_fit = not_attempted(DistributionForm::contact_radius, skip);
    return a;
  }
  const DistributionFitOptions fit_options{.min_samples = options.min_distribution_samples,
                                           .max_samples = options.max_likelihood_samples};
  a.force_fit = fit_distribution(reduced, f, a.force_histogram, fit_options);
  a.free_force_fit =
      fit_distribution(DistributionForm::free_force, f, a.force_histogram, fit_options);
  a.radius_fit =
      fit_distribution(DistributionForm::contact_radius, r, a.radius_histogram, fit_options);
  return a;
}

}  // namespace

FrameAnalysis analyze_frame(const Frame& frame, const AnalysisOptions& options) {
  if (std::string bad = options.validate(); !bad.empty()) {
    throw std::invalid_argument(fmt::format("analysis options: {}", bad));
  }
  check_sizes(frame);
  const Packing& packing = frame.packing;
  FrameAnalysis a;
  a.step = frame.step;
  a.relative_density = frame.relative_density;
  a.converged = frame.converged;
  a.residual = frame.residual;
  a.law = frame.law;
  a.particles = packing.size();
  a.contacts = frame.contacts.size();
  a.mean_radius = mean_radius(packing);
  a.gap = options.gap_radii * a.mean_radius;
  for (int m : packing.material) {
    if (m < 0) throw std::invalid_argument("analyze_frame: negative material index");
    if (static_cast<std::size_t>(m) >= a.material_counts.size()) {
      a.material_counts.resize(static_cast<std::size_t>(m) + 1, 0);
    }
    ++a.material_counts[static_cast<std::size_t>(m)];
  }

  // One pass each for the per-contact deformation and per-particle boundary distance;
  // everything below reuses them.
  const std::vector<double> e = normalised_deformations(frame.contacts, packing);
  const std::vector<double> d = boundary_distances(packing, frame.die);
  const std::vector<char> bulk = bulk_mask(d, a.gap);
  const std::vector<int> z =
      mechanical_coordination(frame.contacts, e, packing.size(), options.eps_tol);
  a.coordination = coordination_statistics(z, bulk);
  a.binomial = binomial_model(a.coordination.mean, a.coordination.variance);
  a.sensitivity = coordination_sensitivity(frame.contacts, e, d, a.mean_radius, options.eps_tol,
                                           options.gap_radii, options.eps_tol_sensitivity,
                                           options.gap_sensitivity);
  a.pressure = pressures(frame.contacts, frame.die);

  const ForceNetworks networks = select_networks(frame.contacts, e, bulk, options.eps_tol);
  std::string skip;
  if (!options.fit_distributions) skip = "distribution fits switched off";
  if (!frame.converged) skip = "the frame did not converge";
  a.pp = analyze_network(networks.pp, DistributionForm::pp_force, options, skip);
  a.pw = analyze_network(networks.pw, DistributionForm::pw_force, options, skip);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  a.pw_pp_ratio = a.pp.count > 0 ? static_cast<double>(a.pw.count) / a.pp.count : kNaN;
  long bed_pairs = 0;
  for (std::size_t c = 0; c < e.size(); ++c) {
    if (frame.contacts.j[c] >= 0 && e[c] > options.eps_tol) ++bed_pairs;
  }
  a.pw_pp_ratio_bed =
      bed_pairs > 0 ? static_cast<double>(a.pw.count) / static_cast<double>(bed_pairs) : kNaN;
  a.structure = structure_statistics(bond_order(packing, options.bond_order), bulk);
  return a;
}

}  // namespace gcm::analysis
