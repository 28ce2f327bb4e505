// report.json layout (docs/design.md §3.6), the tables and the plot scripts, on a
// synthetic run.
#include "gcm/analysis/report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gcm/analysis/plots.hpp"
#include "synthetic_frames.hpp"

namespace gcm::analysis {
namespace {

using Json = nlohmann::json;

Report synthetic_report() {
  AnalysisOptions options;
  options.fit_distributions = false;
  const testing::LatticeBed bed{.die_radius_radii = 14.0, .layers = 14};
  std::vector<double> rho{0.57, 0.58};
  for (int k = 0; k < 14; ++k) rho.push_back(0.59 + 0.025 * k);
  RunInfo info{.path = "runs/hertz-0.35",
               .law = "hertz",
               .materials = {bed.material},
               .status = "failed",
               .message = "step 17 failed"};
  Report report{.generator = "gcm-analyze test", .options = options};
  report.runs.push_back(analyze_run(
      info, static_cast<int>(rho.size()),
      [&](int k) {
        return testing::lattice_frame(bed, testing::SyntheticLaws{},
                                      rho[static_cast<std::size_t>(k)], k, 5, k != 9);
      },
      options));
  fit_all_laws(report.runs, options);
  return report;
}

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { report_ = new Report(synthetic_report()); }
  static void TearDownTestSuite() { delete report_; }
  static const Report& report() { return *report_; }

