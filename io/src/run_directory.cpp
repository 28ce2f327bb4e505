// Creating, appending to and resuming a run directory (layout in run_directory.hpp).
#include "gcm/io/run_directory.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "atomic_file.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/frame_io.hpp"

namespace gcm::io {
namespace {

namespace fs = std::filesystem;

void make_directories(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw IoError(dir.string() + ": cannot create the directory: " + error.message());
  if (!fs::is_directory(dir, error))
    throw IoError(dir.string() + ": exists and is not a directory");
}

void remove_file(const fs::path& file, std::vector<fs::path>& removed) {
  std::error_code error;
  if (!fs::remove(file, error) && error) {
    throw IoError(file.string() + ": cannot remove: " + error.message());
  }
  removed.push_back(file);
}

// "frame-" digits ".h5": the names frame_file_name gives, and only those are ever removed.
bool is_frame_file_name(const std::string& name) {
  constexpr std::string_view kPrefix = "frame-";
  constexpr std::string_view kSuffix = ".h5";
  if (!name.starts_with(kPrefix) || !name.ends_with(kSuffix)) return false;
  const std::string_view digits =
      std::string_view(name).substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
  return !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos;
}

/// Why a listed frame cannot be trusted, or "" when it is intact.
std::string frame_damage(const fs::path& file, const std::string& checksum) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) return "missing";
  try {
    if (file_checksum(file) != checksum) return "checksum mismatch (truncated or corrupt)";
  } catch (const IoError& failure) {
    return failure.what();
  }
  return {};
}

void require_finite(double value, const char* name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("append_frame: ") + name + " must be finite");
  }
}

}  // namespace

WallForces wall_forces(const ContactSet& contacts) {
  WallForces forces;
  for (std::size_t c = 0; c < contacts.j.size(); ++c) {
    switch (contacts.j[c]) {
      case kUpperPunch:
        forces.upper_punch += contacts.force[c];
        break;
      case kLowerPunch:
        forces.lower_punch += contacts.force[c];
        break;
      case kDieWall:
        forces.die_wall += contacts.force[c];
        break;
      default:
        break;
    }
  }
  return forces;
}

RunDirectory::RunDirectory(std::filesystem::path dir, RunLock lock, RunManifest manifest)
    : dir_(std::move(dir)), lock_(std::move(lock)), manifest_(std::move(manifest)) {}

RunDirectory RunDirectory::create(const std::filesystem::path& dir, const SimulationConfig& config,
                                  const Provenance& provenance, const LawTraits& law_traits) {
  make_directories(dir);
  RunLock lock(dir);  // before looking: a concurrent create must fail on the lock
  std::error_code error;
  if (fs::exists(run_file(dir), error)) {
    throw InputError(dir.string() +
                     ": already holds a run (run.json); continue it with --resume or choose "
                     "another output directory");
  }
  const fs::path frames = dir / "frames";
  make_directories(frames);
  if (!fs::is_empty(frames, error)) {
    throw InputError(frames.string() + ": not empty; choose an empty output directory");
  }
  RunManifest manifest;
  manifest.config = config;
  manifest.provenance = provenance;
  manifest.law_traits = law_traits;
  RunDirectory run(dir, std::move(lock), std::move(manifest));
  run.save();
  return run;
}

ResumedRun RunDirectory::resume(const std::filesystem::path& dir) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw InputError(dir.string() + ": no such run directory");
  RunLock lock(dir);
  RunManifest manifest = read_run(dir);
  ResumeReport report;

  // A run continues from a consistent prefix: everything after the first bad frame goes.
  std::vector<FrameRecord> kept;
  for (const FrameRecord& record : manifest.frames) {
    if (!report.dropped.empty()) {
      report.dropped.push_back(record.file + ": after an earlier bad frame");
      continue;
    }
    const std::string damage = frame_damage(dir / record.file, record.checksum);
    if (damage.empty()) {
      kept.push_back(record);
    } else {
      report.dropped.push_back(record.file + ": " + damage);
    }
  }
  report.complete = manifest.status == RunStatus::complete && report.dropped.empty();
  manifest.frames = std::move(kept);

  // Temporary files are writes a crash interrupted; unlisted frames were renamed but never
  // recorded (or were just dropped). Both will be written again.
  const fs::path run_temporary = detail::temporary_path(run_file(dir));
  if (fs::exists(run_temporary, error)) remove_file(run_temporary, report.removed);
  const fs::path frames = dir / "frames";
  make_directories(frames);
  std::set<std::string> listed;
  for (const FrameRecord& record : manifest.frames) {
    listed.insert(fs::path(record.file).filename().string());
  }
  std::vector<fs::path> strays;
  fs::directory_iterator entries(frames, error);
  if (error) throw IoError(frames.string() + ": cannot list: " + error.message());
  for (const fs::directory_entry& entry : entries) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file(error) || error) continue;
    if (name.ends_with(".tmp") || (is_frame_file_name(name) && !listed.contains(name))) {
      strays.push_back(entry.path());
    }
  }
  std::sort(strays.begin(), strays.end());
  for (const fs::path& stray : strays) remove_file(stray, report.removed);

  if (!report.complete) {
    manifest.status = RunStatus::running;
    manifest.message.clear();
  }
  if (!manifest.frames.empty()) report.last_step = manifest.frames.back().step;
  RunDirectory run(dir, std::move(lock), std::move(manifest));
  run.save();
  return ResumedRun{.run = std::move(run), .report = std::move(report)};
}

