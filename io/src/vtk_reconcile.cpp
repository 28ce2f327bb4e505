#include "gcm/io/vtk_reconcile.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <set>
#include <string_view>
#include <system_error>

#include "gcm/core/error.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/vtk_writer.hpp"
#include "vtk_names.hpp"

namespace gcm::io {
namespace {

namespace fs = std::filesystem;

// True for the names write_vtk_frame and write_vtk_series give (and their temporaries).
bool is_vtk_output_name(std::string_view name) {
  if (name.ends_with(".tmp")) name.remove_suffix(4);
  for (const detail::VtkSeriesName& series : detail::kVtkSeriesNames) {
    if (name.size() == series.stem.size() + 4 && name.starts_with(series.stem) &&
        name.ends_with(".pvd")) {
      return true;
    }
    const std::size_t affixes = series.stem.size() + 1 + series.extension.size();
    if (name.size() > affixes && name.starts_with(series.stem) && name[series.stem.size()] == '-' &&
        name.ends_with(series.extension)) {
      const std::string_view digits = name.substr(series.stem.size() + 1, name.size() - affixes);
      return digits.find_first_not_of("0123456789") == std::string_view::npos;
    }
  }
  return false;
}

// Removes the files of vtk/ that the writer would give but an uninterrupted run would not
// hold (the series and the frame files of the recorded frames are kept).
void remove_strays(const RunDirectory& run, const std::function<void(const std::string&)>& note) {
  std::set<std::string> expected;
  for (const detail::VtkSeriesName& series : detail::kVtkSeriesNames) {
    expected.insert(std::string(series.stem) + ".pvd");
  }
  for (const FrameRecord& record : run.manifest().frames) {
    const VtkFrameFiles files = vtk_frame_files(run.dir(), record.step);
    for (const detail::VtkSeriesName& series : detail::kVtkSeriesNames) {
      expected.insert((files.*series.file).filename().string());
    }
  }
  const fs::path vtk = vtk_dir(run.dir());
  std::error_code error;
  if (!fs::is_directory(vtk, error)) return;
  std::vector<fs::path> strays;
  fs::directory_iterator entries(vtk, error);
  if (error) throw IoError(vtk.string() + ": cannot list: " + error.message());
  for (const fs::directory_entry& entry : entries) {
    const std::string name = entry.path().filename().string();
    if (is_vtk_output_name(name) && !expected.contains(name)) strays.push_back(entry.path());
  }
  for (const fs::path& stray : strays) {
    if (!fs::remove(stray, error) && error) {
      throw IoError(stray.string() + ": cannot remove: " + error.message());
    }
    note("removed stray file " + stray.string());
  }
}

}  // namespace

void reconcile_vtk(const RunDirectory& run, const std::vector<Material>& materials,
                   const std::function<void(const std::string&)>& note) {
  remove_strays(run, note);
  for (const FrameRecord& record : run.manifest().frames) {
    const VtkFrameFiles files = vtk_frame_files(run.dir(), record.step);
    if (fs::exists(files.particles) && fs::exists(files.contacts) && fs::exists(files.walls)) {
      continue;
    }
    write_vtk_frame(run.dir(), read_frame(run.dir() / record.file), materials);
    note(fmt::format("wrote the missing VTK files of step {}", record.step));
  }
  write_vtk_series(run.dir(), run.manifest().frames);
}

}  // namespace gcm::io
