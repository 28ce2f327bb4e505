// Faults against the real gcm-simulate, each bounded in time (well under a minute):
//   - SIGKILL at random moments (and while a frame is being written), resuming each time
//     with --resume: the finished run holds the same frames, bit for bit, as an
//     uninterrupted run, and after every kill the run directory is consistent (run.json
//     parses, every frame it lists has its checksum);
//   - two runs into one directory at once: the second is refused (lock);
//   - a frame that cannot be written mid-run: one-line error, exit status 1, run.json
//     "failed" with the message, the earlier frames intact; --resume then completes;
//   - a read-only output directory and a full disk (tmpfs mounts; skipped when mounting is
//     not permitted): one-line error, exit status 1, complete frames intact, and after
//     the disk is freed --resume completes the run;
//   - NaN or Inf injected into a real packing file: refused at import, naming the line.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gcm/core/error.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/packing_io.hpp"
#include "gcm/io/run_manifest.hpp"
#include "run_fixtures.hpp"
#include "simulate_process.hpp"

namespace gcm::apps::testing {
namespace {

/// Seed of the random kill delays: GCM_FAULT_SEED when set (to replay a failure),
/// otherwise fixed, so that CI runs are reproducible.
std::uint64_t fault_seed() {
  if (const char* text = std::getenv("GCM_FAULT_SEED")) return std::strtoull(text, nullptr, 10);
  return 20240501;
}

/// Writes `config` to dir/name and returns its path.
fs::path write_config(const fs::path& dir, const std::string& name, const std::string& config) {
  write_bytes(dir / name, config);
  return dir / name;
}

/// An uninterrupted run of `config` into dir/reference.
fs::path reference_run(const fs::path& dir, const fs::path& config, Outcome* outcome = nullptr) {
  const fs::path out = dir / "reference";
  const Outcome made =
      run_simulate({"--config", config.string(), "--out", out.string(), "--quiet"}, dir / "logs");
  EXPECT_TRUE(made.exited && made.exit_code == 0) << made.describe();
  if (outcome != nullptr) *outcome = made;
  return out;
}

/// The invariant a kill must never break: when run.json exists it parses and every frame
/// it lists is complete (its checksum matches). Temporary files may remain. "" when it
/// holds.
std::string crash_consistency_problem(const fs::path& dir) {
  if (!fs::exists(dir / "run.json")) return {};
  try {
    const io::RunManifest manifest = io::read_run(dir);
    for (const io::FrameRecord& record : manifest.frames) {
      if (io::file_checksum(dir / record.file) != record.checksum) {
        return record.file + ": listed in run.json but its checksum does not match";
      }
    }
  } catch (const std::exception& error) {
    return std::string("run.json: ") + error.what();
  }
  return {};
}

bool has_temporary(const fs::path& dir) {
  std::error_code error;
  if (fs::exists(dir / "run.json.tmp", error)) return true;
  if (!fs::is_directory(dir / "frames", error)) return false;
  for (const auto& entry : fs::directory_iterator(dir / "frames", error)) {
    if (entry.path().extension() == ".tmp") return true;
  }
  return false;
}

std::vector<std::string> resume_args(const fs::path& config, const fs::path& out, int attempt) {
  // Alternating the thread count also checks that resuming with other --threads is fine.
  return {"--config",  config.string(),        "--out", out.string(), "--resume",
          "--threads", attempt % 2 ? "2" : "1"};
}

TEST(KillResume, RandomKillsEndBitIdenticalToUninterruptedRun) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(200, 12));
  Outcome reference_outcome;
  const fs::path reference = reference_run(scratch.path(), config, &reference_outcome);
  ASSERT_TRUE(run_integrity_problem(reference).empty());
  // Each kill lands at a random moment of what is left of the run (estimated from the
  // start-up time, the uninterrupted run's duration and the frames already recorded), so
  // that most attempts are kills and, over the rounds, kills hit start-up, steps and
  // frame writes throughout the run.
  const double span = std::max(reference_outcome.seconds, 0.05);
  const auto total_frames = static_cast<double>(io::read_run(reference).frames.size());
  const auto frames_done = [&](const fs::path& out) -> double {
    if (!fs::exists(out / "run.json") || !crash_consistency_problem(out).empty()) return 0.0;
    return static_cast<double>(io::read_run(out).frames.size());
  };
  // What every attempt costs before it can make progress: start-up, checking the frames
  // on resume. Measured as a --resume of a copy of the complete run.
  fs::copy(reference, scratch / "complete", fs::copy_options::recursive);
  const Outcome again =
      run_simulate(resume_args(config, scratch / "complete", 0), scratch / "logs");
  ASSERT_TRUE(again.exited && again.exit_code == 0) << again.describe();
  const double start_up = again.seconds;
  std::mt19937_64 random(fault_seed());
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  constexpr int kMinKills = 22;
  // Only against a hang: a round takes about two uninterrupted runs.
  const auto deadline = std::chrono::steady_clock::now() + 240s;
  int kills = 0;
  int kills_during_writes = 0;
  int rounds = 0;
  while (kills < kMinKills) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline)
        << "only " << kills << " kills in the time budget";
    const fs::path out = scratch / ("killed-" + std::to_string(rounds++));
    // Up to 10 % beyond the estimate, so that some runs are left to finish; more after a
    // kill that cost a frame nothing (single steps can take several times the average).
    double stretch = 1.1;
    for (int attempt = 0;; ++attempt) {
      ASSERT_LT(attempt, 400) << "the run makes no progress between kills";
      const double before = frames_done(out);
      const double remaining = span * (1.0 - before / total_frames);
      const double delay = uniform(random) * stretch * (start_up + remaining);
      const bool stale_temporary = has_temporary(out);
      Process process(resume_args(config, out, attempt), scratch / "logs");
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      if (process.kill_now()) {
        ++kills;
        if (!stale_temporary && has_temporary(out)) ++kills_during_writes;
        const std::string problem = crash_consistency_problem(out);
        ASSERT_TRUE(problem.empty()) << "after kill " << kills << ": " << problem;
        stretch = frames_done(out) > before ? 1.1 : stretch * 1.3;
        continue;
      }
      const Outcome outcome = process.wait();
      ASSERT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
      break;
    }
    EXPECT_EQ(run_integrity_problem(out), "") << out;
    EXPECT_EQ(run_difference(reference, out), "") << out;
    if (HasFailure()) return;
  }
  std::cout << kills << " kills in " << rounds << " runs (seed " << fault_seed() << "), "
            << kills_during_writes << " of them left a temporary file (killed while writing)\n";
  RecordProperty("kills", kills);
  RecordProperty("kills_during_writes", kills_during_writes);
}

