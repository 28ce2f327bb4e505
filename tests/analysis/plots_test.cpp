// The plot scripts on small hand-made reports: the axis ranges follow the data they draw
// (written as explicit set xrange/yrange).
#include "gcm/analysis/plots.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gcm/analysis/report.hpp"
#include "synthetic_frames.hpp"

namespace gcm::analysis {
namespace {

namespace fs = std::filesystem;

class Scratch {
 public:
  Scratch() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            fmt::format("gcm-plots-{}-{}-{}", test->test_suite_name(), test->name(), ::getpid());
    fs::remove_all(path_);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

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

}  // namespace
}  // namespace gcm::analysis
