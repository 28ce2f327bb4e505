// A contact law from outside the library (tests/apps/linear_spring_law.*, registered by
// simulate_with_test_law_main.cpp) through gcm-simulate and gcm-analyze: the solver uses
// its force, run.json records its resolved keys and traits, a --resume notices a changed
// key, and the analysis fits it by its traits (local: one power law, no Hertz reference).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_manifest.hpp"
#include "run_fixtures.hpp"
#include "simulate_process.hpp"

namespace gcm::apps::testing {
namespace {

constexpr double kStiffness = 2e5;  // N/m

// 150 spheres compacted past jamming, so that the last frames carry load.
std::string spring_config(double stiffness) {
  std::string config = ballistic_config(150, 8, 7, 1, 0.7);
  const std::string hertz = R"("law": {"type": "hertz"})";
  config.replace(config.find(hertz), hertz.size(),
                 fmt::format(R"("law": {{"type": "linear_spring", "stiffness": {}}})", stiffness));
  return config;
}

int analyze(const fs::path& run, const fs::path& out, const fs::path& err) {
  const std::string command =
      fmt::format("'{}' '{}' --out '{}' --no-plots --quiet 2> '{}'", GCM_ANALYZE_EXE, run.string(),
                  out.string(), err.string());
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(TestLaw, RunsThroughSimulateAndAnalyzeByItsOwnForceAndTraits) {
  const ScratchDir dir;
  write_bytes(dir / "config.json", spring_config(kStiffness));
  const fs::path run = dir / "run";
  const Outcome simulated =
      run_simulate({"--config", (dir / "config.json").string(), "--out", run.string(), "--quiet"},
                   dir / "logs", 300s);
  ASSERT_TRUE(simulated.exited && simulated.exit_code == 0) << simulated.describe();

  // run.json: the law's resolved keys and its traits.
  const io::RunManifest manifest = io::read_run(run);
  EXPECT_EQ(manifest.config.law.type, "linear_spring");
  ASSERT_NE(manifest.config.law.find("stiffness"), nullptr);
  EXPECT_EQ(*manifest.config.law.find("stiffness"), LawValue(kStiffness));
  EXPECT_FALSE(manifest.law_traits.nonlocal_term);
  EXPECT_FALSE(manifest.law_traits.hertz_normal_force);

  // Every contact of the last frame carries P = k (g + gNL), gNL = 0, and the upper punch
  // the sum of its contacts' P (Hertz's n_H delta^1.5 would be far from it).
  const io::FrameRecord& last = manifest.frames.back();
  const Frame frame = io::read_frame(run / last.file);
  EXPECT_EQ(frame.law, "linear_spring");
  ASSERT_GT(frame.contacts.i.size(), 100u);
  double upper = 0.0;
  for (std::size_t k = 0; k < frame.contacts.i.size(); ++k) {
    EXPECT_EQ(frame.contacts.nonlocal[k], 0.0);
    const double delta = frame.contacts.overlap[k];
    EXPECT_DOUBLE_EQ(frame.contacts.force[k], kStiffness * delta) << "contact " << k;
    if (frame.contacts.j[k] == kUpperPunch) upper += kStiffness * delta;
  }
  EXPECT_GT(upper, 0.0);
  EXPECT_NEAR(last.upper_punch_force, upper, 1e-9 * upper);

  // A changed key of the law is a changed config for --resume.
  write_bytes(dir / "changed.json", spring_config(2.0 * kStiffness));
  const Outcome resumed = run_simulate(
      {"--config", (dir / "changed.json").string(), "--out", run.string(), "--resume", "--quiet"},
      dir / "logs", 60s);
  EXPECT_TRUE(resumed.exited && resumed.exit_code == 2) << resumed.describe();
  EXPECT_NE(resumed.err.find("law.stiffness (run 200000.0, config 400000.0)"), std::string::npos)
      << resumed.err;
  // A bad key names its JSON path, from the law's own reader.
  std::string bad = spring_config(kStiffness);
  bad.replace(bad.find("\"stiffness\""), 11, "\"stifness\"");
  write_bytes(dir / "bad.json", bad);
  const Outcome refused = run_simulate(
      {"--config", (dir / "bad.json").string(), "--out", (dir / "bad").string(), "--quiet"},
      dir / "logs", 60s);
  EXPECT_TRUE(refused.exited && refused.exit_code == 2) << refused.describe();
  EXPECT_NE(refused.err.find("bad.json: law.stifness: unknown key for law 'linear_spring' "
                             "(allowed: type, stiffness)"),
            std::string::npos)
      << refused.err;

  // The plain gcm-analyze fits it by the traits run.json recorded: a local law that is not
  // Hertz's gets the one-term pressure law and neither wants nor is a Hertz reference.
  const fs::path report_dir = dir / "report";
  ASSERT_EQ(analyze(run, report_dir, dir / "analyze-stderr.txt"), 0)
      << read_bytes(dir / "analyze-stderr.txt");
  EXPECT_EQ(read_bytes(dir / "analyze-stderr.txt").find("hertz-reference"), std::string::npos);
  const auto report = nlohmann::json::parse(read_bytes(report_dir / "report.json"));
  const auto& analysed = report.at("runs").at(0);
  EXPECT_EQ(analysed.at("law"), "linear_spring");
  for (const char* fit : {"pressure_punch", "pressure_wall"}) {
    EXPECT_EQ(analysed.at("fits").at(fit).at("model"), "sigma = K_H (rho - rho_c)^beta_H") << fit;
  }
  const std::string tables = read_bytes(report_dir / "tables.md");
  EXPECT_NE(tables.find("linear_spring"), std::string::npos);
  EXPECT_EQ(tables.find("Hertz, nu"), std::string::npos);
  // --hertz-reference refuses it: it is not a Hertz run.
  EXPECT_EQ(analyze(run, dir / "report2", dir / "ref-stderr.txt"), 0);
  const std::string command = fmt::format(
      "'{}' '{}' --hertz-reference '{}' --out '{}' --no-plots --quiet 2> '{}'", GCM_ANALYZE_EXE,
      run.string(), run.string(), (dir / "report3").string(), (dir / "ref-stderr.txt").string());
  const int raw = std::system(command.c_str());
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 2);
  EXPECT_NE(read_bytes(dir / "ref-stderr.txt").find("not hertz"), std::string::npos);
}

}  // namespace
}  // namespace gcm::apps::testing