// SIGTERM or SIGINT mid-run: the solver stops within an iteration, the process exits
// with status 1, run.json says "failed" and why, the frames it lists are complete, and
// --resume ends with the frames of an uninterrupted run, bit for bit.
TEST(StopSignal, EndsTheRunCleanlyAndResumeCompletesIt) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(200, 12));
  const fs::path reference = reference_run(scratch.path(), config);
  for (const int number : {SIGTERM, SIGINT}) {
    const fs::path out = scratch / ("stopped-" + std::to_string(number));
    Process process({"--config", config.string(), "--out", out.string(), "--quiet"},
                    scratch / "logs");
    // Two frames (the bed and step 1) on disk: the run is in the middle of its steps.
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (!process.finished() && std::chrono::steady_clock::now() < deadline &&
           (!fs::exists(out / "run.json") || !crash_consistency_problem(out).empty() ||
            io::read_run(out).frames.size() < 2)) {
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_FALSE(process.finished()) << "the run ended before the signal";
    process.signal(number);
    const Outcome outcome = process.wait(60s);
    ASSERT_TRUE(outcome.exited) << outcome.describe();
    EXPECT_EQ(outcome.exit_code, 1) << outcome.describe();
    const io::RunManifest manifest = io::read_run(out);
    EXPECT_EQ(manifest.status, io::RunStatus::failed);
    EXPECT_NE(manifest.message.find("interrupted"), std::string::npos) << manifest.message;
    EXPECT_EQ(crash_consistency_problem(out), "");
    EXPECT_LT(manifest.frames.size(), io::read_run(reference).frames.size());
    const Outcome resumed = run_simulate(resume_args(config, out, 1), scratch / "logs");
    ASSERT_TRUE(resumed.exited && resumed.exit_code == 0) << resumed.describe();
    EXPECT_EQ(run_integrity_problem(out), "") << out;
    EXPECT_EQ(run_difference(reference, out), "") << out;
  }
}

