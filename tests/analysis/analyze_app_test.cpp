// gcm-analyze end to end: a tiny run directory written with io (RunDirectory), analysed by
// the real executable; every number checked here is recomputed from the frames by the
// test's own loops, not by the analysis library. Bad inputs exit 2 naming the file.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "../scratch_dir.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/provenance.hpp"
#include "gcm/io/run_directory.hpp"
#include "synthetic_frames.hpp"

namespace gcm {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

constexpr double kRelative = 1e-9;
constexpr double kEpsTol = 5e-5;

const analysis::testing::LatticeBed kBed{.die_radius_radii = 9.0, .layers = 9};
const std::vector<double> kDensities{0.57, 0.60, 0.65, 0.70, 0.80, 0.90};
constexpr int kUnconverged = 3;

using Scratch = gcm::testing::ScratchDir;

fs::path write_run(const fs::path& dir, const std::string& law = "hertz", int seed = 3) {
  const std::string config =
      fmt::format(R"({{
      "particles": {{"count": {}, "radius": 1.25e-4,
                    "materials": [{{"young_modulus": 7e9, "poisson_ratio": 0.35}}]}},
      "die": {{"diameter": {}}},
      "bed": {{"method": "ballistic", "seed": {}}},
      "law": {{"type": "{}"}}}})",
                  kBed.particles(), 2.0 * kBed.die_radius_radii * kBed.radius, seed, law);
  const SimulationConfig parsed = io::parse_config(config, dir.parent_path(), "test.json");
  analysis::testing::LatticeBed bed = kBed;
  bed.law = law;
  io::RunDirectory run =
      io::RunDirectory::create(dir, parsed, io::current_provenance(1, seed), bed.traits());
  for (std::size_t k = 0; k < kDensities.size(); ++k) {
    const int step = static_cast<int>(k);
    run.commit_frame(
        analysis::testing::lattice_frame(bed, analysis::testing::SyntheticLaws{}, kDensities[k],
                                         step, 40 + k, step != kUnconverged),
        {.iterations = 3, .seconds = 0.1});
  }
  run.set_status(io::RunStatus::complete);
  return dir;
}

struct Outcome {
  int status = -1;
  std::string err;
};

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

/// Runs gcm-analyze with `arguments` (and environment assignments `environment`, e.g.
/// "PATH=/x"), capturing stderr.
Outcome analyze(const std::string& arguments, const fs::path& scratch,
                const std::string& environment = {}) {
  const fs::path err = scratch / "stderr.txt";
  const std::string command = (environment.empty() ? "" : "env " + environment + " ") +
                              quote(GCM_ANALYZE_EXE) + " " + arguments + " 2> " +
                              quote(err.string()) + " > /dev/null";
  const int raw = std::system(command.c_str());
  Outcome out;
  out.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err);
  out.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return out;
}

Json read_json(const fs::path& file) {
  std::ifstream in(file);
  return Json::parse(in);
}

void expect_relative(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, kRelative * std::abs(expected)) << what;
}

// The statistics the report must hold, computed here from the definitions.
struct Expected {
  double z_mean = 0, z_variance = 0;
  int bulk = 0;
  double upper = 0, lower = 0, wall = 0;
  double pp_mean = 0, pw_mean = 0;
  int pp = 0, pw = 0;
};

