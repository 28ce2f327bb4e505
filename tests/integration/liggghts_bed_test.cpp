// Beds written by LIGGGHTS 3.8 (tests/io/fixtures/liggghts: in.bed settles 300 spheres of
// two types in a cylinder of diameter 2.5 mm; dumps and a data file) imported by the real
// gcm-simulate and compacted a few load steps: each file variant a LIGGGHTS user writes
// must give a run that completes, with every load step converged and the punch carrying
// load at the end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "gcm/core/frame.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_manifest.hpp"

namespace {

namespace fs = std::filesystem;

struct LiggghtsBed {
  const char* name;       ///< test name
  const char* file;       ///< in tests/io/fixtures/liggghts
  const char* bed_extra;  ///< more keys of the config's "bed" object
  int materials;          ///< particles.materials entries (types 1 and 2, or none)
};

void PrintTo(const LiggghtsBed& bed, std::ostream* out) {
  *out << bed.name;
}

class LiggghtsRun : public ::testing::TestWithParam<LiggghtsBed> {};

TEST_P(LiggghtsRun, ImportsAndCompacts) {
  const LiggghtsBed& bed = GetParam();
  const fs::path dir = fs::path(GCM_BINARY_DIR) / "integration" / "liggghts" / bed.name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path dump = fs::path(GCM_SOURCE_DIR) / "tests/io/fixtures/liggghts" / bed.file;
  std::string materials = R"({"young_modulus": 7.0e9, "poisson_ratio": 0.35})";
  if (bed.materials == 2) materials += R"(, {"young_modulus": 3.0e9, "poisson_ratio": 0.45})";
  std::ofstream(dir / "config.json") << R"({"particles": {"materials": [)" << materials << R"(]},
  "die": {"diameter": 0.0025},
  "bed": {"method": "file", "path": ")"
                                     << dump.string() << '"' << bed.bed_extra << R"(},
  "compaction": {"steps": 4, "final_relative_density": 0.66},
  "solver": {"threads": 1}, "output": {"every": 1, "vtk": false}})";
  const std::string command = std::string(GCM_SIMULATE) + " --quiet --config " +
                              (dir / "config.json").string() + " --out " + (dir / "run").string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  const gcm::io::RunManifest run = gcm::io::read_run(dir / "run");
  ASSERT_EQ(run.status, gcm::io::RunStatus::complete);
  ASSERT_EQ(run.frames.size(), 5u);
  for (const auto& record : run.frames) {
    const gcm::Frame frame = gcm::io::read_frame(dir / "run" / record.file);
    // Frame 0 is the bed as LIGGGHTS left it: its DEM overlaps are no gcm equilibrium.
    if (record.step > 0) {
      EXPECT_TRUE(frame.converged) << record.step;
    }
    ASSERT_EQ(frame.packing.size(), 300) << record.step;
  }
  EXPECT_GT(run.frames.back().upper_punch_force, 0.0) << "the last step must load the bed";
  const gcm::Frame first = gcm::io::read_frame(dir / "run" / run.frames.front().file);
  const int typed =
      static_cast<int>(std::count(first.packing.material.begin(), first.packing.material.end(), 1));
  if (bed.materials == 2) {
    EXPECT_GT(typed, 0) << "atom type 2 is material 1";
  } else {
    EXPECT_EQ(typed, 0);
  }
}

const LiggghtsBed kBeds[] = {
    {"PlainWithoutType", "plain.dump", "", 1},
    {"TypeAndExtraColumns", "extra_columns.dump", "", 2},
    {"Scaled", "scaled.dump", "", 2},
    {"Unwrapped", "unwrapped.dump", "", 2},
    {"LastSnapshotChosen", "multi.dump", R"(, "dump_step": 100000)", 1},
    {"DataFile", "bed.data", "", 2},
};

INSTANTIATE_TEST_SUITE_P(LiggghtsBeds, LiggghtsRun, ::testing::ValuesIn(kBeds),
                         [](const auto& test) { return std::string(test.param.name); });

}  // namespace