// Kills aimed at frame writes: the directory is watched and the process killed as soon
// as a temporary frame file appears.
TEST(KillResume, KillsDuringFrameWritesEndBitIdentical) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(200, 12));
  const fs::path reference = reference_run(scratch.path(), config);
  const fs::path out = scratch / "killed";
  int kills = 0;
  int kills_with_temporary = 0;
  const auto deadline = std::chrono::steady_clock::now() + 90s;  // against a hang
  for (int attempt = 0;; ++attempt) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no end after " << attempt << " runs";
    Process process(resume_args(config, out, attempt), scratch / "logs");
    if (kills < 10) {
      // Watch for the next temporary file (a frame or run.json being written). One left
      // by the previous kill is removed by the resume first.
      while (!process.finished() && has_temporary(out)) std::this_thread::yield();
      while (!process.finished() && !has_temporary(out)) std::this_thread::yield();
      if (process.kill_now()) {
        ++kills;
        if (has_temporary(out)) ++kills_with_temporary;
        const std::string problem = crash_consistency_problem(out);
        ASSERT_TRUE(problem.empty()) << "after kill " << kills << ": " << problem;
        continue;
      }
    }
    const Outcome outcome = process.wait();
    ASSERT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
    if (kills >= 10 || attempt > 200) break;
  }
  std::cout << kills << " kills while writing, " << kills_with_temporary
            << " with the temporary file still present\n";
  EXPECT_GE(kills, 5);
  EXPECT_EQ(run_integrity_problem(out), "");
  EXPECT_EQ(run_difference(reference, out), "");
}

// Kill while frame 0 is being made, and before run.json exists, many times in a row: a
// run must be able to start from any such state.
TEST(KillResume, KillsAtStartUp) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(150, 3));
  const fs::path reference = reference_run(scratch.path(), config);
  const fs::path out = scratch / "killed";
  std::mt19937_64 random(fault_seed() + 1);
  std::uniform_int_distribution<int> microseconds(0, 20000);
  for (int attempt = 0; attempt < 20; ++attempt) {
    Process process(resume_args(config, out, attempt), scratch / "logs");
    std::this_thread::sleep_for(std::chrono::microseconds(microseconds(random)));
    if (!process.kill_now()) {
      const Outcome outcome = process.wait();
      ASSERT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
    }
    const std::string problem = crash_consistency_problem(out);
    ASSERT_TRUE(problem.empty()) << problem;
  }
  const Outcome outcome = run_simulate(resume_args(config, out, 0), scratch / "logs");
  ASSERT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
  EXPECT_EQ(run_integrity_problem(out), "");
  EXPECT_EQ(run_difference(reference, out), "");
}

/// Polls until `file` exists or the process ends; true when it exists.
bool wait_for_file(Process& process, const fs::path& file) {
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!fs::exists(file)) {
    if (process.finished() || std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(200us);
  }
  return true;
}

