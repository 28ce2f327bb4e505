// Realisations of one protocol (ensemble.hpp): which runs are grouped, and the spread of
// each parameter against numbers worked by hand.
#include "gcm/analysis/ensemble.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "gcm/analysis/report.hpp"

namespace gcm::analysis {
namespace {

using fitting::FitResult;
using fitting::FitStatus;
using fitting::ParameterEstimate;

// t_{0.975} for 2 and 3 degrees of freedom (tables; GSL computes them to 1e-6 or better).
constexpr double kT2 = 4.302653;
constexpr double kT3 = 3.182446;

FitResult fit(FitStatus status, std::vector<ParameterEstimate> parameters) {
  FitResult f;
  f.status = status;
  f.parameters = std::move(parameters);
  return f;
}

ParameterEstimate estimate(const char* name, double value, double half_width, bool held = false) {
  return ParameterEstimate{.name = name,
                           .value = value,
                           .ci95_low = value - half_width,
                           .ci95_high = value + half_width,
                           .fixed = held};
}

RunAnalysis run(const char* path, const std::string& protocol, std::uint64_t seed, double rho_c,
                double rho_c_half_width, double theta, FitStatus status = FitStatus::converged) {
  RunAnalysis r;
  r.info.path = path;
  r.info.law = "hertz";
  r.info.protocol = protocol;
  r.info.bed_seed = seed;
  r.laws.coordination =
      fit(status, {estimate("rho_c", rho_c, rho_c_half_width), estimate("theta", theta, 0.01)});
  return r;
}

TEST(Ensemble, GroupsRunsThatDifferOnlyInTheSeedSortedBySeed) {
  std::vector<RunAnalysis> runs;
  runs.push_back(run("seed3", "A", 3, 0.62, 0.003, 0.5));
  runs.push_back(run("other", "B", 1, 0.70, 0.001, 0.5));  // another protocol, alone
  runs.push_back(run("seed1", "A", 1, 0.60, 0.001, 0.5));
  runs.push_back(run("imported", "", 9, 0.60, 0.001, 0.5));      // no seeded protocol
  runs.push_back(run("seed1-again", "A", 1, 0.90, 0.001, 0.5));  // a seed already in A
  runs.push_back(run("seed2", "A", 2, 0.61, 0.002, 0.5));
  RunAnalysis reference = run("reference", "A", 4, 0.99, 0.001, 0.5);
  reference.info.role = RunRole::hertz_reference;
  runs.push_back(reference);

  const std::vector<Ensemble> ensembles = find_ensembles(runs);
  ASSERT_EQ(ensembles.size(), 1u);
  EXPECT_EQ(ensembles[0].runs, (std::vector<int>{2, 5, 0}));
  EXPECT_EQ(ensembles[0].seeds, (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST(Ensemble, SpreadAgainstNumbersWorkedByHand) {
  std::vector<RunAnalysis> runs;
  runs.push_back(run("a", "A", 1, 0.60, 0.001, 0.5));
  runs.push_back(run("b", "A", 2, 0.61, 0.002, 0.5));
  runs.push_back(run("c", "A", 3, 0.62, 0.003, 0.5));
  const std::vector<Ensemble> ensembles = find_ensembles(runs);
  ASSERT_EQ(ensembles.size(), 1u);
  ASSERT_EQ(ensembles[0].parameters.size(), 2u);
  const ParameterSpread& rho_c = ensembles[0].parameters[0];
  EXPECT_EQ(rho_c.fit, "coordination");
  EXPECT_EQ(rho_c.name, "rho_c");
  EXPECT_EQ(rho_c.realisations, 3);
  // 0.60, 0.61, 0.62: mean 0.61, s = 0.01; half-widths t s / sqrt(3) and t s sqrt(4/3).
  EXPECT_NEAR(rho_c.mean, 0.61, 1e-14);
  EXPECT_NEAR(rho_c.std_dev, 0.01, 1e-14);
  EXPECT_NEAR(rho_c.mean_half_width, kT2 * 0.01 / std::sqrt(3.0), 1e-8);
  EXPECT_NEAR(rho_c.prediction_half_width, kT2 * 0.01 * std::sqrt(4.0 / 3.0), 1e-8);
  EXPECT_NEAR(rho_c.fit_half_width, 0.002, 1e-14);  // the median of 0.001, 0.002, 0.003
  EXPECT_DOUBLE_EQ(rho_c.min, 0.60);
  EXPECT_DOUBLE_EQ(rho_c.max, 0.62);
  const ParameterSpread& theta = ensembles[0].parameters[1];
  EXPECT_EQ(theta.name, "theta");
  EXPECT_DOUBLE_EQ(theta.std_dev, 0.0);
}

TEST(Ensemble, AFailedFitIsNoRealisationAndAHeldValueHasNoInterval) {
  std::vector<RunAnalysis> runs;
  runs.push_back(run("a", "A", 1, 0.60, 0.001, 0.5));
  runs.push_back(run("b", "A", 2, 0.61, 0.002, 0.5));
  runs.push_back(run("c", "A", 3, 0.62, 0.003, 0.5));
  runs.push_back(run("d", "A", 4, 0.63, 0.004, 0.5));
  runs.push_back(run("failed", "A", 5, 0.99, 0.001, 0.5, FitStatus::no_convergence));
  runs[3].laws.coordination.parameters[0].fixed = true;  // d's rho_c held at its profile
  const std::vector<Ensemble> ensembles = find_ensembles(runs);
  const ParameterSpread& rho_c = ensembles.at(0).parameters.at(0);
  EXPECT_EQ(rho_c.realisations, 4);
  EXPECT_EQ(rho_c.held, 1);
  // 0.60 ... 0.63: mean 0.615, s = sqrt(0.0005 / 3) = 0.0129099.
  EXPECT_NEAR(rho_c.mean, 0.615, 1e-14);
  EXPECT_NEAR(rho_c.std_dev, std::sqrt(0.0005 / 3.0), 1e-14);
  EXPECT_NEAR(rho_c.mean_half_width, kT3 * std::sqrt(0.0005 / 3.0) / 2.0, 1e-8);
  EXPECT_NEAR(rho_c.fit_half_width, 0.002, 1e-14);  // a, b, c: the held d has none
}

TEST(Ensemble, OneRealisationHasNoSpreadAndTheReportSaysSo) {
  std::vector<RunAnalysis> runs;
  runs.push_back(run("a", "A", 1, 0.60, 0.001, 0.5));
  runs.push_back(run("b", "A", 2, 0.61, 0.002, 0.5, FitStatus::too_few_points));
  const std::vector<Ensemble> ensembles = find_ensembles(runs);
  const ParameterSpread& rho_c = ensembles.at(0).parameters.at(0);
  EXPECT_EQ(rho_c.realisations, 1);
  EXPECT_DOUBLE_EQ(rho_c.mean, 0.60);
  EXPECT_TRUE(std::isnan(rho_c.std_dev));

  Report report{.generator = "test", .runs = runs};
  const nlohmann::json j = nlohmann::json::parse(report_json(report));
  ASSERT_EQ(j["ensembles"].size(), 1u);
  const nlohmann::json& e = j["ensembles"][0];
  EXPECT_EQ(e["runs"], (nlohmann::json{"a", "b"}));
  EXPECT_EQ(e["seeds"], (nlohmann::json{1, 2}));
  EXPECT_EQ(e["parameters"]["coordination"]["rho_c"]["realisations"], 1);
  EXPECT_TRUE(e["parameters"]["coordination"]["rho_c"]["std_dev"].is_null());
  EXPECT_NE(tables_markdown(report).find("## Realisations"), std::string::npos);
}

TEST(Ensemble, TheTablesLeaveOutCopiesAndConstantsThatEveryRunHeld) {
  std::vector<RunAnalysis> runs;
  runs.push_back(run("a", "A", 1, 0.60, 0.001, 0.5));
  runs.push_back(run("b", "A", 2, 0.61, 0.002, 0.5));
  for (RunAnalysis& r : runs) {
    const double rho_c = r.laws.coordination.parameters[0].value;
    r.laws.pressure_punch = fit(FitStatus::converged, {estimate("rho_c", rho_c, 0.0, true),
                                                       estimate("sigma_c", 0.0, 0.0, true),
                                                       estimate("K_H", 1.7e9 + rho_c, 1e7)});
  }
  Report report{.generator = "test", .runs = runs};
  const std::string tables = tables_markdown(report);
  EXPECT_NE(tables.find("| coordination | rho_c |"), std::string::npos);
  EXPECT_NE(tables.find("| pressure_punch | K_H |"), std::string::npos);
  EXPECT_EQ(tables.find("| pressure_punch | rho_c |"), std::string::npos);
  EXPECT_EQ(tables.find("| pressure_punch | sigma_c |"), std::string::npos);
  // report.json keeps them.
  const nlohmann::json j = nlohmann::json::parse(report_json(report));
  EXPECT_EQ(j["ensembles"][0]["parameters"]["pressure_punch"]["rho_c"]["held"], 2);
}

TEST(Ensemble, ARunAloneIsNoEnsembleAndTheTablesHaveNoSection) {
  std::vector<RunAnalysis> runs;
  runs.push_back(run("a", "A", 1, 0.60, 0.001, 0.5));
  runs.push_back(run("b", "B", 2, 0.61, 0.002, 0.5));
  EXPECT_TRUE(find_ensembles(runs).empty());
  Report report{.generator = "test", .runs = runs};
  EXPECT_FALSE(nlohmann::json::parse(report_json(report)).contains("ensembles"));
  EXPECT_EQ(tables_markdown(report).find("## Realisations"), std::string::npos);
}

}  // namespace
}  // namespace gcm::analysis
