// "output": {"vtk": true} in gcm-simulate: every written frame gets its ParaView files
// (io/vtk_writer.hpp), the same bytes gcm-export-vtk would write from the frame file, and
// the .pvd series list exactly the recorded frames. Kills, a frame dropped on --resume
// and a VTK file that cannot be written all end, after --resume, in the vtk/ directory
// of an uninterrupted run, byte for byte.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_manifest.hpp"
#include "gcm/io/vtk_writer.hpp"
#include "run_fixtures.hpp"
#include "simulate_process.hpp"

namespace gcm::apps::testing {
namespace {

constexpr int kSteps = 9;
constexpr int kEvery = 2;  // frames 0, 2, 4, 6, 8 and the last, 9

/// ballistic_config with VTK output and every kEvery-th frame.
std::string vtk_config() {
  std::string config = ballistic_config(150, kSteps);
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = config.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    config.replace(at, from.size(), to);
  };
  replace(R"("every": 1)", R"("every": 2)");
  replace(R"("vtk": false)", R"("vtk": true)");
  return config;
}

std::vector<std::string> args(const fs::path& config, const fs::path& out, bool resume = false) {
  std::vector<std::string> result{"--config", config.string(), "--out", out.string(), "--quiet"};
  if (resume) result.emplace_back("--resume");
  return result;
}

fs::path write_vtk_config(const fs::path& dir) {
  write_bytes(dir / "config.json", vtk_config());
  return dir / "config.json";
}

fs::path reference_run(const fs::path& dir, const fs::path& config) {
  const fs::path out = dir / "reference";
  const Outcome outcome = run_simulate(args(config, out), dir / "logs");
  EXPECT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
  return out;
}

/// The steps a series lists, in file order. (No std::regex: GCC 12's <regex> fails
/// the asan build with -Werror=maybe-uninitialized.)
std::vector<int> series_steps(const fs::path& pvd) {
  const std::string text = read_bytes(pvd);
  constexpr std::string_view kDataSet = R"(<DataSet timestep=")";
  std::vector<int> steps;
  for (std::size_t at = text.find(kDataSet); at != std::string::npos;
       at = text.find(kDataSet, at + 1)) {
    steps.push_back(std::stoi(text.substr(at + kDataSet.size())));
  }
  return steps;
}

bool has_vtk_temporary(const fs::path& dir) {
  std::error_code error;
  if (!fs::is_directory(dir / "vtk", error)) return false;
  for (const auto& entry : fs::directory_iterator(dir / "vtk", error)) {
    if (entry.path().extension() == ".tmp") return true;
  }
  return false;
}

/// "" when dir/vtk holds exactly the files of reference/vtk with the same bytes.
std::string vtk_difference(const fs::path& reference, const fs::path& dir) {
  const auto expected = snapshot(reference / "vtk");
  const auto actual = snapshot(dir / "vtk");
  for (const auto& [name, bytes] : expected) {
    const auto found = actual.find(name);
    if (found == actual.end()) return "vtk/" + name + ": missing";
    if (found->second != bytes) return "vtk/" + name + ": differs";
  }
  for (const auto& entry : actual) {
    if (!expected.contains(entry.first)) return "vtk/" + entry.first + ": not expected";
  }
  return {};
}