TEST(Lock, SecondRunIntoSameDirectoryIsRefused) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(150, 60));
  const fs::path out = scratch / "run";
  Process first({"--config", config.string(), "--out", out.string(), "--quiet"}, scratch / "logs");
  // Frozen while it holds the lock, so that the others certainly meet a running writer.
  ASSERT_TRUE(wait_for_file(first, out / "run.json")) << first.wait().describe();
  first.signal(SIGSTOP);
  const auto before = snapshot(out);

  // A fresh run: the directory already holds one.
  const Outcome fresh = run_simulate(
      {"--config", config.string(), "--out", out.string(), "--quiet"}, scratch / "logs");
  EXPECT_TRUE(fresh.exited && fresh.exit_code == 2) << fresh.describe();
  EXPECT_EQ(line_count(fresh.err), 1) << fresh.describe();
  EXPECT_NE(fresh.err.find("already holds a run"), std::string::npos) << fresh.describe();

  // --resume: refused by the lock, naming the holder.
  const Outcome resumed =
      run_simulate({"--config", config.string(), "--out", out.string(), "--resume", "--quiet"},
                   scratch / "logs");
  EXPECT_TRUE(resumed.exited && resumed.exit_code == 1) << resumed.describe();
  EXPECT_EQ(line_count(resumed.err), 1) << resumed.describe();
  EXPECT_NE(resumed.err.find("another gcm-simulate is running in " + out.string() + " (pid " +
                             std::to_string(first.pid()) + ")"),
            std::string::npos)
      << resumed.describe();
  EXPECT_TRUE(snapshot(out) == before) << "a refused run changed the directory";

  first.signal(SIGCONT);
  const Outcome finished = first.wait();
  EXPECT_TRUE(finished.exited && finished.exit_code == 0) << finished.describe();
  EXPECT_EQ(run_integrity_problem(out), "");
  EXPECT_EQ(io::read_run(out).status, io::RunStatus::complete);
}

TEST(Lock, SimultaneousStartsOneWins) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(150, 10));
  const fs::path reference = reference_run(scratch.path(), config);
  for (int trial = 0; trial < 3; ++trial) {
    const fs::path out = scratch / ("run-" + std::to_string(trial));
    const std::vector<std::string> args{"--config", config.string(), "--out", out.string(),
                                        "--quiet"};
    Process a(args, scratch / "logs");
    Process b(args, scratch / "logs");
    const Outcome first = a.wait();
    const Outcome second = b.wait();
    ASSERT_TRUE(first.exited && second.exited) << first.describe() << second.describe();
    const int winners = (first.exit_code == 0) + (second.exit_code == 0);
    EXPECT_EQ(winners, 1) << first.describe() << second.describe();
    const Outcome& loser = first.exit_code == 0 ? second : first;
    // Refused by the lock (1) while the winner runs, or by its run.json (2) afterwards.
    EXPECT_TRUE(loser.exit_code == 1 || loser.exit_code == 2) << loser.describe();
    EXPECT_EQ(line_count(loser.err), 1) << loser.describe();
    EXPECT_TRUE(loser.err.find("another gcm-simulate is running") != std::string::npos ||
                loser.err.find("already holds a run") != std::string::npos)
        << loser.describe();
    EXPECT_EQ(run_integrity_problem(out), "");
    EXPECT_EQ(run_difference(reference, out), "");
  }
}

/// The highest step whose frame file is in dir/frames under its final name; -1 if none.
int last_frame_on_disk(const fs::path& dir) {
  int last = -1;
  for (const auto& entry : fs::directory_iterator(dir / "frames")) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("frame-") && name.ends_with(".h5")) {
      last = std::max(last, std::stoi(name.substr(6, name.size() - 9)));
    }
  }
  return last;
}

