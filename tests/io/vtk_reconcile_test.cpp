// io::reconcile_vtk on a run whose vtk/ a kill left inconsistent: strays of the writer's
// names go, a user's files stay, missing files come back as the writer wrote them.
#include "gcm/io/vtk_reconcile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "gcm/io/vtk_writer.hpp"
#include "sample_frame.hpp"
#include "sample_run.hpp"
#include "scratch_dir.hpp"

namespace gcm::io {
namespace {

namespace fs = std::filesystem;
using testing::kSmallMaterials;
using testing::new_run;
using testing::read_bytes;
using testing::sample_frame;
using testing::ScratchDir;

// A run of frames 0, 1 and 2 with their VTK files, as gcm-simulate writes it.
RunDirectory run_with_vtk(const fs::path& dir) {
  RunDirectory run = new_run(dir);
  for (const int step : {0, 1, 2}) {
    const Frame frame = sample_frame(step, 5);
    run.commit_frame(frame, {});
    append_vtk_frame(run, frame, kSmallMaterials);
  }
  return run;
}

TEST(VtkReconcile, RemovesStraysKeepsOtherFilesAndRewritesMissingOnes) {
  const ScratchDir scratch;
  const RunDirectory run = run_with_vtk(scratch / "run");
  const fs::path vtk = vtk_dir(run.dir());
  const fs::path missing = vtk_frame_files(run.dir(), 1).contacts;
  const std::string written = read_bytes(missing);
  fs::remove(missing);
  const std::vector<fs::path> strays = {vtk_frame_files(run.dir(), 9).particles,
                                        vtk / "walls-000002.vtp.tmp", vtk / "contacts.pvd.tmp"};
  const std::vector<fs::path> kept = {vtk / "notes.txt", vtk / "particles-final.vtu",
                                      vtk / "particles.vtu", vtk / "walls-000003.vtu"};
  for (const auto* files : {&strays, &kept}) {
    for (const fs::path& file : *files)
      scratch.write(fs::relative(file, scratch.path()).string(), "x");
  }

  std::vector<std::string> notes;
  reconcile_vtk(run, kSmallMaterials, [&](const std::string& note) { notes.push_back(note); });

  for (const fs::path& file : strays) EXPECT_FALSE(fs::exists(file)) << file;
  for (const fs::path& file : kept) EXPECT_TRUE(fs::exists(file)) << file;
  EXPECT_EQ(read_bytes(missing), written);
  ASSERT_EQ(notes.size(), strays.size() + 1);
  EXPECT_EQ(notes.back(), "wrote the missing VTK files of step 1");
  for (const fs::path& file : strays) {
    EXPECT_NE(std::find(notes.begin(), notes.end(), "removed stray file " + file.string()),
              notes.end())
        << file;
  }
  EXPECT_NE(read_bytes(vtk / "contacts.pvd").find(missing.filename().string()), std::string::npos);
}

TEST(VtkReconcile, RunWithoutVtkDirectoryGetsEveryFile) {
  const ScratchDir scratch;
  const RunDirectory run = run_with_vtk(scratch / "run");
  fs::remove_all(vtk_dir(run.dir()));
  std::vector<std::string> notes;
  reconcile_vtk(run, kSmallMaterials, [&](const std::string& note) { notes.push_back(note); });
  EXPECT_EQ(notes.size(), 3u);
  for (const int step : {0, 1, 2}) {
    EXPECT_TRUE(fs::exists(vtk_frame_files(run.dir(), step).walls)) << step;
  }
  EXPECT_TRUE(fs::exists(vtk_dir(run.dir()) / "particles.pvd"));
}

}  // namespace
}  // namespace gcm::io
