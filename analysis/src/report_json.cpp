// report.json: the layout is documented field by field in docs/report-format.md.
#include <cmath>
#include <nlohmann/json.hpp>

#include "gcm/analysis/ensemble.hpp"
#include "gcm/analysis/report.hpp"

namespace gcm::analysis {
namespace {

using Json = nlohmann::ordered_json;
using fitting::FitResult;
using fitting::FitStatus;

// nlohmann writes NaN as null already; infinities too, but saying so keeps it explicit.
Json number(double value) {
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

Json fit_json(const FitResult& fit) {
  Json j;
  j["model"] = fit.model;
  j["method"] = fit.method;
  j["status"] = fitting::to_string(fit.status);
  j["message"] = fit.message;
  Json parameters = Json::object();
  const bool has_values = fit.status == FitStatus::converged || fit.status == FitStatus::singular;
  if (has_values) {
    for (const fitting::ParameterEstimate& p : fit.parameters) {
      Json e;
      e["value"] = number(p.value);
      const bool intervals = fit.ok();
      e["stderr"] = intervals ? number(p.std_error) : Json(nullptr);
      e["ci95"] =
          intervals ? Json::array({number(p.ci95_low), number(p.ci95_high)}) : Json(nullptr);
      e["ci95_percent"] = intervals ? number(p.ci95_percent) : Json(nullptr);
      e["held"] = p.fixed;
      parameters[p.name] = e;
    }
  }
  j["parameters"] = parameters;
  const bool stats = fit.ok();
  j["points"] = fit.points;
  j["dof"] = stats ? Json(fit.dof) : Json(nullptr);
  j["r2"] = stats ? number(fit.r2) : Json(nullptr);
  j["reduced_chi2"] = stats ? number(fit.reduced_chi2) : Json(nullptr);
  j["aic"] = stats ? number(fit.aic) : Json(nullptr);
  j["log_likelihood"] = stats ? number(fit.log_likelihood) : Json(nullptr);
  j["iterations"] = fit.iterations;
  j["seconds"] = number(fit.seconds);
  return j;
}

Json histogram_json(const Histogram& h) {
  Json j;
  j["bin_width"] = number(h.bin_width);
  j["total"] = h.total;
  j["counts"] = h.counts;
  Json density = Json::array();
  for (double d : h.density) density.push_back(number(d));
  j["density"] = density;
  return j;
}

Json distribution_json(const DistributionFit& fit) {
  Json j;
  j["form"] = to_string(fit.form);
  j["samples"] = fit.samples;
  j["samples_used"] = fit.samples_used;
  j["likelihood"] = fit_json(fit.likelihood);
  j["histogram"] = fit_json(fit.histogram);
  if (fit.likelihood.ok()) {
    const ShapeParameters s = shape_parameters(fit.form, fit.likelihood.values());
    const char* shift = fit.form == DistributionForm::contact_radius ? "a0" : "f0";
    j["shape"] = {{"alpha", number(s.alpha)},
                  {"gamma", number(s.gamma)},
                  {"lambda", number(s.lambda)},
                  {shift, number(s.shift)}};
    j["log_normalisation"] = number(fit.log_normalisation);
  } else {
    j["shape"] = nullptr;
    j["log_normalisation"] = nullptr;
  }
  return j;
}

Json network_json(const NetworkAnalysis& n, bool forces) {
  Json j;
  j["count"] = n.count;
  j["mean"] = number(forces ? n.mean_force : n.mean_radius);
  j["histogram"] = histogram_json(forces ? n.force_histogram : n.radius_histogram);
  return j;
}

Json sensitivity_json(const std::vector<SensitivityPoint>& points, const char* key) {
  Json list = Json::array();
  for (const SensitivityPoint& p : points) {
    list.push_back(
        {{key, p.value}, {"mean", number(p.mean)}, {"bulk_particles", p.bulk_particles}});
  }
  return list;
}

Json frame_json(const FrameAnalysis& f) {
  Json j;
  j["step"] = f.step;
  j["relative_density"] = number(f.relative_density);
  j["converged"] = f.converged;
  j["excluded_from_fits"] = !f.converged;
  j["residual"] = number(f.residual);
  j["particles"] = f.particles;
  j["contacts"] = f.contacts;
  j["mean_radius"] = number(f.mean_radius);
  j["gap"] = number(f.gap);

  const CoordinationStatistics& c = f.coordination;
  Json coordination;
  coordination["mean"] = number(c.mean);
  coordination["variance"] = number(c.variance);
  coordination["bulk_particles"] = c.bulk_particles;
  coordination["rattler_fraction"] = number(c.rattler_fraction);
  coordination["histogram"] = c.histogram;
  Json binomial;
  binomial["valid"] = f.binomial.valid;
  binomial["p"] = number(f.binomial.p);
  binomial["mean_neighbours"] = number(f.binomial.mean_neighbours);
  binomial["trials"] = f.binomial.trials;
  Json pmf = Json::array();
  for (double v : f.binomial.pmf) pmf.push_back(number(v));
  binomial["pmf"] = pmf;
  coordination["binomial"] = binomial;
  coordination["sensitivity"] = {{"eps_tol", sensitivity_json(f.sensitivity.eps_tol, "eps_tol")},
                                 {"gap_radii", sensitivity_json(f.sensitivity.gap, "gap_radii")}};
  j["coordination"] = coordination;

  const Pressures& p = f.pressure;
  j["pressure"] = {{"upper_punch", number(p.upper_punch)},
                   {"lower_punch", number(p.lower_punch)},
                   {"punch", number(p.punch)},
                   {"relative_difference", number(p.relative_difference)},
                   {"die_wall", number(p.die_wall)},
                   {"upper_punch_force", number(p.upper_punch_force)},
                   {"lower_punch_force", number(p.lower_punch_force)},
                   {"die_wall_force", number(p.die_wall_force)},
                   {"height", number(p.height)}};
  j["forces"] = {{"pp", network_json(f.pp, true)},
                 {"pw", network_json(f.pw, true)},
                 {"pw_pp_ratio", number(f.pw_pp_ratio)},
                 {"pw_pp_ratio_bed", number(f.pw_pp_ratio_bed)}};
  const StructureStatistics& s = f.structure;
  j["structure"] = {{"mean_bond_order", number(s.mean_bond_order)},
                    {"crystal_fraction", number(s.crystal_fraction)},
                    {"boundary_crystal_fraction", number(s.boundary_crystal_fraction)},
                    {"bulk_particles", s.bulk_particles},
                    {"boundary_particles", s.boundary_particles}};
  j["radii"] = {{"pp", network_json(f.pp, false)}, {"pw", network_json(f.pw, false)}};
  j["distributions"] = {{"pp_force", distribution_json(f.pp.force_fit)},
                        {"pp_free_force", distribution_json(f.pp.free_force_fit)},
                        {"pp_radius", distribution_json(f.pp.radius_fit)},
                        {"pw_force", distribution_json(f.pw.force_fit)},
                        {"pw_free_force", distribution_json(f.pw.free_force_fit)},
                        {"pw_radius", distribution_json(f.pw.radius_fit)}};
  return j;
}

Json run_json(const RunAnalysis& run) {
  Json j;
  j["path"] = run.info.path;
  j["label"] = run_label(run);
  j["role"] = to_string(run.info.role);
  j["law"] = run.info.law;
  j["poisson_ratio"] = number(run.poisson_ratio);
  j["young_modulus"] = number(run.young_modulus);
  j["plane_strain_modulus"] = number(run.plane_strain_modulus);
  j["hertz_stiffness_estimate"] = number(run.hertz_stiffness_estimate);
  Json materials = Json::array();
  for (const Material& m : run.info.materials) {
    materials.push_back({{"young_modulus", m.young_modulus}, {"poisson_ratio", m.poisson_ratio}});
  }
  j["materials"] = materials;
  j["status"] = run.info.status;
  j["message"] = run.info.message;
  j["frames_analysed"] = run.frames.size();
  j["frames_unconverged"] = run.unconverged_frames();
  j["analysis_seconds"] = number(run.seconds);

  const JammedWindow& w = run.laws.jammed;
  Json jamming;
  jamming["rule"] =
      "jammed: converged frames after the last converged frame whose punch pressure is below "
      "the threshold";
  jamming["threshold"] = number(w.threshold);
  jamming["frames"] = w.frames.size();
  Json steps = Json::array();
  for (int k : w.frames) steps.push_back(run.frames[static_cast<std::size_t>(k)].step);
  jamming["steps"] = steps;
  jamming["last_unjammed_density"] =
      w.last_unjammed_density ? number(*w.last_unjammed_density) : Json(nullptr);
  j["jamming"] = jamming;

  Json frames = Json::array();
  for (const FrameAnalysis& f : run.frames) frames.push_back(frame_json(f));
  j["frames"] = frames;
  j["fits"] = {{"coordination", fit_json(run.laws.coordination)},
               {"neighbours", fit_json(run.laws.neighbours)},
               {"pressure_punch", fit_json(run.laws.pressure_punch)},
               {"pressure_wall", fit_json(run.laws.pressure_wall)},
               {"alpha_pp", fit_json(run.laws.alpha_pp)}};
  j["hertz_reference"] =
      run.laws.hertz_reference.empty() ? Json(nullptr) : Json(run.laws.hertz_reference);
  return j;
}

Json interval(double centre, double half_width) {
  return Json::array({number(centre - half_width), number(centre + half_width)});
}

Json ensemble_json(const Ensemble& ensemble, const std::vector<RunAnalysis>& runs) {
  Json j;
  Json paths = Json::array();
  for (int k : ensemble.runs) paths.push_back(runs[static_cast<std::size_t>(k)].info.path);
  j["label"] = run_label(runs[static_cast<std::size_t>(ensemble.runs[0])]);
  j["runs"] = paths;
  j["seeds"] = ensemble.seeds;
  Json fits = Json::object();
  for (const ParameterSpread& p : ensemble.parameters) {
    Json e;
    e["realisations"] = p.realisations;
    e["held"] = p.held;
    e["mean"] = number(p.mean);
    e["std_dev"] = number(p.std_dev);
    e["min"] = number(p.min);
    e["max"] = number(p.max);
    e["mean_ci95"] = interval(p.mean, p.mean_half_width);
    e["prediction_ci95"] = interval(p.mean, p.prediction_half_width);
    e["fit_ci95_half_width"] = number(p.fit_half_width);
    fits[p.fit][p.name] = e;
  }
  j["parameters"] = fits;
  return j;
}

}  // namespace

std::string report_json(const Report& report) {
  Json j;
  j["format"] = "gcm-report";
  j["format_version"] = kReportFormatVersion;
  j["generator"] = report.generator;
  j["units"] = {{"length", "m"}, {"force", "N"}, {"pressure", "Pa"}};
  const AnalysisOptions& o = report.options;
  j["parameters"] = {{"eps_tol", o.eps_tol},
                     {"gap_radii", o.gap_radii},
                     {"eps_tol_sensitivity", o.eps_tol_sensitivity},
                     {"gap_sensitivity", o.gap_sensitivity},
                     {"histogram_bin_width", o.histogram_bin_width},
                     {"radius_bin_width", o.radius_bin_width},
                     {"min_distribution_samples", o.min_distribution_samples},
                     {"max_likelihood_samples", o.max_likelihood_samples},
                     {"fit_distributions", o.fit_distributions},
                     {"jamming_pressure", o.jamming_pressure},
                     {"bond_order",
                      {{"degree", o.bond_order.degree},
                       {"neighbours", o.bond_order.neighbours},
                       {"bond_threshold", o.bond_order.bond_threshold},
                       {"min_crystal_bonds", o.bond_order.min_crystal_bonds}}}};
  Json runs = Json::array();
  for (const RunAnalysis& run : report.runs) runs.push_back(run_json(run));
  j["runs"] = runs;
  // Absent when there are none, as in reports written before ensembles existed.
  const std::vector<Ensemble> ensembles = find_ensembles(report.runs);
  for (const Ensemble& e : ensembles) j["ensembles"].push_back(ensemble_json(e, report.runs));
  return j.dump(1) + "\n";
}

}  // namespace gcm::analysis