// A frame that cannot be written in the middle of a run (a directory in the way of its
// final name: the rename fails, as it does on a disk gone bad, and this needs neither
// root nor a mount): exit status 1 and one line naming the step, the file and the
// cause; run.json says "failed" with that message and lists exactly the frames before,
// each intact and identical to an uninterrupted run's; nothing half-written is left.
// With the obstacle gone, --resume completes the run as if nothing had happened.
TEST(WriteFailure, UnwritableFrameMarksTheRunFailedAndKeepsEarlierFrames) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(150, 40));
  const fs::path reference = reference_run(scratch.path(), config);
  const fs::path out = scratch / "run";
  Process process({"--config", config.string(), "--out", out.string(), "--quiet"},
                  scratch / "logs");
  // Frozen after a few frames, so that the obstacle lands ahead of the writer: the frame
  // after the last one on disk may be in the making, the one after that is not.
  ASSERT_TRUE(wait_for_file(process, out / "frames" / "frame-000003.h5"))
      << process.wait().describe();
  process.signal(SIGSTOP);
  const int failing = last_frame_on_disk(out) + 2;
  ASSERT_LE(failing, 40) << "the run ended before it could be stopped";
  const fs::path obstacle = io::frame_path(out, failing);
  fs::create_directory(obstacle);
  process.signal(SIGCONT);
  const Outcome outcome = process.wait();

  EXPECT_TRUE(outcome.exited && outcome.exit_code == 1) << outcome.describe();
  EXPECT_EQ(line_count(outcome.err), 1) << outcome.describe();
  for (const std::string& part :
       {fmt::format("gcm-simulate: error: frame of step {} not saved: ", failing),
        obstacle.string(), std::string("Is a directory"),
        std::string("run.json marks the run failed")}) {
    EXPECT_NE(outcome.err.find(part), std::string::npos) << part << "\n" << outcome.describe();
  }
  const io::RunManifest manifest = io::read_run(out);
  EXPECT_EQ(manifest.status, io::RunStatus::failed);
  EXPECT_NE(manifest.message.find(fmt::format("frame of step {} not saved", failing)),
            std::string::npos)
      << manifest.message;
  EXPECT_NE(manifest.message.find("Is a directory"), std::string::npos) << manifest.message;
  ASSERT_EQ(manifest.frames.size(), static_cast<std::size_t>(failing));
  EXPECT_EQ(crash_consistency_problem(out), "");
  EXPECT_FALSE(has_temporary(out));
  const io::RunManifest expected = io::read_run(reference);
  for (int step = 0; step < failing; ++step) {
    const io::FrameRecord& record = manifest.frames[static_cast<std::size_t>(step)];
    EXPECT_EQ(record.step, step);
    EXPECT_EQ(record.checksum, expected.frames[static_cast<std::size_t>(step)].checksum)
        << record.file << " differs from the uninterrupted run's";
    EXPECT_EQ(frame_difference(io::read_frame(out / record.file),
                               io::read_frame(reference / record.file)),
              "")
        << record.file;
  }

  fs::remove(obstacle);
  const Outcome resumed =
      run_simulate({"--config", config.string(), "--out", out.string(), "--resume", "--quiet"},
                   scratch / "logs");
  EXPECT_TRUE(resumed.exited && resumed.exit_code == 0) << resumed.describe();
  EXPECT_EQ(run_integrity_problem(out), "");
  EXPECT_EQ(run_difference(reference, out), "");
}

/// A tmpfs mounted on a directory for the lifetime of the object. Tests run as root in
/// CI, where chmod cannot make a directory unwritable; mounting needs CAP_SYS_ADMIN, and
/// tests skip themselves without it.
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir);
    const std::string options = "size=" + size + ",mode=0755";
    if (::mount("tmpfs", dir.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) != 0) {
      error_ = std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }
  bool remount(unsigned long flags, const std::string& size) const {
    const std::string options = "size=" + size;
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_NOSUID | MS_NODEV | flags,
                   options.c_str()) == 0;
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string error_;
};

#define GCM_MOUNT_OR_SKIP(mount)                                             \
  if (!(mount).mounted()) {                                                  \
    GTEST_SKIP() << "cannot mount a tmpfs (" << (mount).error()              \
                 << "); needs CAP_SYS_ADMIN, e.g. root in the CI container"; \
  }

