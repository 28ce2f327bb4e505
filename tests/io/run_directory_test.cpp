#include "gcm/io/run_directory.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <limits>

#include "gcm/core/error.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/io/frame_io.hpp"
#include "sample_frame.hpp"
#include "sample_run.hpp"
#include "scratch_dir.hpp"

namespace gcm::io {
namespace {

using testing::new_run;
using testing::sample_frame;
using testing::ScratchDir;
using testing::small_config;

/// Commits frames for the given steps, with recognisable statistics.
void commit_steps(RunDirectory& run, std::initializer_list<int> steps) {
  for (const int step : steps) {
    run.commit_frame(sample_frame(step), {.iterations = 10 + step,
                                          .nonlocal_iterations = 100 + step,
                                          .linear_iterations = 1000 + step,
                                          .relaxation_iterations = 10000 + step,
                                          .beyond_reach_contacts = step,
                                          .deepest_closed_gap = 0.25 * step,
                                          .clamped_angles = 2 * step,
                                          .seconds = 0.5 * step});
  }
}

void truncate_to_half(const std::filesystem::path& file) {
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
}

void flip_a_byte(const std::filesystem::path& file) {
  std::string bytes = testing::read_bytes(file);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x20);
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// ---- names ---------------------------------------------------------------------------

TEST(RunManifest, FrameFilesHaveSixDigitNames) {
  EXPECT_EQ(frame_file_name(0), "frames/frame-000000.h5");
  EXPECT_EQ(frame_file_name(12), "frames/frame-000012.h5");
  EXPECT_EQ(frame_file_name(1234567), "frames/frame-1234567.h5");
  EXPECT_EQ(frame_path("/runs/a", 12), std::filesystem::path("/runs/a/frames/frame-000012.h5"));
  EXPECT_THROW(frame_file_name(-1), std::invalid_argument);
}

TEST(RunManifest, ProvenanceDescribesTheBuildAndTheTime) {
  EXPECT_EQ(utc_timestamp(std::chrono::system_clock::time_point{}), "1970-01-01T00:00:00Z");
  EXPECT_EQ(utc_timestamp(std::chrono::system_clock::time_point{std::chrono::seconds(1714566896)}),
            "2024-05-01T12:34:56Z");
  const Provenance provenance = current_provenance(8, 5);
  EXPECT_EQ(provenance.threads, 8);
  EXPECT_EQ(provenance.seed, 5u);
  EXPECT_FALSE(provenance.gcm_version.empty());
  EXPECT_FALSE(provenance.git_commit.empty());
  EXPECT_TRUE(provenance.compiler.starts_with("GCC ") || provenance.compiler.starts_with("clang "))
      << provenance.compiler;
  EXPECT_EQ(provenance.start_time.size(), std::string("2024-05-01T12:34:56Z").size());
  EXPECT_TRUE(provenance.start_time.ends_with("Z"));
}

// ---- create, append, read back -------------------------------------------------------

TEST(RunDirectory, CreateWritesARunningManifestAndTheFramesDirectory) {
  const ScratchDir scratch;
  const auto dir = scratch / "run";  // does not exist yet
  const RunDirectory run = new_run(dir);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "frames"));
  EXPECT_TRUE(std::filesystem::exists(dir / ".lock"));
  const std::string text = testing::read_bytes(dir / "run.json");
  EXPECT_NE(text.find("\"format\": \"gcm-run\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"format_version\": 1"), std::string::npos) << text;
  EXPECT_NE(text.find("\"units\""), std::string::npos) << text;
  const RunManifest manifest = read_run(dir);
  EXPECT_EQ(manifest.status, RunStatus::running);
  EXPECT_TRUE(manifest.frames.empty());
  EXPECT_EQ(manifest.config.bed.seed, 77u);
  EXPECT_EQ(manifest.provenance.seed, 77u);
  EXPECT_EQ(manifest.provenance.threads, 2);
  EXPECT_EQ(config_to_json(manifest.config), config_to_json(small_config()));
  EXPECT_FALSE(run.last_step().has_value());
}

