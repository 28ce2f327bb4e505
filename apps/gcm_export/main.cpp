// gcm-export-vtk: writes the ParaView files of an existing run (io/vtk_writer.hpp),
// the same files gcm-simulate writes itself with "output": {"vtk": true}.
#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cli/number_option.hpp"
#include "cli/program.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_manifest.hpp"
#include "gcm/io/vtk_writer.hpp"

namespace {

constexpr std::string_view kSynopsis =
    R"(usage: gcm-export-vtk RUN_DIR [--every K]

Writes RUN_DIR/vtk/: per frame particles-NNNNNN.vtu (spheres), contacts-NNNNNN.vtu
(contacts as lines) and walls-NNNNNN.vtp (punches and die), and the series
particles.pvd, contacts.pvd and walls.pvd (timestep = step) that ParaView opens.
Frames are checked against their run.json checksums first. Existing VTK files are
replaced.
)";

const gcm::cli::CommandLine kCommandLine{
    .program = "gcm-export-vtk",
    .synopsis = kSynopsis,
    .options = {{"--every", "K",
                 "export every K-th frame recorded in run.json (the first, the (K+1)-th,\n"
                 "...) and always the last one; the default is every frame"}},
    .epilogue = "",
    .help_column = 13,
    .most_positionals = 1};

std::uintmax_t size_or_zero(const std::filesystem::path& file) {
  std::error_code ignored;
  const std::uintmax_t size = std::filesystem::file_size(file, ignored);
  return ignored ? 0 : size;
}

// Frame `record` of the run in `run_dir`, checked against its record and the run's
// `material_count` (throws InputError naming the file).
gcm::Frame read_checked_frame(const std::filesystem::path& run_dir,
                              const gcm::io::FrameRecord& record, std::size_t material_count) {
  const std::filesystem::path file = run_dir / record.file;
  // The checksum first: a damaged frame is then reported as such, not by whichever
  // dataset the damage happens to hit.
  if (!std::filesystem::exists(file)) {
    throw gcm::InputError(fmt::format("{}: listed in run.json but missing", file.string()));
  }
  if (gcm::io::file_checksum(file) != record.checksum) {
    throw gcm::InputError(
        fmt::format("{}: the file does not match its checksum in run.json", file.string()));
  }
  gcm::Frame frame = gcm::io::read_frame(file);
  if (frame.step != record.step) {
    throw gcm::InputError(fmt::format("{}: step {} in the file, {} in run.json", file.string(),
                                      frame.step, record.step));
  }
  for (std::size_t p = 0; p < frame.packing.material.size(); ++p) {
    if (static_cast<std::size_t>(frame.packing.material[p]) >= material_count) {
      throw gcm::InputError(
          fmt::format("{}: particle {}: material {} but run.json lists {} materials", file.string(),
                      p, frame.packing.material[p], material_count));
    }
  }
  return frame;
}

// The export the command line asks for (throws UsageError, InputError, IoError).
int export_vtk(const gcm::cli::Arguments& arguments) {
  int every = 1;
  if (const auto text = arguments.value("--every")) {
    every = gcm::cli::parse_number("--every", *text, 1, 1000000, "an integer >= 1");
  }
  if (arguments.positionals().empty()) throw gcm::cli::UsageError("RUN_DIR is required");
  const std::filesystem::path run_dir = arguments.positionals().front();

  const gcm::io::RunManifest manifest = gcm::io::read_run(run_dir);
  if (manifest.frames.empty()) {
    throw gcm::InputError(fmt::format("{}: the run has no frames", run_dir.string()));
  }
  std::vector<gcm::Material> materials;
  for (const auto& entry : manifest.config.particles.materials) {
    materials.push_back(entry.material);
  }

  std::vector<gcm::io::FrameRecord> exported;
  std::uintmax_t bytes = 0;
  const std::size_t count = manifest.frames.size();
  for (std::size_t k = 0; k < count; ++k) {
    if (k % static_cast<std::size_t>(every) != 0 && k + 1 != count) continue;
    const gcm::io::FrameRecord& record = manifest.frames[k];
    const gcm::Frame frame = read_checked_frame(run_dir, record, materials.size());
    gcm::io::write_vtk_frame(run_dir, frame, materials);
    const gcm::io::VtkFrameFiles files = gcm::io::vtk_frame_files(run_dir, record.step);
    bytes +=
        size_or_zero(files.particles) + size_or_zero(files.contacts) + size_or_zero(files.walls);
    exported.push_back(record);
  }
  // Only the exported frames: stale files of an earlier export with another --every
  // must not reappear in the series.
  gcm::io::write_vtk_series(run_dir, exported);
  fmt::print(stderr, "gcm-export-vtk: {} of {} frames, {:.1f} MB in {}\n", exported.size(), count,
             static_cast<double>(bytes) / 1e6, gcm::io::vtk_dir(run_dir).string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return gcm::cli::run_program(kCommandLine, argc, argv, export_vtk);
}