Expected recompute(const Frame& f) {
  const int n = f.packing.size();
  double r_mean = 0.0;
  for (int i = 0; i < n; ++i) r_mean += f.packing.radii[i];
  r_mean /= n;
  std::vector<bool> bulk(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto x = f.packing.positions.col(i);
    const double d = std::min({f.die.radius - std::sqrt(x[0] * x[0] + x[1] * x[1]),
                               x[2] - f.die.z_lower, f.die.z_upper - x[2]});
    bulk[static_cast<std::size_t>(i)] = d >= 4.0 * r_mean;
  }
  std::vector<int> z(static_cast<std::size_t>(n), 0);
  Expected e;
  double pp_sum = 0.0, pw_sum = 0.0;
  const ContactSet& c = f.contacts;
  for (int k = 0; k < c.size(); ++k) {
    const auto s = static_cast<std::size_t>(k);
    const int i = c.i[s], j = c.j[s];
    if (j == kUpperPunch) e.upper += c.force[s];
    if (j == kLowerPunch) e.lower += c.force[s];
    if (j == kDieWall) e.wall += c.force[s];
    const double scale = j < 0 ? 2.0 * f.packing.radii[i] : f.packing.radii[i] + f.packing.radii[j];
    if (!((c.overlap[s] + c.nonlocal[s]) / scale > kEpsTol)) continue;
    if (j < 0) {
      pw_sum += c.force[s];
      ++e.pw;
      continue;
    }
    ++z[static_cast<std::size_t>(i)];
    ++z[static_cast<std::size_t>(j)];
    if (bulk[static_cast<std::size_t>(i)] && bulk[static_cast<std::size_t>(j)]) {
      pp_sum += c.force[s];
      ++e.pp;
    }
  }
  double sum = 0.0, squares = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!bulk[static_cast<std::size_t>(i)]) continue;
    ++e.bulk;
    sum += z[static_cast<std::size_t>(i)];
    squares += static_cast<double>(z[static_cast<std::size_t>(i)]) * z[static_cast<std::size_t>(i)];
  }
  e.z_mean = sum / e.bulk;
  e.z_variance = squares / e.bulk - e.z_mean * e.z_mean;
  const double area = std::numbers::pi * f.die.radius * f.die.radius;
  e.upper /= area;
  e.lower /= area;
  e.wall /= 2.0 * std::numbers::pi * f.die.radius * (f.die.z_upper - f.die.z_lower);
  e.pp_mean = pp_sum / e.pp;
  e.pw_mean = pw_sum / e.pw;
  return e;
}

TEST(AnalyzeApp, ReportAgreesWithAnIndependentRecomputation) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  const fs::path out = scratch.path() / "out";
  const Outcome o =
      analyze(quote(run.string()) + " --out " + quote(out.string()) + " --quiet", scratch.path());
  ASSERT_EQ(o.status, 0) << o.err;
  const Json report = read_json(out / "report.json");
  EXPECT_EQ(report["format"], "gcm-report");
  EXPECT_EQ(report["format_version"], 1);
  for (const char* key : {"eps_tol", "gap_radii"}) EXPECT_TRUE(report["parameters"].contains(key));
  ASSERT_EQ(report["runs"].size(), 1u);
  const Json& r = report["runs"][0];
  for (const char* key : {"path", "law", "poisson_ratio", "frames", "fits"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  EXPECT_EQ(r["law"], "hertz");
  EXPECT_DOUBLE_EQ(r["poisson_ratio"].get<double>(), 0.35);
  for (const char* fit : {"coordination", "neighbours", "pressure_punch", "pressure_wall"}) {
    ASSERT_TRUE(r["fits"].contains(fit)) << fit;
    for (const char* key : {"model", "status", "parameters", "dof", "r2", "reduced_chi2", "aic"}) {
      EXPECT_TRUE(r["fits"][fit].contains(key)) << fit << "." << key;
    }
  }
  ASSERT_EQ(r["frames"].size(), kDensities.size());
  for (std::size_t k = 0; k < kDensities.size(); ++k) {
    const Frame frame = io::read_frame(io::frame_path(run, static_cast<int>(k)));
    const Expected e = recompute(frame);
    const Json& f = r["frames"][k];
    const std::string at = "frame " + std::to_string(k);
    EXPECT_EQ(f["step"], static_cast<int>(k));
    EXPECT_EQ(f["converged"].get<bool>(), static_cast<int>(k) != kUnconverged);
    EXPECT_EQ(f["coordination"]["bulk_particles"], e.bulk) << at;
    expect_relative(f["coordination"]["mean"].get<double>(), e.z_mean, at + " Z");
    expect_relative(f["coordination"]["variance"].get<double>(), e.z_variance, at + " Var(Z)");
    expect_relative(f["pressure"]["upper_punch"].get<double>(), e.upper, at + " upper");
    expect_relative(f["pressure"]["lower_punch"].get<double>(), e.lower, at + " lower");
    expect_relative(f["pressure"]["die_wall"].get<double>(), e.wall, at + " wall");
    EXPECT_EQ(f["forces"]["pp"]["count"], e.pp) << at;
    EXPECT_EQ(f["forces"]["pw"]["count"], e.pw) << at;
    if (e.pp > 0) {
      expect_relative(f["forces"]["pp"]["mean"].get<double>(), e.pp_mean, at + " PP");
    }
    if (e.pw > 0) {
      expect_relative(f["forces"]["pw"]["mean"].get<double>(), e.pw_mean, at + " PW");
    }
  }
  // The unconverged frame is flagged and out of the jammed window.
  EXPECT_TRUE(r["frames"][kUnconverged]["excluded_from_fits"].get<bool>());
  for (const Json& step : r["jamming"]["steps"]) EXPECT_NE(step.get<int>(), kUnconverged);
  EXPECT_TRUE(fs::exists(out / "tables.md"));
  EXPECT_TRUE(fs::exists(out / "tables.tex"));
  EXPECT_TRUE(fs::exists(out / "plots" / "coordination.gp"));
  EXPECT_TRUE(fs::exists(out / "plots" / "structure.gp"));
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
}

// Runs whose configs differ only in the bed's seed are one ensemble; another law is not.
TEST(AnalyzeApp, RunsThatDifferOnlyInTheSeedAreAnEnsemble) {
  Scratch scratch;
  const fs::path a = write_run(scratch.path() / "seed3", "hertz", 3);
  const fs::path b = write_run(scratch.path() / "seed4", "hertz", 4);
  const fs::path c = write_run(scratch.path() / "nonlocal", "nonlocal", 5);
  const fs::path out = scratch.path() / "out";
  const Outcome o = analyze(quote(b.string()) + " " + quote(c.string()) + " " + quote(a.string()) +
                                " --out " + quote(out.string()) + " --quiet --no-plots",
                            scratch.path());
  ASSERT_EQ(o.status, 0) << o.err;
  const Json report = read_json(out / "report.json");
  ASSERT_EQ(report["ensembles"].size(), 1u);
  const Json& e = report["ensembles"][0];
  EXPECT_EQ(e["seeds"], (Json{3, 4}));
  EXPECT_EQ(e["runs"], (Json{a.string(), b.string()}));
  // Six frames fit no law here; the statistics are the unit tests' (ensemble_test.cpp).
  EXPECT_TRUE(e["parameters"].is_object());
  EXPECT_EQ(e["label"], "Hertz, nu = 0.35");
}

TEST(AnalyzeApp, MissingFrameFileIsBadInputNamingTheFile) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  fs::remove(io::frame_path(run, 2));
  const Outcome o = analyze(quote(run.string()) + " --out " +
                                quote((scratch.path() / "out").string()) + " --quiet --no-plots",
                            scratch.path());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("frame-000002.h5"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(scratch.path() / "out" / "report.json"));
}

