// Whole runs of synthetic frames (synthetic_frames.hpp) through analyze_run and the laws:
// the critical point and the Hertz law come back, unconverged frames are flagged and left
// out, loader errors stop the analysis, and nonlocal runs hold their Hertz reference.
#include "gcm/analysis/run_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "gcm/analysis/laws.hpp"
#include "gcm/core/error.hpp"
#include "synthetic_frames.hpp"

namespace gcm::analysis {
namespace {

using testing::lattice_frame;
using testing::LatticeBed;
using testing::SyntheticLaws;

// 30 frames: 5 below rho_c, then 25 up to rho = 0.95.
std::vector<double> series() {
  std::vector<double> rho{0.55, 0.56, 0.57, 0.58, 0.585};
  for (int k = 0; k < 25; ++k) rho.push_back(0.59 + k * 0.015);
  return rho;
}

// About 5,700 spheres, 1,300 in the bulk: Z-bar carries a binomial noise of 0.06.
LatticeBed bed() {
  return LatticeBed{.die_radius_radii = 20.0, .layers = 20};
}

RunAnalysis synthetic_run(const LatticeBed& lattice, const SyntheticLaws& laws,
                          const AnalysisOptions& options, int unconverged = -1,
                          std::string path = "synthetic",
                          const std::vector<double>& rho = series()) {
  RunInfo info{.path = std::move(path),
               .law = lattice.law,
               .traits = lattice.traits(),
               .materials = {lattice.material},
               .status = "complete"};
  return analyze_run(
      info, static_cast<int>(rho.size()),
      [&](int k) {
        return lattice_frame(lattice, laws, rho[static_cast<std::size_t>(k)], k,
                             1000 + static_cast<std::uint64_t>(k), k != unconverged);
      },
      options);
}

AnalysisOptions statistics_only() {
  AnalysisOptions options;
  options.fit_distributions = false;
  options.threads = 2;
  return options;
}

void expect_within(const fitting::FitResult& fit, const std::string& name, double truth,
                   double standard_errors) {
  const fitting::ParameterEstimate* p = fit.find(name);
  ASSERT_NE(p, nullptr) << name;
  EXPECT_NEAR(p->value, truth, standard_errors * p->std_error)
      << name << " = " << p->value << " +- " << p->std_error;
}

TEST(RunAnalysis, SyntheticHertzRunGivesBackTheLaws) {
  // About 16,000 spheres, 10,000 in the bulk (Z-bar noise 0.02, as in a 40,000-sphere bed
  // at Gap = 4R), 5 unjammed frames and 40 jammed ones.
  const LatticeBed large{.die_radius_radii = 24.0, .layers = 40};
  std::vector<double> rho{0.55, 0.56, 0.57, 0.58, 0.585};
  for (int k = 0; k < 40; ++k) rho.push_back(0.59 + k * 0.01);
  const SyntheticLaws laws;
  const AnalysisOptions options = statistics_only();
  RunAnalysis run = synthetic_run(large, laws, options, -1, "synthetic", rho);
  ASSERT_EQ(run.frames.size(), 45u);
  EXPECT_EQ(run.frames[7].step, 7);  // loader order kept across the workers
  EXPECT_DOUBLE_EQ(run.poisson_ratio, 0.35);
  EXPECT_NEAR(run.hertz_stiffness_estimate / 1e6, 1269.61, 0.01);  // V1
  // Per-frame statistics follow the construction: Z ~ B(18, Z(rho) / 18) in the bulk.
  const FrameAnalysis& f = run.frames[20];
  const double z = laws.coordination(f.relative_density);
  const double sd = std::sqrt(18.0 * (z / 18.0) * (1.0 - z / 18.0) / f.coordination.bulk_particles);
  EXPECT_NEAR(f.coordination.mean, z, 5.0 * sd);
  EXPECT_NEAR(f.binomial.mean_neighbours, 18.0, 1.0);
  EXPECT_NEAR(f.pressure.die_wall / f.pressure.punch, laws.wall_fraction, 1e-3);

  fit_laws(run, nullptr, options);
  // Jammed: the 40 frames above rho_c (the synthetic walls carry nothing below it).
  EXPECT_EQ(run.laws.jammed.frames.size(), 40u);
  ASSERT_TRUE(run.laws.jammed.last_unjammed_density.has_value());
  EXPECT_DOUBLE_EQ(*run.laws.jammed.last_unjammed_density, 0.585);
  const fitting::FitResult& c = run.laws.coordination;
  ASSERT_TRUE(c.ok()) << c.brief_report();
  expect_within(c, "rho_c", laws.rho_c, 3.0);
  expect_within(c, "theta", laws.theta, 3.0);
  expect_within(c, "Z_c", laws.z_c, 3.0);
  // rho_c enters the pressure fit held at its estimate; the pressure intervals carry its
  // interval (refits at both ends), so they hold the truth, and are wider than the
  // interval with rho_c taken as known.
  const fitting::FitResult& p = run.laws.pressure_punch;
  ASSERT_TRUE(p.ok()) << p.brief_report();
  EXPECT_NEAR(p.value("K_H") / laws.k_h, 1.0, 0.05);
  EXPECT_NEAR(p.value("beta_H") / laws.beta_h, 1.0, 0.02);
  EXPECT_DOUBLE_EQ(p.value("rho_c"), c.value("rho_c"));
  EXPECT_NE(p.message.find("intervals include rho_c's"), std::string::npos) << p.message;
  const fitting::FitResult conditional = fit_hertz_pressure(
      [&] {
        std::vector<double> r;
        for (int k : run.laws.jammed.frames) r.push_back(run.frames[k].relative_density);
        return r;
      }(),
      [&] {
        std::vector<double> s;
        for (int k : run.laws.jammed.frames) s.push_back(run.frames[k].pressure.punch);
        return s;
      }(),
      c.value("rho_c"));
  ASSERT_TRUE(conditional.ok()) << conditional.brief_report();
  for (auto [name, truth] : {std::pair{"K_H", laws.k_h}, std::pair{"beta_H", laws.beta_h}}) {
    const fitting::ParameterEstimate& e = *p.find(name);
    EXPECT_LE(e.ci95_low, truth) << name;
    EXPECT_GE(e.ci95_high, truth) << name;
    EXPECT_GT(e.ci95_percent, conditional.find(name)->ci95_percent) << name;
    EXPECT_DOUBLE_EQ(e.value, conditional.value(name)) << name;
  }
  const fitting::FitResult& w = run.laws.pressure_wall;
  ASSERT_TRUE(w.ok()) << w.brief_report();
  EXPECT_NEAR(w.value("K_H") / (laws.wall_fraction * laws.k_h), 1.0, 0.05);
  ASSERT_TRUE(run.laws.neighbours.ok()) << run.laws.neighbours.brief_report();
  // Distributions were off: the alpha_PP law has nothing to fit.
  EXPECT_EQ(run.laws.alpha_pp.status, fitting::FitStatus::too_few_points);
}

TEST(RunAnalysis, SyntheticLawsWithRhoCKnownComeBackWithinTheirIntervals) {
  // The same run with the pressure fitted at the true rho_c: K_H and beta_H within their
  // intervals (three standard errors).
  const SyntheticLaws laws;
  RunAnalysis run = synthetic_run(bed(), laws, statistics_only());
  std::vector<double> rho, sigma;
  for (const FrameAnalysis& f : run.frames) {
    if (f.relative_density <= laws.rho_c) continue;
    rho.push_back(f.relative_density);
    sigma.push_back(f.pressure.punch);
  }
  const fitting::FitResult fit = fit_hertz_pressure(rho, sigma, laws.rho_c);
  ASSERT_TRUE(fit.ok()) << fit.brief_report();
  expect_within(fit, "K_H", laws.k_h, 3.0);
  expect_within(fit, "beta_H", laws.beta_h, 3.0);
}

TEST(RunAnalysis, UnconvergedFramesAreFlaggedAndLeftOutOfTheFits) {
  const AnalysisOptions options = statistics_only();
  RunAnalysis run = synthetic_run(bed(), SyntheticLaws{}, options, /*unconverged=*/12);
  EXPECT_EQ(run.unconverged_frames(), 1);
  EXPECT_FALSE(run.frames[12].converged);
  EXPECT_TRUE(std::isfinite(run.frames[12].coordination.mean));  // still analysed
  fit_laws(run, nullptr, options);
  const auto& window = run.laws.jammed.frames;
  EXPECT_EQ(window.size(), 24u);
  EXPECT_EQ(std::count(window.begin(), window.end(), 12), 0);
  EXPECT_EQ(run.laws.coordination.points, 24);
}

TEST(RunAnalysis, LoaderErrorsStopTheAnalysis) {
  const std::vector<double> rho = series();
  RunInfo info{.path = "bad", .law = "hertz", .materials = {{7e9, 0.35}}, .status = "complete"};
  EXPECT_THROW(analyze_run(
                   info, 30,
                   [&](int k) -> Frame {
                     if (k == 7) throw InputError("frames/frame-000007.h5: truncated");
                     return lattice_frame(bed(), SyntheticLaws{}, rho[static_cast<std::size_t>(k)],
                                          k, 1);
                   },
                   statistics_only()),
               InputError);
  info.materials.clear();  // frames refer to material 0
  EXPECT_THROW(analyze_run(
                   info, 1, [&](int k) { return lattice_frame(bed(), SyntheticLaws{}, 0.6, k, 1); },
                   statistics_only()),
               std::invalid_argument);
}

TEST(RunAnalysis, NonlocalRunsHoldTheHertzTermOfTheSameNu) {
  const AnalysisOptions options = statistics_only();
  LatticeBed nonlocal_bed = bed();
  nonlocal_bed.law = "nonlocal";
  SyntheticLaws nonlocal;
  nonlocal.k_nl = 3466e6;
  std::vector<RunAnalysis> runs;
  runs.push_back(synthetic_run(nonlocal_bed, nonlocal, options, -1, "nonlocal-0.35"));
  runs.push_back(synthetic_run(bed(), SyntheticLaws{}, options, -1, "hertz-0.35"));
  LatticeBed other = bed();
  other.material.poisson_ratio = 0.45;
  runs.push_back(synthetic_run(other, SyntheticLaws{}, options, -1, "hertz-0.45"));
  fit_all_laws(runs, options);
  EXPECT_EQ(find_hertz_reference(runs, runs[0]), &runs[1]);
  EXPECT_EQ(find_hertz_reference(runs, runs[1]), nullptr);  // a Hertz run needs none
  const RunLaws& laws = runs[0].laws;
  EXPECT_EQ(laws.hertz_reference, "hertz-0.35");
  ASSERT_TRUE(laws.pressure_punch.ok()) << laws.pressure_punch.brief_report();
  EXPECT_TRUE(laws.pressure_punch.find("K_H")->fixed);
  EXPECT_DOUBLE_EQ(laws.pressure_punch.value("K_H"), runs[1].laws.pressure_punch.value("K_H"));
  EXPECT_NEAR(laws.pressure_punch.value("K_NL") / 3466e6, 1.0, 0.15);
  EXPECT_NE(laws.pressure_punch.message.find("held from the Hertz run hertz-0.35"),
            std::string::npos);
  // Without a Hertz run of its nu, a nonlocal run fits K_H and beta_H free and says so.
  std::vector<RunAnalysis> alone;
  alone.push_back(synthetic_run(nonlocal_bed, nonlocal, options));
  fit_all_laws(alone, options);
  EXPECT_TRUE(alone[0].laws.hertz_reference.empty());
  EXPECT_NE(alone[0].laws.pressure_punch.message.find("fitted free"), std::string::npos);
}

TEST(RunAnalysis, ALawIsFittedByItsTraitsNotItsName) {
  // A law the analysis has never heard of, local and not Hertz's force: one power law for
  // its pressures, no Hertz reference, and it is no reference for a nonlocal run either.
  const AnalysisOptions options = statistics_only();
  LatticeBed nonlocal_bed = bed();
  nonlocal_bed.law = "nonlocal";
  SyntheticLaws nonlocal;
  nonlocal.k_nl = 3466e6;
  std::vector<RunAnalysis> runs;
  runs.push_back(synthetic_run(bed(), SyntheticLaws{}, options, -1, "spring-0.35"));
  runs[0].info.law = "spring";
  runs[0].info.traits = {.nonlocal_term = false, .hertz_normal_force = false};
  runs.push_back(synthetic_run(nonlocal_bed, nonlocal, options, -1, "nonlocal-0.35"));
  fit_all_laws(runs, options);
  EXPECT_EQ(runs[0].laws.pressure_punch.model, "sigma = K_H (rho - rho_c)^beta_H");
  EXPECT_EQ(runs[0].laws.pressure_punch.find("K_NL"), nullptr);
  EXPECT_EQ(find_hertz_reference(runs, runs[0]), nullptr);
  EXPECT_EQ(find_hertz_reference(runs, runs[1]), nullptr);  // a spring run is no Hertz run
  EXPECT_TRUE(runs[1].laws.hertz_reference.empty());
  EXPECT_EQ(law_title(runs[0].info), "spring");
  EXPECT_EQ(law_title(RunInfo{.law = "hertz"}), "Hertz");
}

TEST(RunAnalysis, DistributionFitsFollowTheConstruction) {
  // A short run with the distribution fits on: the PP and PW reduced forms converge and
  // alpha_PP tracks the constructed 1 + 0.8 (rho - rho_c)^0.2 (samples are divided by
  // their mean, which shifts the shape a little: 0.15 tolerance).
  const SyntheticLaws laws;
  AnalysisOptions options;
  options.threads = 2;
  options.max_likelihood_samples = 4000;
  const std::vector<double> rho{0.62, 0.75, 0.9};
  RunInfo info{.path = "d", .law = "hertz", .materials = {{7e9, 0.35}}, .status = "complete"};
  const RunAnalysis run = analyze_run(
      info, 3,
      [&](int k) { return lattice_frame(bed(), laws, rho[static_cast<std::size_t>(k)], k, 99); },
      options);
  for (const FrameAnalysis& f : run.frames) {
    ASSERT_TRUE(f.pp.force_fit.likelihood.ok()) << f.pp.force_fit.likelihood.brief_report();
    EXPECT_NEAR(f.pp.force_fit.likelihood.value("alpha"), laws.alpha_pp(f.relative_density), 0.15);
    EXPECT_LE(f.pp.force_fit.samples_used, 4000);
    ASSERT_TRUE(f.pw.force_fit.likelihood.ok()) << f.pw.force_fit.likelihood.brief_report();
    // PW mixes three walls whose mean contact forces differ in these synthetic frames, so
    // its shape is not the constructed one: convergence is what is checked.
    EXPECT_TRUE(f.pp.free_force_fit.likelihood.ok() ||
                f.pp.free_force_fit.likelihood.status == fitting::FitStatus::singular)
        << f.pp.free_force_fit.likelihood.brief_report();
  }
}

}  // namespace
}  // namespace gcm::analysis