TEST(RunDirectory, CommittedFramesAreRecordedAndReadBack) {
  const ScratchDir scratch;
  RunDirectory run = new_run(scratch.path());
  commit_steps(run, {0, 1, 5});
  EXPECT_EQ(run.last_step(), 5);

  const RunManifest manifest = read_run(scratch.path());
  ASSERT_EQ(manifest.frames.size(), 3u);
  const FrameRecord& record = manifest.frames[2];
  const Frame frame = sample_frame(5);
  EXPECT_EQ(record.step, 5);
  EXPECT_EQ(record.file, "frames/frame-000005.h5");
  EXPECT_EQ(record.checksum, file_checksum(scratch / "frames/frame-000005.h5"));
  EXPECT_EQ(record.relative_density, frame.relative_density);
  EXPECT_EQ(record.z_lower, frame.die.z_lower);
  EXPECT_EQ(record.z_upper, frame.die.z_upper);
  // sample_frame has one contact with each wall: forces 0.45 (upper), 0.5 (lower), 0.125.
  EXPECT_EQ(record.upper_punch_force, 0.45);
  EXPECT_EQ(record.lower_punch_force, 0.5);
  EXPECT_EQ(record.wall_force, 0.125);
  EXPECT_EQ(record.iterations, 15);
  EXPECT_EQ(record.nonlocal_iterations, 105);
  EXPECT_EQ(record.linear_iterations, 1005);
  EXPECT_EQ(record.relaxation_iterations, 10005);
  EXPECT_EQ(record.beyond_reach_contacts, 5);
  EXPECT_EQ(record.deepest_closed_gap, 1.25);
  EXPECT_EQ(record.clamped_angles, 10);
  EXPECT_EQ(record.residual, frame.residual);
  EXPECT_TRUE(record.converged);
  EXPECT_EQ(record.seconds, 2.5);
  EXPECT_EQ(read_frame(scratch / record.file).step, 5);
  EXPECT_FALSE(std::filesystem::exists(scratch / "run.json.tmp"));
}

TEST(RunDirectory, StatusAndMessageAreRecorded) {
  const ScratchDir scratch;
  RunDirectory run = new_run(scratch.path());
  run.set_status(RunStatus::failed, "step 3: no nonlocal equilibrium");
  RunManifest manifest = read_run(scratch.path());
  EXPECT_EQ(manifest.status, RunStatus::failed);
  EXPECT_EQ(manifest.message, "step 3: no nonlocal equilibrium");
  run.set_status(RunStatus::complete);
  manifest = read_run(scratch.path());
  EXPECT_EQ(manifest.status, RunStatus::complete);
  EXPECT_EQ(manifest.message, "");
}

TEST(RunDirectory, RefusesADirectoryThatAlreadyHoldsARun) {
  const ScratchDir scratch;
  { const RunDirectory first = new_run(scratch.path()); }
  try {
    new_run(scratch.path());
    FAIL() << "a second run was started over the first";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("already holds a run"), std::string::npos)
        << error.what();
  }
  const ScratchDir other;
  std::filesystem::create_directories(other / "frames");
  other.write("frames/frame-000000.h5", "left over");
  EXPECT_THROW(new_run(other.path()), InputError);
}

TEST(RunDirectory, AppendRefusesStepsOutOfOrderAndForeignRecords) {
  const ScratchDir scratch;
  RunDirectory run = new_run(scratch.path());
  commit_steps(run, {0, 1});
  EXPECT_THROW(commit_steps(run, {1}), std::invalid_argument);
  FrameRecord record = run.manifest().frames.back();
  record.step = 2;  // file still names step 1
  EXPECT_THROW(run.append_frame(record), std::invalid_argument);
  record.file = frame_file_name(2);
  record.checksum = "not-a-checksum";
  EXPECT_THROW(run.append_frame(record), std::invalid_argument);
  EXPECT_EQ(read_run(scratch.path()).frames.size(), 2u);
}

TEST(RunDirectory, UnmeasurableResidualIsNullInJsonAndInfiniteInMemory) {
  const ScratchDir scratch;
  RunDirectory run = new_run(scratch.path());
  Frame frame = sample_frame(0);
  frame.residual = std::numeric_limits<double>::infinity();
  run.commit_frame(frame, {});
  EXPECT_NE(testing::read_bytes(scratch / "run.json").find("\"residual\": null"),
            std::string::npos);
  EXPECT_EQ(read_run(scratch.path()).frames[0].residual, std::numeric_limits<double>::infinity());
}

// ---- run.json validation -------------------------------------------------------------