TEST(AnalyzeApp, GarbageFrameIsBadInputNamingTheFile) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  std::ofstream(io::frame_path(run, 4), std::ios::trunc) << "this is not an HDF5 file";
  const Outcome o = analyze(quote(run.string()) + " --out " +
                                quote((scratch.path() / "out").string()) + " --quiet --no-plots",
                            scratch.path());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("frame-000004.h5"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;  // one line
}

TEST(AnalyzeApp, TruncatedFrameIsBadInputNamingTheFile) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  const fs::path frame = io::frame_path(run, 5);
  fs::resize_file(frame, fs::file_size(frame) / 2);
  const Outcome o = analyze(quote(run.string()) + " --out " +
                                quote((scratch.path() / "out").string()) + " --quiet --no-plots",
                            scratch.path());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("frame-000005.h5"), std::string::npos) << o.err;
}

TEST(AnalyzeApp, RunJsonOfAnotherFormatIsBadInput) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  Json manifest = read_json(run / "run.json");
  manifest["format"] = "gcm-other";
  std::ofstream(run / "run.json", std::ios::trunc) << manifest.dump();
  const Outcome o = analyze(quote(run.string()) + " --out " +
                                quote((scratch.path() / "out").string()) + " --quiet --no-plots",
                            scratch.path());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("run.json"), std::string::npos) << o.err;
}

TEST(AnalyzeApp, WithoutGnuplotTheReportIsStillWritten) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  const fs::path out = scratch.path() / "out";
  const Outcome o = analyze("--quiet --out " + quote(out.string()) + " " + quote(run.string()),
                            scratch.path(), "PATH=/nonexistent");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.err.find("gnuplot is not on PATH"), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(out / "report.json"));
  EXPECT_TRUE(fs::exists(out / "plots" / "pressure.gp"));
  EXPECT_FALSE(fs::exists(out / "plots" / "pressure.png"));
}

TEST(AnalyzeApp, ReplacedFrameDoesNotMatchRunJson) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  fs::copy_file(io::frame_path(run, 2), io::frame_path(run, 1),
                fs::copy_options::overwrite_existing);
  const Outcome o = analyze(quote(run.string()) + " --out " +
                                quote((scratch.path() / "out").string()) + " --quiet --no-plots",
                            scratch.path());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("frame-000001.h5"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("checksum"), std::string::npos) << o.err;
}