std::optional<int> RunDirectory::last_step() const {
  if (manifest_.frames.empty()) return std::nullopt;
  return manifest_.frames.back().step;
}

FrameRecord RunDirectory::commit_frame(const Frame& frame, const FrameStatistics& statistics) {
  if (const auto last = last_step(); last && frame.step <= *last) {
    throw std::invalid_argument("commit_frame: step " + std::to_string(frame.step) +
                                " is not after the last recorded step " + std::to_string(*last));
  }
  if (statistics.iterations < 0 || statistics.nonlocal_iterations < 0 ||
      statistics.linear_iterations < 0 || statistics.relaxation_iterations < 0 ||
      statistics.beyond_reach_contacts < 0 || statistics.clamped_angles < 0 ||
      !(statistics.deepest_closed_gap >= 0.0) || !std::isfinite(statistics.deepest_closed_gap) ||
      !(statistics.seconds >= 0.0) || !std::isfinite(statistics.seconds)) {
    throw std::invalid_argument("commit_frame: statistics must be finite and >= 0");
  }
  const fs::path file = frame_path(dir_, frame.step);
  write_frame(file, frame);
  const WallForces forces = wall_forces(frame.contacts);
  const FrameRecord record{.step = frame.step,
                           .file = frame_file_name(frame.step),
                           .checksum = file_checksum(file),
                           .relative_density = frame.relative_density,
                           .z_lower = frame.die.z_lower,
                           .z_upper = frame.die.z_upper,
                           .upper_punch_force = forces.upper_punch,
                           .lower_punch_force = forces.lower_punch,
                           .wall_force = forces.die_wall,
                           .iterations = statistics.iterations,
                           .nonlocal_iterations = statistics.nonlocal_iterations,
                           .linear_iterations = statistics.linear_iterations,
                           .relaxation_iterations = statistics.relaxation_iterations,
                           .beyond_reach_contacts = statistics.beyond_reach_contacts,
                           .deepest_closed_gap = statistics.deepest_closed_gap,
                           .clamped_angles = statistics.clamped_angles,
                           .residual = frame.residual,
                           .converged = frame.converged,
                           .seconds = statistics.seconds};
  append_frame(record);
  return record;
}

void RunDirectory::append_frame(const FrameRecord& record) {
  if (const auto last = last_step(); last && record.step <= *last) {
    throw std::invalid_argument("append_frame: step " + std::to_string(record.step) +
                                " is not after the last recorded step " + std::to_string(*last));
  }
  if (record.step < 0 || record.file != frame_file_name(record.step)) {
    throw std::invalid_argument("append_frame: file must be frame_file_name(step)");
  }
  if (!is_checksum(record.checksum)) {
    throw std::invalid_argument("append_frame: checksum must come from file_checksum");
  }
  require_finite(record.relative_density, "relative_density");
  require_finite(record.z_lower, "z_lower");
  require_finite(record.z_upper, "z_upper");
  require_finite(record.upper_punch_force, "upper_punch_force");
  require_finite(record.lower_punch_force, "lower_punch_force");
  require_finite(record.wall_force, "wall_force");
  require_finite(record.seconds, "seconds");
  if (record.iterations < 0 || record.nonlocal_iterations < 0 || record.seconds < 0.0) {
    throw std::invalid_argument("append_frame: iterations and seconds must be >= 0");
  }
  manifest_.frames.push_back(record);
  try {
    save();
  } catch (...) {
    manifest_.frames.pop_back();  // keep memory and disk in agreement
    throw;
  }
}

void RunDirectory::set_status(RunStatus status, std::string message) {
  const RunStatus previous_status = manifest_.status;
  std::string previous_message = std::move(manifest_.message);
  manifest_.status = status;
  manifest_.message = std::move(message);
  try {
    save();
  } catch (...) {
    manifest_.status = previous_status;
    manifest_.message = std::move(previous_message);
    throw;
  }
}

void RunDirectory::save() const {
  detail::write_file_atomically(run_file(dir_), run_to_json(manifest_));
}

}  // namespace gcm::io