std::string run_json_error(const std::string& text) {
  try {
    parse_run(text, "run.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in run.json";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(RunManifest, MalformedOrMismatchedRunJsonIsAnInputError) {
  const ScratchDir scratch;
  RunDirectory run = new_run(scratch.path());
  commit_steps(run, {0, 1});
  const std::string good = testing::read_bytes(scratch / "run.json");
  ASSERT_EQ(run_json_error(good), "");

  const std::pair<std::string, std::string> cases[] = {
      {replaced(good, "\"gcm-run\"", "\"gcm-frame\""),
       "run.json: format: expected 'gcm-run', got 'gcm-frame'"},
      {replaced(good, "\"format_version\": 1", "\"format_version\": 2"),
       "run.json: format_version: 2 is not supported"},
      {replaced(good, "\"status\": \"running\"", "\"status\": \"done\""),
       "run.json: status: unknown status 'done' (allowed: running, complete, failed)"},
      {replaced(good, "frames/frame-000001.h5", "frames/frame-000002.h5"),
       "run.json: frames[1].file: must be 'frames/frame-000001.h5' for step 1"},
      {replaced(replaced(good, "\"step\": 1", "\"step\": 0"), "frame-000001", "frame-000000"),
       "run.json: frames[1].step: steps must increase, got 0 after 0"},
      {replaced(good, "\"length\": \"m\"", "\"length\": \"mm\""),
       "run.json: units.length: must be 'm' (gcm files are SI), got 'mm'"},
      {replaced(good, "\"poisson_ratio\": 0.45\n", "\"poisson_ratio\": 0.4\n"),
       "run.json: materials[1]: disagrees with config.particles.materials[1]"},
      {replaced(good, "\"seed\": 77", "\"seed\": 78"),
       "run.json: provenance.seed: 78 disagrees with config.bed.seed 77"},
      {replaced(good, "\"checksum\": \"", "\"checksum\": \"X"),
       "run.json: frames[0].checksum: must be a SHA-256 in 64 lowercase hex digits"},
      {replaced(good, "\"iterations\": 10", "\"iterations\": 10.5"),
       "run.json: frames[0].iterations: must be an integer, got 10.5"},
      {replaced(good, "\"relaxation_iterations\": 10000", "\"relaxation_iterations\": -1"),
       "run.json: frames[0].relaxation_iterations: must be >= 0, got -1"},
      {replaced(good, "\"beyond_reach_contacts\": 0", "\"beyond_reach_contacts\": -2"),
       "run.json: frames[0].beyond_reach_contacts: must be >= 0, got -2"},
      {replaced(good, "\"deepest_closed_gap\": 0.0", "\"deepest_closed_gap\": -1.0"),
       "run.json: frames[0].deepest_closed_gap: must be finite and >= 0"},
      {replaced(good, "\"clamped_angles\": 0", "\"clamped_angles\": -1"),
       "run.json: frames[0].clamped_angles: must be >= 0, got -1"},
      {replaced(good, "\"frames\": [", "\"framez\": ["), "run.json: frames: missing"},
      {replaced(good, "\"die\": {", "\"die\": {\"colour\": 1, "),
       "run.json: config.die.colour: unknown key"},
      {good.substr(0, good.size() / 2), "run.json: invalid JSON"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = run_json_error(text);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "message: " << message << "\nexpected: " << expected;
  }
  // run.json files written before the CG and FIRE counts, and the cut-off and clamp
  // counts, were recorded still read (and resume), with the counts 0 (frame 1 is the one that had
  // non-zero ones).
  std::string before = good;
  for (const char* key : {"\"linear_iterations\": 1000,", "\"relaxation_iterations\": 10000,",
                          "\"beyond_reach_contacts\": 1,", "\"deepest_closed_gap\": 0.25,",
                          "\"clamped_angles\": 2,"}) {
    ASSERT_NE(before.find(key), std::string::npos) << key;
    before = replaced(before, key, "");
  }
  ASSERT_EQ(run_json_error(before), "");
  const RunManifest old = parse_run(before, "run.json");
  EXPECT_EQ(old.frames[0].linear_iterations, 0);
  EXPECT_EQ(old.frames[0].relaxation_iterations, 0);
  EXPECT_EQ(old.frames[1].relaxation_iterations, 10001);
  EXPECT_EQ(old.frames[1].beyond_reach_contacts, 0);
  EXPECT_EQ(old.frames[1].deepest_closed_gap, 0.0);
  EXPECT_EQ(old.frames[1].clamped_angles, 0);
  // A Hertz run.json written before the law registry (no law_traits) listed the nonlocal
  // fixed point's defaults, which Hertz now refuses: they are dropped on reading, so the
  // run still resumes; a key Hertz never had is still an error.
  std::string pre_registry = replaced(good, "\"type\": \"nonlocal\"",
                                      "\"type\": \"hertz\", \"near_gap\": 0.2, "
                                      "\"tolerance\": 1e-12");
  const auto traits = pre_registry.find("\"law_traits\": {");
  ASSERT_NE(traits, std::string::npos);
  pre_registry.erase(traits, pre_registry.find("},", traits) + 2 - traits);
  ASSERT_EQ(run_json_error(pre_registry), "");
  const RunManifest pre = parse_run(pre_registry, "run.json");
  EXPECT_EQ(pre.config.law.type, "hertz");
  EXPECT_TRUE(pre.config.law.settings.empty());
  EXPECT_FALSE(pre.law_traits.nonlocal_term);
  const RunManifest current = parse_run(
      replaced(good, "\"type\": \"nonlocal\"", "\"type\": \"nonlocal\", \"near_gap\": 0.2"),
      "run.json");
  EXPECT_EQ(current.config.law.settings.size(), 1u);  // a nonlocal law keeps its keys
  // Machine-written: keys a later gcm adds outside the config are not errors.
  EXPECT_EQ(run_json_error(replaced(good, "\"status\"", "\"host\": \"node7\", \"status\"")), "");
  EXPECT_THROW(read_run(scratch / "absent"), InputError);
}

// ---- lock ----------------------------------------------------------------------------

TEST(RunLock, SecondHolderInTheSameProcessIsRefused) {
  const ScratchDir scratch;
  {
    const RunLock first(scratch.path());
    try {
      const RunLock second(scratch.path());
      FAIL() << "two locks on one run directory";
    } catch (const IoError& error) {
      EXPECT_EQ(std::string(error.what()), "another gcm-simulate is running in " +
                                               scratch.path().string() + " (pid " +
                                               std::to_string(::getpid()) + ")");
    }
    EXPECT_THROW(RunDirectory::resume(scratch.path()), IoError);
  }
  EXPECT_NO_THROW(RunLock{scratch.path()}) << "the lock outlived its holder";
}

TEST(RunLock, OtherProcessIsRefusedWhileTheRunIsOpen) {
  const ScratchDir scratch;
  const auto try_in_child = [&] {
    const pid_t child = ::fork();
    if (child == 0) {
      int code = 2;
      try {
        const RunLock lock(scratch.path());
        code = 0;
      } catch (const IoError&) {
        code = 1;
      }
      ::_exit(code);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  {
    const RunDirectory run = new_run(scratch.path());
    EXPECT_EQ(try_in_child(), 1) << "a second process locked a run that is open";
  }
  EXPECT_EQ(try_in_child(), 0) << "the lock was not released with the run";
}

// ---- resume --------------------------------------------------------------------------

TEST(RunResume, IntactRunContinuesAfterItsLastFrame) {
  const ScratchDir scratch;
  {
    RunDirectory run = new_run(scratch.path());
    commit_steps(run, {0, 1, 2, 3});
  }  // killed here, status still "running"
  ResumedRun resumed = RunDirectory::resume(scratch.path());
  EXPECT_EQ(resumed.report.last_step, 3);
  EXPECT_TRUE(resumed.report.dropped.empty());
  EXPECT_TRUE(resumed.report.removed.empty());
  EXPECT_FALSE(resumed.report.complete);
  commit_steps(resumed.run, {4});
  EXPECT_EQ(read_run(scratch.path()).frames.size(), 5u);
}

TEST(RunResume, TruncatedLastFrameAndStrayFilesAreRemoved) {
  const ScratchDir scratch;
  {
    RunDirectory run = new_run(scratch.path());
    commit_steps(run, {0, 1, 2, 3});
  }
  truncate_to_half(scratch / "frames/frame-000003.h5");
  scratch.write("frames/frame-000004.h5.tmp", "half a frame");  // killed while writing
  scratch.write("frames/frame-000004.h5", "renamed, never recorded");
  scratch.write("run.json.tmp", "{");
  scratch.write("frames/notes.txt", "not ours");

  const ResumedRun resumed = RunDirectory::resume(scratch.path());
  EXPECT_EQ(resumed.report.last_step, 2);
  ASSERT_EQ(resumed.report.dropped.size(), 1u);
  EXPECT_NE(resumed.report.dropped[0].find("frames/frame-000003.h5: checksum mismatch"),
            std::string::npos)
      << resumed.report.dropped[0];
  EXPECT_EQ(resumed.report.removed.size(), 4u);
  EXPECT_FALSE(std::filesystem::exists(scratch / "frames/frame-000003.h5"));
  EXPECT_FALSE(std::filesystem::exists(scratch / "frames/frame-000004.h5"));
  EXPECT_FALSE(std::filesystem::exists(scratch / "frames/frame-000004.h5.tmp"));
  EXPECT_FALSE(std::filesystem::exists(scratch / "run.json.tmp"));
  EXPECT_TRUE(std::filesystem::exists(scratch / "frames/notes.txt"));
  EXPECT_TRUE(std::filesystem::exists(scratch / "frames/frame-000002.h5"));
  const RunManifest manifest = read_run(scratch.path());
  ASSERT_EQ(manifest.frames.size(), 3u);
  EXPECT_EQ(manifest.frames.back().step, 2);
  EXPECT_EQ(manifest.status, RunStatus::running);
}

TEST(RunResume, CorruptMiddleFrameDropsEverythingAfterIt) {
  const ScratchDir scratch;
  {
    RunDirectory run = new_run(scratch.path());
    commit_steps(run, {0, 1, 2, 3});
  }
  flip_a_byte(scratch / "frames/frame-000001.h5");  // same size, different content
  const ResumedRun resumed = RunDirectory::resume(scratch.path());
  EXPECT_EQ(resumed.report.last_step, 0);
  ASSERT_EQ(resumed.report.dropped.size(), 3u);
  EXPECT_NE(resumed.report.dropped[0].find("frame-000001.h5: checksum mismatch"),
            std::string::npos);
  EXPECT_NE(resumed.report.dropped[2].find("frame-000003.h5: after an earlier bad frame"),
            std::string::npos);
  EXPECT_EQ(read_run(scratch.path()).frames.size(), 1u);
}

TEST(RunResume, MissingFrameIsDropped) {
  const ScratchDir scratch;
  {
    RunDirectory run = new_run(scratch.path());
    commit_steps(run, {0, 1});
  }
  std::filesystem::remove(scratch / "frames/frame-000001.h5");
  const ResumedRun resumed = RunDirectory::resume(scratch.path());
  EXPECT_EQ(resumed.report.last_step, 0);
  ASSERT_EQ(resumed.report.dropped.size(), 1u);
  EXPECT_EQ(resumed.report.dropped[0], "frames/frame-000001.h5: missing");
}

TEST(RunResume, CompleteRunStaysCompleteUnlessAFrameIsBad) {
  const ScratchDir scratch;
  {
    RunDirectory run = new_run(scratch.path());
    commit_steps(run, {0, 1});
    run.set_status(RunStatus::complete);
  }
  {
    const ResumedRun resumed = RunDirectory::resume(scratch.path());
    EXPECT_TRUE(resumed.report.complete);
    EXPECT_EQ(resumed.run.manifest().status, RunStatus::complete);
  }
  truncate_to_half(scratch / "frames/frame-000001.h5");
  const ResumedRun resumed = RunDirectory::resume(scratch.path());
  EXPECT_FALSE(resumed.report.complete);
  EXPECT_EQ(read_run(scratch.path()).status, RunStatus::running);
  EXPECT_EQ(resumed.report.last_step, 0);
}

TEST(RunResume, RunWithoutFramesStartsFromScratch) {
  const ScratchDir scratch;
  { const RunDirectory run = new_run(scratch.path()); }
  const ResumedRun resumed = RunDirectory::resume(scratch.path());
  EXPECT_FALSE(resumed.report.last_step.has_value());
}

TEST(RunResume, NothingToResumeIsAnInputError) {
  const ScratchDir scratch;
  EXPECT_THROW(RunDirectory::resume(scratch.path()), InputError);      // no run.json
  EXPECT_THROW(RunDirectory::resume(scratch / "absent"), InputError);  // no directory
  scratch.write("run.json", "{\"format\": \"gcm-run\"");
  EXPECT_THROW(RunDirectory::resume(scratch.path()), InputError);  // malformed
}

}  // namespace
}  // namespace gcm::io