TEST(VtkOutput, EveryWrittenFrameHasItsFilesAndTheSeriesListThem) {
  const ScratchDir scratch;
  const fs::path config = write_vtk_config(scratch.path());
  const fs::path out = reference_run(scratch.path(), config);
  const io::RunManifest manifest = io::read_run(out);
  std::vector<int> steps;
  for (const io::FrameRecord& record : manifest.frames) steps.push_back(record.step);
  ASSERT_EQ(steps, (std::vector<int>{0, 2, 4, 6, 8, 9}));

  std::vector<Material> materials;
  for (const auto& entry : manifest.config.particles.materials) {
    materials.push_back(entry.material);
  }
  std::size_t files = 0;
  for (const io::FrameRecord& record : manifest.frames) {
    // What the writer makes of the frame file, as gcm-export-vtk does it.
    const fs::path exported = scratch / "exported";
    io::write_vtk_frame(exported, io::read_frame(out / record.file), materials);
    const io::VtkFrameFiles written = io::vtk_frame_files(out, record.step);
    const io::VtkFrameFiles expected = io::vtk_frame_files(exported, record.step);
    EXPECT_TRUE(read_bytes(written.particles) == read_bytes(expected.particles)) << record.step;
    EXPECT_TRUE(read_bytes(written.contacts) == read_bytes(expected.contacts)) << record.step;
    EXPECT_TRUE(read_bytes(written.walls) == read_bytes(expected.walls)) << record.step;
    EXPECT_FALSE(read_bytes(written.particles).empty());
    files += 3;
  }
  for (const char* series : {"particles.pvd", "contacts.pvd", "walls.pvd"}) {
    EXPECT_EQ(series_steps(io::vtk_dir(out) / series), steps) << series;
  }
  EXPECT_EQ(snapshot(io::vtk_dir(out)).size(), files + 3) << "only frame files and series";
}

TEST(VtkOutput, NoVtkDirectoryWithoutTheOption) {
  const ScratchDir scratch;
  write_bytes(scratch / "config.json", ballistic_config(150, 2));
  const fs::path out = scratch / "run";
  const Outcome outcome = run_simulate(args(scratch / "config.json", out), scratch / "logs");
  ASSERT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
  EXPECT_FALSE(fs::exists(io::vtk_dir(out)));
}

// Kills at random moments, and kills aimed at VTK writes (a temporary in vtk/: the frame
// is committed, its VTK files are not all written); after the final --resume, vtk/ is
// the uninterrupted run's.
TEST(VtkOutput, KillsAndResumeEndWithTheFilesOfAnUninterruptedRun) {
  const ScratchDir scratch;
  const fs::path config = write_vtk_config(scratch.path());
  const fs::path reference = scratch / "reference";
  const Outcome timing = run_simulate(args(config, reference), scratch / "logs");
  ASSERT_TRUE(timing.exited && timing.exit_code == 0) << timing.describe();
  std::mt19937_64 random(20240502);
  std::uniform_real_distribution<double> delay(0.0, 1.2 * timing.seconds);
  const auto deadline = std::chrono::steady_clock::now() + 120s;  // against a hang

  int aimed_kills = 0;
  int random_kills = 0;
  for (int round = 0; aimed_kills + random_kills < 12; ++round) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "only " << round << " rounds";
    const fs::path out = scratch / ("killed-" + std::to_string(round));
    for (int attempt = 0;; ++attempt) {
      ASSERT_LT(attempt, 200) << "the run makes no progress between kills";
      Process process(args(config, out, true), scratch / "logs");
      if (attempt % 2 == 0) {
        // The next VTK temporary; one left by the previous kill is removed first.
        while (!process.finished() && has_vtk_temporary(out)) std::this_thread::yield();
        while (!process.finished() && !has_vtk_temporary(out)) std::this_thread::yield();
        if (process.kill_now()) {
          ++aimed_kills;
          continue;
        }
      } else {
        std::this_thread::sleep_for(std::chrono::duration<double>(delay(random)));
        if (process.kill_now()) {
          ++random_kills;
          continue;
        }
      }
      const Outcome outcome = process.wait();
      ASSERT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
      break;
    }
    EXPECT_EQ(run_integrity_problem(out), "") << out;
    EXPECT_EQ(run_difference(reference, out), "") << out;
    EXPECT_EQ(vtk_difference(reference, out), "") << out;
    if (HasFailure()) return;
  }
  std::cout << aimed_kills << " kills during VTK writes, " << random_kills << " at random\n";
  EXPECT_GE(aimed_kills, 3);
}