TEST(AnalyzeApp, MissingRunJsonIsBadInputNamingTheDirectory) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  fs::remove(run / "run.json");
  const Outcome o = analyze(quote(run.string()) + " --out " +
                                quote((scratch.path() / "out").string()) + " --quiet --no-plots",
                            scratch.path());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find(run.string()), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("run.json"), std::string::npos) << o.err;
}

TEST(AnalyzeApp, CommandLineErrorsAndReferences) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  const fs::path nonlocal = write_run(scratch.path() / "nonlocal", "nonlocal");
  const std::string out =
      " --out " + quote((scratch.path() / "out").string()) + " --quiet --no-plots";
  EXPECT_EQ(analyze(quote(run.string()) + " --quiet", scratch.path()).status, 2);  // no --out
  const Outcome bad_eps = analyze(quote(run.string()) + out + " --eps-tol abc", scratch.path());
  EXPECT_EQ(bad_eps.status, 2);
  EXPECT_NE(bad_eps.err.find("--eps-tol"), std::string::npos) << bad_eps.err;
  EXPECT_EQ(analyze(quote(run.string()) + out + " --eps-tol 0.5", scratch.path()).status, 2);
  const Outcome not_hertz = analyze(
      quote(run.string()) + out + " --hertz-reference " + quote(nonlocal.string()), scratch.path());
  EXPECT_EQ(not_hertz.status, 2);
  EXPECT_NE(not_hertz.err.find("not hertz"), std::string::npos) << not_hertz.err;
  // A nonlocal run with its Hertz reference: both in the report, the reference used.
  const Outcome both = analyze(
      quote(nonlocal.string()) + out + " --hertz-reference " + quote(run.string()), scratch.path());
  ASSERT_EQ(both.status, 0) << both.err;
  const Json report = read_json(scratch.path() / "out" / "report.json");
  ASSERT_EQ(report["runs"].size(), 2u);
  EXPECT_EQ(report["runs"][1]["role"], "hertz_reference");
  const Json& punch = report["runs"][0]["fits"]["pressure_punch"];
  if (report["runs"][1]["fits"]["pressure_punch"]["status"] == "converged") {
    EXPECT_EQ(report["runs"][0]["hertz_reference"], run.string());
    if (punch["status"] == "converged") {
      EXPECT_TRUE(punch["parameters"]["K_H"]["held"].get<bool>());
    }
  }
  EXPECT_EQ(analyze("--version", scratch.path()).status, 0);
  EXPECT_EQ(analyze("--help", scratch.path()).status, 0);
}

// --chains-density picks the frame of the force-chain plot: the converged frame nearest
// it (0.70 did not converge: 0.65 is nearer than 0.80), the densest when the run stays
// below it, and the title says which.
TEST(AnalyzeApp, ChainsDensityChoosesTheForceChainFrame) {
  Scratch scratch;
  const fs::path run = write_run(scratch.path() / "run");
  auto title = [&](const std::string& option, const fs::path& out) {
    const Outcome o =
        analyze(quote(run.string()) + " --out " + quote(out.string()) + " --quiet" + option,
                scratch.path(), "PATH=/nonexistent");
    EXPECT_EQ(o.status, 0) << o.err;
    std::ifstream in(out / "plots" / "force_chains_run0.gp");
    std::string first;
    std::getline(in, first);
    return first;
  };
  const std::string seventy = title(" --chains-density 0.7", scratch.path() / "a");
  EXPECT_NE(seventy.find("at ρ = 0.6500, step 2 ("), std::string::npos) << seventy;
  const std::string beyond = title(" --chains-density 0.95", scratch.path() / "b");
  EXPECT_NE(beyond.find("at ρ = 0.9000, step 5, the densest frame (the run does not reach ρ = "
                        "0.95)"),
            std::string::npos)
      << beyond;
  const std::string standard = title("", scratch.path() / "c");
  EXPECT_NE(standard.find("at ρ = 0.8000, step 4 ("), std::string::npos) << standard;
  // The option is a plot's: not among report.json's parameters.
  const Json a = read_json(scratch.path() / "a" / "report.json");
  EXPECT_EQ(a["parameters"], read_json(scratch.path() / "c" / "report.json")["parameters"]);
  EXPECT_FALSE(a["parameters"].contains("chains_density"));
  const Outcome bad =
      analyze(quote(run.string()) + " --out " + quote((scratch.path() / "d").string()) +
                  " --quiet --no-plots --chains-density 3",
              scratch.path());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--chains-density: must be in (0, 2]"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace gcm