TEST(ReadOnly, NewRunInReadOnlyDirectoryFailsWithOneLine) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(150, 2));
  const fs::path dir = scratch / "ro";
  const Tmpfs mount(dir, "1m");
  GCM_MOUNT_OR_SKIP(mount);
  ASSERT_TRUE(mount.remount(MS_RDONLY, "1m"));
  const fs::path out = dir / "run";
  const Outcome outcome = run_simulate(
      {"--config", config.string(), "--out", out.string(), "--quiet"}, scratch / "logs");
  EXPECT_TRUE(outcome.exited && outcome.exit_code == 1) << outcome.describe();
  EXPECT_EQ(line_count(outcome.err), 1) << outcome.describe();
  EXPECT_NE(outcome.err.find(out.string()), std::string::npos) << outcome.describe();
  EXPECT_NE(outcome.err.find("Read-only file system"), std::string::npos) << outcome.describe();
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReadOnly, ResumeInReadOnlyRunLeavesFramesIntact) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(150, 30));
  const fs::path dir = scratch / "ro";
  const Tmpfs mount(dir, "4m");
  GCM_MOUNT_OR_SKIP(mount);
  const fs::path out = dir / "run";
  {
    // A run killed after a few frames.
    Process process({"--config", config.string(), "--out", out.string(), "--quiet"},
                    scratch / "logs");
    ASSERT_TRUE(wait_for_file(process, out / "frames" / "frame-000004.h5"))
        << process.wait().describe();
    ASSERT_TRUE(process.kill_now());
  }
  ASSERT_TRUE(crash_consistency_problem(out).empty());
  const std::size_t frames = io::read_run(out).frames.size();
  ASSERT_GE(frames, 4u);
  ASSERT_TRUE(mount.remount(MS_RDONLY, "4m"));
  const auto before = snapshot(out);

  const Outcome outcome =
      run_simulate({"--config", config.string(), "--out", out.string(), "--resume", "--quiet"},
                   scratch / "logs");
  EXPECT_TRUE(outcome.exited && outcome.exit_code == 1) << outcome.describe();
  EXPECT_EQ(line_count(outcome.err), 1) << outcome.describe();
  EXPECT_NE(outcome.err.find(out.string()), std::string::npos) << outcome.describe();
  EXPECT_NE(outcome.err.find("Read-only file system"), std::string::npos) << outcome.describe();
  EXPECT_TRUE(snapshot(out) == before);
  EXPECT_EQ(crash_consistency_problem(out), "");
  EXPECT_EQ(io::read_run(out).frames.size(), frames);
}

TEST(FullDisk, FailsWithOneLineKeepsCompleteFramesAndResumes) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(150, 10));
  const fs::path reference = reference_run(scratch.path(), config);
  const fs::path dir = scratch / "full";
  const Tmpfs mount(dir, "64k");
  GCM_MOUNT_OR_SKIP(mount);
  const fs::path out = dir / "run";

  const Outcome outcome = run_simulate(
      {"--config", config.string(), "--out", out.string(), "--quiet"}, scratch / "logs");
  EXPECT_TRUE(outcome.exited && outcome.exit_code == 1) << outcome.describe();
  EXPECT_EQ(line_count(outcome.err), 1) << outcome.describe();
  EXPECT_NE(outcome.err.find(out.string()), std::string::npos) << outcome.describe();
  EXPECT_NE(outcome.err.find("No space left on device"), std::string::npos) << outcome.describe();
  // Whatever was committed is complete, and the failed write left no temporary behind.
  // (A frame renamed into place whose record could not be saved may remain: resume
  // removes such unlisted frames, as after a kill.)
  ASSERT_TRUE(fs::exists(out / "run.json"));
  EXPECT_EQ(crash_consistency_problem(out), "");
  EXPECT_FALSE(has_temporary(out));
  const io::RunManifest manifest = io::read_run(out);
  EXPECT_GE(manifest.frames.size(), 1u) << "64 KiB should hold the first frames";
  EXPECT_LT(manifest.frames.size(), 11u);
  EXPECT_NE(manifest.status, io::RunStatus::complete);

  // Room again: the run resumes and ends as if nothing had happened.
  ASSERT_TRUE(mount.remount(0, "8m"));
  const Outcome resumed =
      run_simulate({"--config", config.string(), "--out", out.string(), "--resume", "--quiet"},
                   scratch / "logs");
  EXPECT_TRUE(resumed.exited && resumed.exit_code == 0) << resumed.describe();
  EXPECT_EQ(run_integrity_problem(out), "");
  EXPECT_EQ(run_difference(reference, out), "");
}