 private:
  static Report* report_;
};
Report* ReportTest::report_ = nullptr;

TEST_F(ReportTest, JsonHasTheDesignKeys) {
  const Json j = Json::parse(report_json(report()));
  EXPECT_EQ(j["format"], "gcm-report");
  EXPECT_EQ(j["format_version"], 1);
  EXPECT_DOUBLE_EQ(j["parameters"]["eps_tol"].get<double>(), 5e-5);
  EXPECT_DOUBLE_EQ(j["parameters"]["gap_radii"].get<double>(), 4.0);
  ASSERT_EQ(j["runs"].size(), 1u);
  const Json& run = j["runs"][0];
  EXPECT_EQ(run["path"], "runs/hertz-0.35");
  EXPECT_EQ(run["law"], "hertz");
  EXPECT_DOUBLE_EQ(run["poisson_ratio"].get<double>(), 0.35);
  EXPECT_EQ(run["status"], "failed");
  EXPECT_EQ(run["message"], "step 17 failed");
  ASSERT_EQ(run["frames"].size(), 16u);
  const Json& frame = run["frames"][5];
  const FrameAnalysis& f = report().runs[0].frames[5];
  EXPECT_EQ(frame["step"], 5);
  EXPECT_DOUBLE_EQ(frame["relative_density"].get<double>(), f.relative_density);
  for (const char* key : {"mean", "variance", "bulk_particles", "rattler_fraction", "histogram"}) {
    EXPECT_TRUE(frame["coordination"].contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(frame["coordination"]["mean"].get<double>(), f.coordination.mean);
  EXPECT_EQ(frame["coordination"]["histogram"].size(), f.coordination.histogram.size());
  for (const char* key : {"upper_punch", "lower_punch", "die_wall"}) {
    EXPECT_TRUE(frame["pressure"].contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(frame["pressure"]["upper_punch"].get<double>(), f.pressure.upper_punch);
  EXPECT_EQ(frame["forces"]["pp"]["count"], f.pp.count);
  EXPECT_DOUBLE_EQ(frame["forces"]["pw"]["mean"].get<double>(), f.pw.mean_force);
  EXPECT_FALSE(run["frames"][9]["converged"].get<bool>());
  EXPECT_TRUE(run["frames"][9]["excluded_from_fits"].get<bool>());
  for (const char* fit : {"coordination", "neighbours", "pressure_punch", "pressure_wall"}) {
    EXPECT_TRUE(run["fits"].contains(fit)) << fit;
  }
}

TEST_F(ReportTest, FitObjectsCarryValuesIntervalsAndStatistics) {
  const Json j = Json::parse(report_json(report()));
  const Json& fit = j["runs"][0]["fits"]["coordination"];
  const fitting::FitResult& c = report().runs[0].laws.coordination;
  ASSERT_TRUE(c.ok()) << c.brief_report();
  EXPECT_EQ(fit["status"], "converged");
  EXPECT_EQ(fit["model"], "Z - Z_c = Z_0 (rho - rho_c)^theta");
  for (const char* name : {"rho_c", "Z_c", "Z_0", "theta"}) {
    const Json& p = fit["parameters"][name];
    const fitting::ParameterEstimate& e = *c.find(name);
    EXPECT_DOUBLE_EQ(p["value"].get<double>(), e.value) << name;
    EXPECT_DOUBLE_EQ(p["stderr"].get<double>(), e.std_error) << name;
    EXPECT_DOUBLE_EQ(p["ci95"][0].get<double>(), e.ci95_low) << name;
    EXPECT_DOUBLE_EQ(p["ci95"][1].get<double>(), e.ci95_high) << name;
    EXPECT_DOUBLE_EQ(p["ci95_percent"].get<double>(), e.ci95_percent) << name;
    EXPECT_FALSE(p["held"].get<bool>());
  }
  EXPECT_EQ(fit["dof"], c.dof);
  EXPECT_DOUBLE_EQ(fit["r2"].get<double>(), c.r2);
  EXPECT_DOUBLE_EQ(fit["reduced_chi2"].get<double>(), c.reduced_chi2);
  EXPECT_DOUBLE_EQ(fit["aic"].get<double>(), c.aic);
  const Json& punch = j["runs"][0]["fits"]["pressure_punch"];
  EXPECT_TRUE(punch["parameters"]["rho_c"]["held"].get<bool>());
  EXPECT_TRUE(punch["parameters"].contains("K_H"));
  EXPECT_TRUE(punch["parameters"].contains("beta_H"));
  // A fit that could not be done is a status, never a number.
  const Json& alpha = j["runs"][0]["fits"]["alpha_pp"];
  EXPECT_NE(alpha["status"], "converged");
  EXPECT_TRUE(alpha["parameters"].empty());
  EXPECT_TRUE(alpha["r2"].is_null());
  // Distribution fits were switched off: statuses, no numbers.
  const Json& d = j["runs"][0]["frames"][5]["distributions"]["pp_force"];
  EXPECT_EQ(d["likelihood"]["status"], "invalid_input");
  EXPECT_TRUE(d["shape"].is_null());
}

TEST_F(ReportTest, TablesShowTheFitsLikeThePaper) {
  const std::string md = tables_markdown(report());
  const fitting::FitResult& c = report().runs[0].laws.coordination;
  const std::string rho_c = fmt::format("{:.4g}", c.value("rho_c"));
  EXPECT_NE(md.find("| Hertz, nu = 0.35 | " + rho_c + " ±"), std::string::npos) << md;
  EXPECT_NE(md.find("| Punch (Hertz, nu = 0.35) |"), std::string::npos);
  EXPECT_NE(md.find("| 1270 |"), std::string::npos) << md;  // E/(2 pi (1-nu^2)), MPa
  EXPECT_NE(md.find("step 17 failed"), std::string::npos);
  const std::string tex = tables_latex(report());
  EXPECT_NE(tex.find("\\begin{tabular}{c|c|ccc|ccc}"), std::string::npos);
  EXPECT_NE(tex.find("Hertz, $\\nu=0.35$ & $" + rho_c + "$"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\begin{tabular}{c|cc|c|cc}"), std::string::npos);
  EXPECT_NE(tex.find("$\\pm"), std::string::npos);
}

TEST_F(ReportTest, FilesAreWrittenWholeAndPlotScriptsAreComplete) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("gcm-analysis-report-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  write_report(report(), dir);
  for (const char* name : {"report.json", "tables.md", "tables.tex"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  const std::vector<std::string> names = write_plot_scripts(report(), dir / "plots");
  EXPECT_NE(std::find(names.begin(), names.end(), "coordination"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "pressure"), names.end());
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
  std::ifstream gp(dir / "plots" / "coordination.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("set output \"coordination.png\".suffix"), std::string::npos);
  EXPECT_NE(script.find("set output \"coordination.svg\".suffix"), std::string::npos);
  if (const auto gnuplot = find_on_path("gnuplot")) {
    const PlotRendering drawn = render_plots(*gnuplot, dir / "plots", names);
    EXPECT_TRUE(drawn.failed.empty()) << drawn.failed.front();
    EXPECT_TRUE(std::filesystem::exists(dir / "plots" / "coordination.png"));
    EXPECT_TRUE(std::filesystem::exists(dir / "plots" / "pressure.svg"));
    EXPECT_FALSE(std::filesystem::exists(dir / "plots" / "pressure.svg.tmp"));
  }
  std::filesystem::remove_all(dir);
}

// A rho_c held at its profile optimum (laws.hpp: the free refit failed, typically by
// leaving the bracket) is shown as "(held)" like a parameter taken from another fit; a
// note with the fit's message says where it is held and why.
TEST_F(ReportTest, TablesExplainARhoCHeldAtItsProfileOptimum) {
  EXPECT_EQ(tables_markdown(report()).find("coordination fit: rho_c held"), std::string::npos);
  Report edge = report();
  fitting::FitResult& c = edge.runs[0].laws.coordination;
  ASSERT_TRUE(c.ok());
  for (fitting::ParameterEstimate& p : c.parameters) {
    if (p.name != "rho_c") continue;
    p.fixed = true;
    p.std_error = 0.0;
  }
  c.message = "rho_c held at the profile optimum 0.58 in its bracket [0.58, 0.59]";
  const std::string md = tables_markdown(edge);
  EXPECT_NE(md.find(fmt::format("| Hertz, nu = 0.35 | {:.4g} (held) |", c.value("rho_c"))),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("- Hertz, nu = 0.35: coordination fit: rho_c held at the profile optimum 0.58 "
                    "in its bracket [0.58, 0.59]"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("or a rho_c held at the optimum of its profile"), std::string::npos);
}

std::string read_script(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// With several runs the plots that hold every run put their key (three or four lines per
// run) outside the graph: inside, four runs' keys covered the jamming onset of Z(rho) and
// the whole log-log pressure graph. One run keeps the key inside.
TEST_F(ReportTest, PlotsOfSeveralRunsPutTheKeyOutsideTheGraph) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gcm-analysis-keys-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  Report several = report();
  several.runs.push_back(several.runs.front());
  several.runs.back().info.path = "runs/hertz-0.35-again";
  write_plot_scripts(several, dir / "several");
  write_plot_scripts(report(), dir / "one");
  for (const char* name : {"coordination", "neighbours", "pressure", "pressure_log"}) {
    const std::string file = std::string(name) + ".gp";
    EXPECT_NE(read_script(dir / "several" / file).find("set key outside right top box"),
              std::string::npos)
        << name;
    EXPECT_EQ(read_script(dir / "one" / file).find("set key outside"), std::string::npos) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gcm::analysis
