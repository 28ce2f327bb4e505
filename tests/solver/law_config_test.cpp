// Each law reads its own keys of the config's law section (docs/design.md §3.1); the
// messages name the file and the JSON path as the config reader's do.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gcm/core/error.hpp"
#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/nonlocal_law.hpp"

namespace gcm::solver {
namespace {

LawConfig section(std::string type, std::vector<LawSetting> settings = {}) {
  return {.type = std::move(type), .settings = std::move(settings), .where = "config.json: law"};
}

std::string error_of(const LawConfig& law) {
  try {
    make_contact_law(law);
  } catch (const InputError& error) {
    return error.what();
  }
  return {};
}

TEST(LawConfig, BadKeysNameTheirJsonPath) {
  EXPECT_EQ(error_of(section("nonlocal", {{"anderson_depth", 2.0}})),
            "config.json: law.anderson_depth: must be an integer, got 2.0");
  EXPECT_EQ(error_of(section("nonlocal", {{"tolerance", 0.1}})),
            "config.json: law.tolerance: must be in (0, 1e-3], got 0.1");
  EXPECT_EQ(error_of(section("nonlocal", {{"near_gap", true}})),
            "config.json: law.near_gap: must be a number, got true");
  EXPECT_EQ(error_of(section("nonlocal", {{"max_iterations", std::int64_t{5000000000}}})),
            "config.json: law.max_iterations: must be an integer in [-2147483648, 2147483647], "
            "got 5000000000");
  EXPECT_EQ(error_of(section("Hertz")),
            "config.json: law.type: unknown law 'Hertz' (registered: hertz, nonlocal)");
  // A key another law takes is refused, not silently ignored.
  EXPECT_EQ(error_of(section("hertz", {{"tolerance", 1e-12}})),
            "config.json: law.tolerance: unknown key for law 'hertz' (allowed: type)");
}

TEST(LawConfig, ResolvedFillsEveryDefaultAndMakesTheSameLaw) {
  const LawConfig law = resolved(section("nonlocal", {{"relaxation", std::int64_t{1}}}));
  ASSERT_EQ(law.settings.size(), 7u);
  EXPECT_EQ(law.settings.front().key, "anderson_depth");  // sorted by key
  EXPECT_EQ(*law.find("relaxation"), LawValue(1.0));
  EXPECT_EQ(*law.find("max_iterations"), LawValue(std::int64_t{500}));
  const auto made = make_contact_law(law);
  const auto& nonlocal = dynamic_cast<const NonlocalLaw&>(*made);
  EXPECT_EQ(nonlocal.options().tolerance, NonlocalOptions{}.tolerance);
  EXPECT_EQ(resolved(law).settings, law.settings);  // resolving is idempotent
  EXPECT_TRUE(resolved(section("hertz")).settings.empty());
}

TEST(LawConfig, TraitsComeFromTheLaw) {
  EXPECT_TRUE(make_contact_law("hertz")->traits().is_hertz());
  EXPECT_TRUE(make_contact_law("nonlocal")->traits().wants_hertz_reference());
}

}  // namespace
}  // namespace gcm::solver
