#include "gcm/core/options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gcm/core/config.hpp"
#include "gcm/core/error.hpp"

namespace gcm {
namespace {

TEST(Options, DefaultsAreValid) {
  EXPECT_EQ(EquilibriumOptions{}.validate(), "");
  EXPECT_EQ(CompactionOptions{}.validate(), "");
}

TEST(Options, ValidateNamesTheField) {
  EquilibriumOptions equilibrium;
  equilibrium.force_tolerance = 0.0;
  EXPECT_NE(equilibrium.validate().find("force_tolerance"), std::string::npos);
  CompactionOptions compaction;
  compaction.schedule = Schedule::list;
  compaction.densities = {0.6, 0.59};
  EXPECT_NE(compaction.validate().find("increase"), std::string::npos);
}

TEST(Options, SkipIsAnIncreasingPairOfDensities) {
  CompactionOptions compaction;
  EXPECT_EQ(compaction.validate(), "");
  compaction.skip = {0.62, 0.64};
  EXPECT_EQ(compaction.validate(), "");
  for (const std::vector<double>& bad : std::vector<std::vector<double>>{{0.62},
                                                                         {0.62, 0.63, 0.64},
                                                                         {0.64, 0.62},
                                                                         {0.62, 0.62},
                                                                         {0.0, 0.6},
                                                                         {0.6, 2.5},
                                                                         {std::nan(""), 0.64},
                                                                         {0.62, std::nan("")}}) {
    compaction.skip = bad;
    EXPECT_NE(compaction.validate().find("skip"), std::string::npos) << bad.size();
  }
}

TEST(Options, EnumsRejectUnknownNames) {
  EXPECT_THROW(schedule_from_string("uniform"), InputError);
  EXPECT_THROW(bed_method_from_string(""), InputError);
}

}  // namespace
}  // namespace gcm