// A frame that --resume drops (its file is corrupt) takes its VTK files with it, and a
// stale temporary goes too (as the resume reports); they are written again when the
// step is recomputed. Files in vtk/ that gcm does not write are left alone.
TEST(VtkOutput, FramesDroppedOnResumeLoseTheirVtkFiles) {
  const ScratchDir scratch;
  const fs::path config = write_vtk_config(scratch.path());
  const fs::path reference = reference_run(scratch.path(), config);
  const fs::path out = scratch / "run";
  fs::copy(reference, out, fs::copy_options::recursive);
  // Frames 8 and 9 damaged: the resume drops both and continues after step 6.
  for (const int step : {8, 9}) {
    std::string bytes = read_bytes(io::frame_path(out, step));
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x01);
    write_bytes(io::frame_path(out, step), bytes);
  }
  const fs::path temporary = io::vtk_dir(out) / "walls-000008.vtp.tmp";
  write_bytes(temporary, "partial");
  write_bytes(io::vtk_dir(out) / "notes.txt", "mine");

  // Not --quiet: the resume lists what it removes.
  const Outcome outcome = run_simulate(
      {"--config", config.string(), "--out", out.string(), "--resume"}, scratch / "logs");
  ASSERT_TRUE(outcome.exited && outcome.exit_code == 0) << outcome.describe();
  for (const int step : {8, 9}) {
    const io::VtkFrameFiles files = io::vtk_frame_files(out, step);
    for (const fs::path& file : {files.particles, files.contacts, files.walls}) {
      EXPECT_NE(outcome.err.find("removed stray file " + file.string()), std::string::npos)
          << file << "\n"
          << outcome.describe();
    }
  }
  EXPECT_NE(outcome.err.find("removed stray file " + temporary.string()), std::string::npos)
      << outcome.describe();
  EXPECT_EQ(read_bytes(io::vtk_dir(out) / "notes.txt"), "mine");
  fs::remove(io::vtk_dir(out) / "notes.txt");
  EXPECT_EQ(run_integrity_problem(out), "");
  EXPECT_EQ(run_difference(reference, out), "");
  EXPECT_EQ(vtk_difference(reference, out), "");
}

// A VTK file that cannot be written fails the run like a frame that cannot: exit status
// 1, one line naming the step and the file, run.json "failed". The frame itself was
// committed first; --resume writes its missing VTK files and completes the run.
TEST(VtkOutput, UnwritableVtkFileFailsTheRunAndResumeCompletesIt) {
  const ScratchDir scratch;
  const fs::path config = write_vtk_config(scratch.path());
  const fs::path reference = reference_run(scratch.path(), config);
  const fs::path out = scratch / "run";
  const fs::path obstacle = io::vtk_frame_files(out, 4).contacts;
  fs::create_directories(obstacle);  // a directory where the file's rename must land

  const Outcome outcome = run_simulate(args(config, out), scratch / "logs");
  EXPECT_TRUE(outcome.exited && outcome.exit_code == 1) << outcome.describe();
  EXPECT_EQ(line_count(outcome.err), 1) << outcome.describe();
  EXPECT_NE(outcome.err.find("VTK files of step 4 not saved: " + obstacle.string()),
            std::string::npos)
      << outcome.describe();
  EXPECT_NE(outcome.err.find("Is a directory"), std::string::npos) << outcome.describe();
  const io::RunManifest manifest = io::read_run(out);
  EXPECT_EQ(manifest.status, io::RunStatus::failed);
  EXPECT_NE(manifest.message.find("VTK files of step 4 not saved"), std::string::npos)
      << manifest.message;
  ASSERT_FALSE(manifest.frames.empty());
  EXPECT_EQ(manifest.frames.back().step, 4);
  EXPECT_FALSE(has_vtk_temporary(out));
  EXPECT_EQ(series_steps(io::vtk_dir(out) / "particles.pvd"), (std::vector<int>{0, 2}));

  fs::remove(obstacle);
  const Outcome resumed = run_simulate(args(config, out, true), scratch / "logs");
  EXPECT_TRUE(resumed.exited && resumed.exit_code == 0) << resumed.describe();
  EXPECT_EQ(run_integrity_problem(out), "");
  EXPECT_EQ(run_difference(reference, out), "");
  EXPECT_EQ(vtk_difference(reference, out), "");
}

}  // namespace
}  // namespace gcm::apps::testing
