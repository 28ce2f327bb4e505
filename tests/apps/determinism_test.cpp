// Determinism of gcm-simulate: the same config, seed and thread count give bit-identical
// frames (every dataset and attribute) and frame records; 1 and 2 threads too (the
// solver's reductions are summed in fixed chunks, solver/src/reduction.hpp).
//
// Frame FILES are not byte-identical across runs: HDF5 stores a modification time in
// each object header (H5Pset_obj_track_times defaults to on), so the SHA-256 checksums in
// run.json differ between otherwise identical runs. FrameFilesDifferOnlyInTimestamps pins
// that down: every differing byte lies in a 4-byte word that reads as a recent Unix time
// in both files, so nothing else (uninitialised padding, say) varies.
#include <gtest/gtest.h>

#include <ctime>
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

/// "" when two files of equal size differ only in 4-byte little-endian words that read
/// as a Unix time from the last two days in both (HDF5 object modification times).
std::string non_timestamp_difference(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return fmt::format("sizes {} and {}", a.size(), b.size());
  const auto now = static_cast<std::int64_t>(std::time(nullptr));
  const auto is_recent_time = [&](const std::string& bytes, std::size_t at) {
    if (at + 4 > bytes.size()) return false;
    std::int64_t value = 0;
    for (int k = 3; k >= 0; --k) {
      value = value * 256 + static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(k)]);
    }
    return value > now - 2 * 86400 && value <= now + 60;
  };
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] == b[k]) continue;
    bool explained = false;
    for (std::size_t start = k >= 3 ? k - 3 : 0; start <= k && !explained; ++start) {
      explained = is_recent_time(a, start) && is_recent_time(b, start);
    }
    if (!explained) return fmt::format("byte {} is not part of a timestamp", k);
  }
  return {};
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
  // 5000 spheres: above kParallelMin (4096), so the parallel loops and chunked sums
  // really run on two threads.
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

TEST(Determinism, FrameFilesDifferOnlyInTimestamps) {
  const ScratchDir scratch;
  const std::string config = ballistic_config(150, 3, 5);
  const fs::path a = run(scratch.path(), "a", config);
  std::this_thread::sleep_for(1100ms);  // a later second, so that timestamps differ
  const fs::path b = run(scratch.path(), "b", config);
  const io::RunManifest manifest = io::read_run(a);
  int identical = 0;
  for (const io::FrameRecord& record : manifest.frames) {
    const std::string bytes_a = read_bytes(a / record.file);
    const std::string bytes_b = read_bytes(b / record.file);
    identical += bytes_a == bytes_b ? 1 : 0;
    EXPECT_EQ(non_timestamp_difference(bytes_a, bytes_b), "") << record.file;
  }
  std::cout << identical << " of " << manifest.frames.size()
            << " frame files byte-identical across runs\n";
  RecordProperty("byte_identical_frames", identical);
}

}  // namespace
}  // namespace gcm::apps::testing
