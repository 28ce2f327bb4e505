// The punch schedule: uniform displacement, and the window of densities skipped to
// cross the jamming point in one step (CompactionOptions::skip).
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "gcm/core/error.hpp"
#include "gcm/solver/compaction.hpp"

namespace gcm::solver {
namespace {

using test::kRadius;

double density_at(const Packing& bed, Die die, double z_upper) {
  die.z_upper = z_upper;
  return relative_density(bed, die);
}

class PunchSchedule : public ::testing::Test {
 protected:
  const double die_radius = 4.2 * kRadius;
  const Packing bed = test::loose_lattice(6, die_radius, 2.15, 0.06, 0.35, 7);
  const Die die = test::die_around(bed, die_radius);
};

// 10 uniform punch steps to rho = 0.75: the skip removes exactly the steps strictly
// inside the window and keeps every other height bit for bit, so the step after the
// window starts from the last frame below it.
TEST_F(PunchSchedule, SkipDropsTheStepsInsideTheWindowOnly) {
  CompactionOptions compaction;
  compaction.steps = 10;
  compaction.final_relative_density = 0.75;
  const std::vector<double> uniform = punch_schedule(bed, die, compaction);
  ASSERT_EQ(uniform.size(), 11u);
  const double low = density_at(bed, die, uniform[4]);   // kept: the window is open
  const double high = density_at(bed, die, uniform[8]);  // kept
  compaction.skip = {low, high};
  const std::vector<double> skipped = punch_schedule(bed, die, compaction);
  const std::vector<double> expected{uniform[0], uniform[1], uniform[2], uniform[3],
                                     uniform[4], uniform[8], uniform[9], uniform[10]};
  EXPECT_EQ(skipped, expected);
  EXPECT_NEAR(density_at(bed, die, skipped.back()), 0.75, 1e-12);
}

TEST_F(PunchSchedule, SkipOutsideTheScheduleChangesNothing) {
  CompactionOptions compaction;
  compaction.steps = 6;
  compaction.final_relative_density = 0.7;
  const std::vector<double> uniform = punch_schedule(bed, die, compaction);
  compaction.skip = {0.8, 0.9};
  EXPECT_EQ(punch_schedule(bed, die, compaction), uniform);
}

TEST_F(PunchSchedule, SkipHoldingTheFinalDensityIsAnInputError) {
  CompactionOptions compaction;
  compaction.steps = 6;
  compaction.final_relative_density = 0.7;
  compaction.skip = {0.65, 0.72};
  try {
    punch_schedule(bed, die, compaction);
    FAIL() << "a skip window around the final density must be refused";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("final density"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace gcm::solver
