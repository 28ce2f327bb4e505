// Determinism of gcm-simulate: the same config, seed and thread count give bit-identical
// frames (every dataset and attribute) and frame records; 1 and 2 threads too (the
// solver's reductions are summed in fixed chunks, solver/src/reduction.hpp).
//
// Frame FILES are byte-identical as well, so their SHA-256 checksums in run.json agree
// between runs: the writer turns off HDF5's object modification times (io/src/frame_io.cpp),
// which would otherwise differ between runs made in different seconds.
#include <gtest/gtest.h>

#include <string>

#include "gcm/io/run_manifest.hpp"
#include "run_fixtures.hpp"
#include "simulate_process.hpp"

namespace gcm::apps::testing {
namespace {

fs::path run(const fs::path& dir, const std::string& name, const std::string& config,
             const std::vector<std::string>& extra = {}) {
  write_bytes(dir / (name + ".json"), config);
  const fs::path out = dir / name;
  std::vector<std::string> args{"--config", (dir / (name + ".json")).string(), "--out",
                                out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Outcome outcome = run_simulate(args, dir / "logs", 120s);
  EXPECT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
  return out;
}

TEST(Determinism, RepeatedRunsAreBitIdentical) {
  const ScratchDir scratch;
  const std::string config = ballistic_config(150, 10, 11);
  const fs::path a = run(scratch.path(), "a", config);
  const fs::path b = run(scratch.path(), "b", config);
  EXPECT_EQ(run_difference(a, b), "");
  EXPECT_EQ(io::read_run(a).frames.size(), 11u);
}

TEST(Determinism, OneAndTwoThreadsAreBitIdentical) {
  // 5000 spheres: above the parallel grain (4096 particles, solver/src/reduction.hpp), so
  // the particle loops and chunked sums really run on two threads (the solver's
  // Determinism tests reach every branch on a small bed with a finer grain).
  const ScratchDir scratch;
  const std::string config = ballistic_config(5000, 2, 3);
  const fs::path one = run(scratch.path(), "one", config, {"--threads", "1"});
  const fs::path two = run(scratch.path(), "two", config, {"--threads", "2"});
  EXPECT_EQ(run_difference(one, two), "");
  EXPECT_EQ(io::read_run(one).provenance.threads, 1);
  EXPECT_EQ(io::read_run(two).provenance.threads, 2);
}

TEST(Determinism, OtherSeedGivesOtherBed) {
  // The comparison is not vacuous: a different seed changes the frames.
  const ScratchDir scratch;
  const fs::path a = run(scratch.path(), "a", ballistic_config(150, 1, 1));
  const fs::path b = run(scratch.path(), "b", ballistic_config(150, 1, 2));
  EXPECT_NE(run_difference(a, b), "");
}

TEST(Determinism, FrameFilesAreByteIdentical) {
  const ScratchDir scratch;
  const std::string config = ballistic_config(150, 3, 5);
  const fs::path a = run(scratch.path(), "a", config);
  std::this_thread::sleep_for(1100ms);  // a later second: stored times would differ
  const fs::path b = run(scratch.path(), "b", config);
  const io::RunManifest manifest_a = io::read_run(a);
  const io::RunManifest manifest_b = io::read_run(b);
  ASSERT_EQ(manifest_a.frames.size(), 4u);
  ASSERT_EQ(manifest_b.frames.size(), 4u);
  for (std::size_t k = 0; k < manifest_a.frames.size(); ++k) {
    const io::FrameRecord& record = manifest_a.frames[k];
    EXPECT_TRUE(read_bytes(a / record.file) == read_bytes(b / record.file)) << record.file;
    EXPECT_EQ(record.checksum, manifest_b.frames[k].checksum) << record.file;
  }
}

}  // namespace
}  // namespace gcm::apps::testing
