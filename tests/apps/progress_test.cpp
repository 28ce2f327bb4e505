// In-step progress of the real gcm-simulate: while a step is being solved (a step at
// jamming can take an hour on a large bed), --heartbeat S prints a line every S seconds
// when stderr is not a terminal. The lines follow the solver (counts that only grow,
// bounded by the step's final line) and change nothing in the results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>

#include "gcm/core/options.hpp"
#include "run_fixtures.hpp"
#include "simulate_process.hpp"

namespace gcm::apps::testing {
namespace {

struct Counts {
  int newton = 0;
  int fire = 0;
};

// 300 spheres, 4 steps to rho 0.7: the last two jam, with Newton steps and FIRE windows
// of more than kProgressEvery (1000) iterations, so the solver reports within them.
std::string jamming_config() {
  return ballistic_config(300, 4, 7, 1, 0.7);
}

TEST(Progress, HeartbeatLinesFollowTheStepAndChangeNothing) {
  const ScratchDir scratch;
  const fs::path dir = scratch.path();
  write_bytes(dir / "config.json", jamming_config());
  const Outcome beating = run_simulate({"--config", (dir / "config.json").string(), "--out",
                                        (dir / "beating").string(), "--heartbeat", "0"},
                                       dir / "logs");
  ASSERT_TRUE(beating.exited && beating.exit_code == 0) << beating.describe();
  const Outcome quiet = run_simulate(
      {"--config", (dir / "config.json").string(), "--out", (dir / "quiet").string(), "--quiet"},
      dir / "logs");
  ASSERT_TRUE(quiet.exited && quiet.exit_code == 0) << quiet.describe();
  EXPECT_EQ(run_difference(dir / "beating", dir / "quiet"), "");

  // std::sscanf, not std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized under ASan.
  std::map<int, Counts> last_working;
  std::map<int, int> reports;
  std::istringstream lines(beating.err);
  std::string line;
  int completed = 0;
  int unmet = 0;  // reports of a step whose criterion was not yet met
  while (std::getline(lines, line)) {
    int step = 0, steps = 0;
    double density = 0.0;
    Counts now;
    if (std::sscanf(line.c_str(), "step %d/%d in progress: rho %lf newton %d fire %d", &step,
                    &steps, &density, &now.newton, &now.fire) == 5) {
      EXPECT_EQ(step, completed + 1) << "a report of a step not in progress: " << line;
      // The forces in newtons beside the relative residual (the floor criterion of an
      // unloaded bed is absolute): finite, the target positive.
      double max_force = -1.0, target = -1.0, mean_force = -1.0;
      const std::size_t forces = line.find(" max force ");
      ASSERT_NE(forces, std::string::npos) << line;
      ASSERT_EQ(std::sscanf(line.c_str() + forces, " max force %lf N target %lf N mean force %lf N",
                            &max_force, &target, &mean_force),
                3)
          << line;
      EXPECT_TRUE(std::isfinite(max_force) && max_force >= 0.0) << line;
      EXPECT_TRUE(std::isfinite(target) && target > 0.0) << line;
      // The target is max(force_tolerance x mean force, floor): never below the relative
      // part (0.5 % for the three printed digits of each).
      EXPECT_TRUE(std::isfinite(mean_force) && mean_force >= 0.0) << line;
      // (The config leaves solver.force_tolerance at its default.)
      EXPECT_GE(target, 0.995 * EquilibriumOptions{}.force_tolerance * mean_force) << line;
      if (max_force > target) ++unmet;
      Counts& before = last_working[step];
      EXPECT_GE(now.newton, before.newton) << line;
      EXPECT_GE(now.fire, before.fire) << line;
      before = now;
      ++reports[step];
    } else if (std::sscanf(line.c_str(), "step %d/%d rho %lf newton %d fire %d", &step, &steps,
                           &density, &now.newton, &now.fire) == 5) {
      EXPECT_EQ(step, completed + 1) << line;
      completed = step;
      EXPECT_LE(last_working[step].newton, now.newton) << line;
      EXPECT_LE(last_working[step].fire, now.fire) << line;
    }
  }
  EXPECT_EQ(completed, 4) << beating.err;
  EXPECT_GE(reports[3], 5) << "the jamming step must be reported while it runs\n" << beating.err;
  EXPECT_GE(reports[4], 3) << beating.err;
  EXPECT_GT(unmet, 0) << beating.err;

  // The default heartbeat (60 s) is longer than this run: no in-progress line.
  const Outcome plain =
      run_simulate({"--config", (dir / "config.json").string(), "--out", (dir / "plain").string()},
                   dir / "logs");
  ASSERT_TRUE(plain.exited && plain.exit_code == 0) << plain.describe();
  EXPECT_EQ(plain.err.find("in progress"), std::string::npos) << plain.err;
}

}  // namespace
}  // namespace gcm::apps::testing
