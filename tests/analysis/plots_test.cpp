// The plot scripts on small hand-made reports: the axis ranges follow the data they draw
// (written as explicit set xrange/yrange), and the force-chain plot lists exactly the
// strong contacts of its frame with their endpoints.
#include "gcm/analysis/plots.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../scratch_dir.hpp"
#include "gcm/analysis/force_chains.hpp"
#include "gcm/analysis/report.hpp"
#include "synthetic_frames.hpp"

namespace gcm::analysis {
namespace {

namespace fs = std::filesystem;

using Scratch = gcm::testing::ScratchDir;

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The first "set AXISrange [...]" line of a script, or "" when there is none.
std::string range_line(const std::string& script, const std::string& axis) {
  const std::string key = "set " + axis + "range ";
  const std::size_t at = script.find(key);
  if (at == std::string::npos) return {};
  return script.substr(at, script.find('\n', at) - at);
}

fitting::FitResult rho_c_only(double rho_c) {
  fitting::FitResult fit;
  fit.status = fitting::FitStatus::converged;
  fit.parameters.push_back({.name = "rho_c", .value = rho_c});
  return fit;
}

// One Hertz run with rho_c = 0.6 and five converged frames above it: punch pressures from
// 1e5 to 1e8 Pa (walls the same), Z-bar from 5.5 to 8, and two frames with a P(f)
// histogram. No fitted curves: the ranges come from the points alone.
Report hand_report() {
  RunAnalysis run;
  run.info = {.path = "runs/hand", .law = "hertz", .status = "complete"};
  run.poisson_ratio = 0.35;
  const double rho[] = {0.62, 0.65, 0.7, 0.8, 0.88};
  const double punch[] = {1e5, 1e6, 1e7, 3e7, 1e8};
  const double z[] = {5.5, 6.0, 6.8, 7.5, 8.0};
  for (int k = 0; k < 5; ++k) {
    FrameAnalysis f;
    f.step = k;
    f.relative_density = rho[k];
    f.converged = true;
    f.pressure.punch = punch[k];
    f.pressure.die_wall = punch[k];
    f.coordination.mean = z[k];
    f.coordination.bulk_particles = 100;
    Histogram& h = f.pp.force_histogram;
    h.bin_width = 0.1;
    h.counts = {50, 120, 30, 0, 1};
    h.density = {0.5, 1.2, 0.3, 0.0, 0.002};  // the nonzero bins span [0.002, 1.2]
    f.pp.count = 201;
    run.frames.push_back(f);
  }
  run.laws.coordination = rho_c_only(0.6);
  return Report{.generator = "plots test", .runs = {run}};
}

// A pressure series from 1e5 to 1e8 Pa is 0.1 to 100 MPa: three decades on the log plot,
// not the four empty ones below it a fixed window (or a curve from 1e-5 above rho_c) gave.
TEST(PlotRanges, PressureLogSpansTheDecadesOfTheData) {
  Scratch scratch;
  write_plot_scripts(hand_report(), scratch.path());
  const std::string gp = read_text(scratch.path() / "pressure_log.gp");
  EXPECT_EQ(range_line(gp, "y"), "set yrange [1e-1:1e2]") << gp;
  // rho - rho_c from 0.02 to 0.28.
  EXPECT_EQ(range_line(gp, "x"), "set xrange [1e-2:1e0]") << gp;
  // The linear plot: the densities, and the pressures from 0.
  const std::string linear = read_text(scratch.path() / "pressure.gp");
  EXPECT_EQ(range_line(linear, "x"), "set xrange [0.61:0.89]") << linear;
  EXPECT_EQ(range_line(linear, "y"), "set yrange [0:110]") << linear;
}

TEST(PlotRanges, DensityPlotsSpanTheDensitiesPresent) {
  Scratch scratch;
  write_plot_scripts(hand_report(), scratch.path());
  // rho from 0.62 to 0.88, widened by 3 % of the span and rounded out to 0.01; Z from 5.5
  // to 8 likewise to 0.1.
  const std::string gp = read_text(scratch.path() / "coordination.gp");
  EXPECT_EQ(range_line(gp, "x"), "set xrange [0.61:0.89]") << gp;
  EXPECT_EQ(range_line(gp, "y"), "set yrange [5.4:8.1]") << gp;
}

// P(f) on a log axis: the decades of the nonzero bins (0.002 ... 1.2), not [1e-4:30];
// f from the first to the last nonzero bin's edge (0 to 0.5).
TEST(PlotRanges, ForceDistributionSpansTheNonzeroBins) {
  Scratch scratch;
  write_plot_scripts(hand_report(), scratch.path());
  const std::string gp = read_text(scratch.path() / "forces_pp_run0.gp");
  EXPECT_EQ(gp.find("1e-4:30"), std::string::npos) << gp;
  EXPECT_EQ(range_line(gp, "y"), "set yrange [1e-3:1e1]") << gp;
  EXPECT_EQ(range_line(gp, "x"), "set xrange [0:0.52]") << gp;
}

// With the paper's laws fitted (a synthetic run), the log plot's curves start at the first
// point: x spans exactly the decades of the points, y at most one decade beyond theirs.
// Here rho_c is held just below the first jammed frame: that frame, at rho - rho_c ~ 1e-9,
// is left out (and counted in the key) rather than stretching x over eight empty decades.
TEST(PlotRanges, PressureLogCurvesStayOverThePoints) {
  AnalysisOptions options;
  options.fit_distributions = false;
  const testing::LatticeBed bed{.die_radius_radii = 10.0, .layers = 10};
  std::vector<double> rho{0.57, 0.58};
  for (int k = 0; k < 12; ++k) rho.push_back(0.59 + 0.025 * k);
  RunInfo info{.path = "runs/hertz", .law = "hertz", .materials = {bed.material}};
  Report report{.generator = "plots test", .options = options};
  report.runs.push_back(analyze_run(
      info, static_cast<int>(rho.size()),
      [&](int k) {
        return testing::lattice_frame(bed, testing::SyntheticLaws{},
                                      rho[static_cast<std::size_t>(k)], k, 7);
      },
      options));
  fit_all_laws(report.runs, options);
  const RunAnalysis& run = report.runs.front();
  ASSERT_TRUE(run.laws.pressure_punch.ok()) << run.laws.pressure_punch.brief_report();
  const double rho_c = run.laws.coordination.value("rho_c");
  double x_low = INFINITY, x_high = 0.0, p_low = INFINITY, p_high = 0.0;
  for (const FrameAnalysis& f : run.frames) {
    for (double p : {f.pressure.punch, f.pressure.die_wall}) {
      const double x = f.relative_density - rho_c;
      if (!(x >= 1e-4 && p > 0.0)) continue;  // nearer rho_c: not shown
      x_low = std::min(x_low, x);
      x_high = std::max(x_high, x);
      p_low = std::min(p_low, p / 1e6);
      p_high = std::max(p_high, p / 1e6);
    }
  }
  Scratch scratch;
  write_plot_scripts(report, scratch.path());
  const std::string gp = read_text(scratch.path() / "pressure_log.gp");
  EXPECT_EQ(range_line(gp, "x"),
            fmt::format("set xrange [1e{}:1e{}]", static_cast<int>(std::floor(std::log10(x_low))),
                        static_cast<int>(std::ceil(std::log10(x_high)))))
      << gp;
  EXPECT_NE(gp.find("(1 frame at ρ - ρ_c < 0.0001 not shown)"), std::string::npos) << gp;
  int y_low = 0, y_high = 0;
  ASSERT_EQ(std::sscanf(range_line(gp, "y").c_str(), "set yrange [1e%d:1e%d]", &y_low, &y_high), 2)
      << gp;
  EXPECT_GE(y_low, static_cast<int>(std::floor(std::log10(p_low))) - 1) << gp;
  EXPECT_LE(y_low, static_cast<int>(std::floor(std::log10(p_low)))) << gp;
  EXPECT_LE(y_high, static_cast<int>(std::ceil(std::log10(p_high))) + 1) << gp;
  EXPECT_GE(y_high, static_cast<int>(std::ceil(std::log10(p_high)))) << gp;
}

// Four spheres in a die of radius 10 m, height 20 m (units are the test's), five contacts
// of mean force 6.4 N: three carry more (a pair, the lower punch, the die wall), two less
// (a pair, the upper punch).
//
//   c  contact      P     strong  segment
//   0  (0,1)        7     yes     (0,0,1) -> (0,0,3)
//   1  (1,2)        1     no
//   2  (0,lower)    14    yes     (0,0,1) -> (0,0,0)
//   3  (3,die)      8     yes     (5.4,7.2,19) -> (6,8,19)  (r = 9 -> 10)
//   4  (3,upper)    2     no
Frame chains_frame() {
  Frame frame;
  frame.step = 7;
  frame.relative_density = 0.8;
  frame.converged = true;
  frame.law = "hertz";
  frame.die = Die{.radius = 10.0, .z_lower = 0.0, .z_upper = 20.0};
  Packing& p = frame.packing;
  p.materials = {{.young_modulus = 7e9, .poisson_ratio = 0.35}};
  p.positions.resize(3, 4);
  p.positions.col(0) << 0, 0, 1;
  p.positions.col(1) << 0, 0, 3;
  p.positions.col(2) << 2, 0, 3;
  p.positions.col(3) << 5.4, 7.2, 19;
  p.radii = Eigen::VectorXd::Ones(4);
  p.material.assign(4, 0);
  ContactSet& c = frame.contacts;
  c.push_back(0, 1, 0.01, 0.0, 7.0, 0.1);
  c.push_back(1, 2, 0.01, 0.0, 1.0, 0.1);
  c.push_back(0, kLowerPunch, 0.01, 0.0, 14.0, 0.1);
  c.push_back(3, kDieWall, 0.01, 0.0, 8.0, 0.1);
  c.push_back(3, kUpperPunch, 0.01, 0.0, 2.0, 0.1);
  return frame;
}

using Segment = std::vector<double>;  // x0 y0 z0 x1 y1 z1

std::map<std::pair<int, int>, Segment> expected_strong() {
  return {{{0, 1}, {0, 0, 1, 0, 0, 3}},
          {{0, kLowerPunch}, {0, 0, 1, 0, 0, 0}},
          {{3, kDieWall}, {5.4, 7.2, 19, 6, 8, 19}}};
}

TEST(ForceChains, StrongContactsOfAHandFrameAreSegmentsToTheirPartners) {
  // Pair forces 7 and 1: f_mean = 4; above 1 x f_mean: the pair at 7, the lower punch at
  // 14 and the die wall at 8 (the upper punch at 2 and the pair at 1 are below).
  const ForceChains chains = force_chains(chains_frame(), 1.0);
  EXPECT_EQ(chains.step, 7);
  EXPECT_DOUBLE_EQ(chains.relative_density, 0.8);
  EXPECT_EQ(chains.contacts, 5);
  EXPECT_DOUBLE_EQ(chains.mean_force, 4.0);
  EXPECT_DOUBLE_EQ(chains.ratio, 1.0);
  const auto expected = expected_strong();
  ASSERT_EQ(chains.segments.size(), expected.size());
  const double forces[] = {7.0, 14.0, 8.0};  // contact order
  for (std::size_t s = 0; s < chains.segments.size(); ++s) {
    const ChainSegment& one = chains.segments[s];
    EXPECT_DOUBLE_EQ(one.force, forces[s]);
    const auto found = expected.find({one.i, one.j});
    ASSERT_NE(found, expected.end()) << one.i << " " << one.j;
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(one.from[static_cast<std::size_t>(d)], found->second[static_cast<std::size_t>(d)],
                  1e-12);
      EXPECT_NEAR(one.to[static_cast<std::size_t>(d)],
                  found->second[static_cast<std::size_t>(d + 3)], 1e-12);
    }
  }
}

TEST(ForceChains, ThePapersThresholdKeepsOnlyTheForcesAboveTwoAndAHalfMeans) {
  // f_mean = 4 (pairs only): above 2.5 x 4 = 10 only the lower punch contact at 14.
  const ForceChains chains = force_chains(chains_frame(), AnalysisOptions{}.chains_ratio);
  EXPECT_DOUBLE_EQ(chains.ratio, 2.5);
  ASSERT_EQ(chains.segments.size(), 1u);
  EXPECT_EQ(chains.segments[0].j, kLowerPunch);
  EXPECT_DOUBLE_EQ(chains.segments[0].force, 14.0);
  AnalysisOptions bad;
  bad.chains_ratio = 0.0;
  EXPECT_NE(bad.validate().find("chains_ratio"), std::string::npos);
}

// The plot's data: every row of the segment blocks is one strong contact, in mm, with
// f / f_mean and P; the axes are the die's.
TEST(ForceChains, PlotDataListsExactlyTheStrongContacts) {
  Report report = hand_report();
  RunAnalysis& run = report.runs.front();
  run.force_chains = force_chains(chains_frame(), 1.0);
  run.force_chains.frame = 3;
  run.force_chains.target_density = 0.8;
  run.force_chains.max_density = 0.88;
  Scratch scratch;
  const std::vector<std::string> names = write_plot_scripts(report, scratch.path());
  ASSERT_NE(std::find(names.begin(), names.end(), "force_chains_run0"), names.end());
  std::istringstream dat(read_text(scratch.path() / "force_chains_run0.dat"));
  auto expected = expected_strong();
  bool segments = false;
  int rows = 0;
  for (std::string line; std::getline(dat, line);) {
    if (line.starts_with("#")) {
      segments = line.find("force_over_mean") != std::string::npos;
      continue;
    }
    if (!segments || line.empty() || line.starts_with("NaN")) continue;
    std::istringstream in(line);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    ASSERT_EQ(v.size(), 10u) << line;
    ++rows;
    const std::pair<int, int> key{static_cast<int>(v[8]), static_cast<int>(v[9])};
    const auto found = expected.find(key);
    ASSERT_NE(found, expected.end()) << line;
    for (std::size_t d = 0; d < 6; ++d) EXPECT_NEAR(v[d], 1e3 * found->second[d], 1e-6) << line;
    EXPECT_NEAR(v[6], v[7] / 4.0, 1e-9) << line;
    expected.erase(found);
  }
  EXPECT_EQ(rows, 3);
  EXPECT_TRUE(expected.empty());
  const std::string gp = read_text(scratch.path() / "force_chains_run0.gp");
  EXPECT_NE(gp.find("splot 'force_chains_run0.dat'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("at ρ = 0.8000, step 7 ("), std::string::npos) << gp;
  EXPECT_EQ(gp.find("densest"), std::string::npos) << gp;
  EXPECT_EQ(range_line(gp, "x"), "set xrange [-10000:10000]") << gp;
  EXPECT_EQ(range_line(gp, "z"), "set zrange [0:20000]") << gp;
  // 14 / 4: the colour scale ends at the strongest contact.
  EXPECT_EQ(range_line(gp, "cb"), "set cbrange [1:3.5]") << gp;
  // A run that never reaches the density says which frame it shows.
  run.force_chains.max_density = 0.75;
  write_plot_scripts(report, scratch.path());
  EXPECT_NE(read_text(scratch.path() / "force_chains_run0.gp")
                .find("the densest frame (the run does not reach ρ = 0.8)"),
            std::string::npos);
}

// analyze_run keeps the converged frame nearest options.chains_density, the densest when
// the run stays below it, whatever the threads.
TEST(ForceChains, TheRunKeepsTheConvergedFrameNearestTheDensity) {
  const testing::LatticeBed bed{.die_radius_radii = 8.0, .layers = 8};
  const std::vector<double> rho{0.6, 0.79, 0.83, 0.9};
  const RunInfo info{.path = "runs/chains", .law = "hertz", .materials = {bed.material}};
  auto load = [&](int k) {
    // 0.79 is nearest 0.8 but did not converge.
    return testing::lattice_frame(bed, testing::SyntheticLaws{}, rho[static_cast<std::size_t>(k)],
                                  10 + k, 11, k != 1);
  };
  for (int threads : {1, 2}) {
    AnalysisOptions options;
    options.fit_distributions = false;
    options.threads = threads;
    const RunAnalysis near = analyze_run(info, 4, load, options);
    EXPECT_EQ(near.force_chains.frame, 2) << threads;
    EXPECT_EQ(near.force_chains.step, 12);
    EXPECT_DOUBLE_EQ(near.force_chains.target_density, 0.8);
    EXPECT_DOUBLE_EQ(near.force_chains.max_density, 0.9);
    EXPECT_FALSE(near.force_chains.segments.empty());
    options.chains_density = 0.95;
    const RunAnalysis beyond = analyze_run(info, 4, load, options);
    EXPECT_EQ(beyond.force_chains.frame, 3) << threads;
    const ForceChains expected = force_chains(load(3), options.chains_ratio);
    EXPECT_EQ(beyond.force_chains.segments.size(), expected.segments.size());
    EXPECT_DOUBLE_EQ(beyond.force_chains.mean_force, expected.mean_force);
  }
  AnalysisOptions bad;
  bad.chains_density = 0.0;
  EXPECT_NE(bad.validate().find("chains_density"), std::string::npos);
}

}  // namespace
}  // namespace gcm::analysis