// A real bed (frame 0 of a run, exported with write_packing_csv) with one number
// replaced by a non-finite one: refused at import with status 2, naming line and column.
TEST(Import, NonFiniteValueInjectedIntoPackingIsRefused) {
  const ScratchDir scratch;
  const fs::path config = write_config(scratch.path(), "config.json", ballistic_config(150, 2));
  const fs::path reference = reference_run(scratch.path(), config);
  Packing bed = io::read_frame(reference / "frames" / "frame-000000.h5").packing;
  bed.materials = {Material{.young_modulus = 7e9, .poisson_ratio = 0.35}};
  io::write_packing_csv(scratch / "bed.csv", bed);
  const std::string file_config = R"({
    "particles": {"materials": [{"young_modulus": 7.0e9, "poisson_ratio": 0.35}]},
    "die": {"diameter": 0.0015},
    "bed": {"method": "file", "path": "bed.csv"},
    "compaction": {"steps": 2, "final_relative_density": 0.5},
    "solver": {"threads": 1}})";
  write_bytes(scratch / "file.json", file_config);

  // The untouched export runs.
  const Outcome clean = run_simulate({"--config", (scratch / "file.json").string(), "--out",
                                      (scratch / "clean").string(), "--quiet"},
                                     scratch / "logs");
  ASSERT_TRUE(clean.exited && clean.exit_code == 0) << clean.describe();

  std::vector<std::string> lines;
  {
    std::istringstream stream(read_bytes(scratch / "bed.csv"));
    for (std::string line; std::getline(stream, line);) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 151u);
  const std::vector<std::string> columns{"x", "y", "z", "r"};
  std::mt19937_64 random(fault_seed() + 2);
  for (const char* poison :
       {"nan", "NaN", "-nan", "inf", "-inf", "+inf", "infinity", "1e999", "-1e400"}) {
    const auto line = static_cast<std::size_t>(1 + random() % 150);  // not the header
    const auto column = static_cast<std::size_t>(random() % 4);
    std::vector<std::string> fields;
    {
      std::istringstream stream(lines[line]);
      for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    }
    fields[column] = poison;
    std::vector<std::string> tampered = lines;
    tampered[line] = fmt::format("{}", fmt::join(fields, ","));
    write_bytes(scratch / "bed.csv", fmt::format("{}\n", fmt::join(tampered, "\n")));
    const fs::path out = scratch / "poisoned";
    const Outcome outcome = run_simulate(
        {"--config", (scratch / "file.json").string(), "--out", out.string(), "--quiet"},
        scratch / "logs");
    SCOPED_TRACE(std::string(poison) + " at line " + std::to_string(line + 1) + " column " +
                 columns[column]);
    EXPECT_TRUE(outcome.exited && outcome.exit_code == 2) << outcome.describe();
    EXPECT_EQ(line_count(outcome.err), 1) << outcome.describe();
    EXPECT_NE(outcome.err.find("bed.csv:" + std::to_string(line + 1) + ": column '" +
                               columns[column] + "'"),
              std::string::npos)
        << outcome.describe();
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace gcm::apps::testing
