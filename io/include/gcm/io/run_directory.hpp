#pragma once
// A run directory opened for writing by gcm-simulate (docs/design.md §3.3):
//
//   DIR/run.json                  manifest (run_manifest.hpp), rewritten atomically
//   DIR/frames/frame-NNNNNN.h5    one frame per recorded step (frame_io.hpp)
//   DIR/.lock                     flock held while a process writes the run (run_lock.hpp)
//
// Usage (gcm-simulate):
//   auto run = gcm::io::RunDirectory::create(out, config, gcm::io::current_provenance(t, seed),
//   law->traits()); for (each step) run.commit_frame(frame, {.iterations = ..., .seconds = ...});
//   run.set_status(gcm::io::RunStatus::complete);
// and on --resume:
//   auto [run, report] = gcm::io::RunDirectory::resume(out);
//   // continue after report.last_step (or from scratch when it is empty)
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gcm/core/config.hpp"
#include "gcm/core/frame.hpp"
#include "gcm/io/provenance.hpp"
#include "gcm/io/run_lock.hpp"
#include "gcm/io/run_manifest.hpp"

namespace gcm::io {

/// What a frame record needs beyond the frame itself: solver statistics of the step.
struct FrameStatistics {
  int iterations = 0;             ///< equilibrium iterations of the step, >= 0
  int nonlocal_iterations = 0;    ///< nonlocal fixed-point iterations of the step, >= 0
  int linear_iterations = 0;      ///< conjugate-gradient iterations of the step, >= 0
  int relaxation_iterations = 0;  ///< FIRE iterations of the step, >= 0
  /// Nonlocal law: active contacts beyond the law's reach, >= 0 (solver::ReachUse).
  int beyond_reach_contacts = 0;
  double deepest_closed_gap = 0.0;  ///< largest -g of an active contact, m, >= 0
  int clamped_angles = 0;           ///< clamped compliance entries (StepReport), >= 0
  double seconds = 0.0;             ///< wall-clock time of the step, s, >= 0
};

/// The punch and wall forces of a frame: sums of contact forces P over the contacts
/// with partner kUpperPunch, kLowerPunch and kDieWall, N. O(M).
struct WallForces {
  double upper_punch = 0.0;
  double lower_punch = 0.0;
  double die_wall = 0.0;
};
WallForces wall_forces(const ContactSet& contacts);

struct ResumeReport;
struct ResumedRun;

/// Exclusive, crash-safe writing of one run directory. Holds the directory's RunLock
/// for its lifetime. Every change of the manifest rewrites run.json atomically
/// (temporary file, fsync, rename). Move-only.
class RunDirectory {
 public:
  /// Starts a run: creates DIR and DIR/frames, takes the lock, writes run.json with
  /// status "running" and no frames. Throws InputError when DIR already holds a run
  /// (run.json present or DIR/frames not empty: use resume); IoError when the lock is
  /// held by another process or the file system refuses.
  /// `law_traits` are those of config.law.type (solver::ContactLaw::traits()).
  static RunDirectory create(const std::filesystem::path& dir, const SimulationConfig& config,
                             const Provenance& provenance, const LawTraits& law_traits);

  /// Reopens a run for --resume: takes the lock, reads run.json, verifies the checksum of
  /// every listed frame in step order and keeps the records up to the last frame before
  /// the first missing, truncated or corrupt one (the later records are dropped: the
  /// run continues from a consistent prefix). Removes stray temporary files (*.tmp) and
  /// frame files no kept record lists, then rewrites run.json. The status becomes
  /// "running" unless the run was complete with every frame intact. O(total frame
  /// bytes). Throws InputError (no run.json, malformed run.json), IoError (lock held,
  /// file system).
  static ResumedRun resume(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  const RunManifest& manifest() const { return manifest_; }
  /// The step of the last recorded frame; empty before the first.
  std::optional<int> last_step() const;

  /// Writes `frame` to frame_path(dir, frame.step) atomically, checksums it and appends
  /// its record (forces from wall_forces, the rest from the frame and `statistics`).
  /// Throws IoError (file system), std::invalid_argument (frame.step not after
  /// last_step, invalid frame or statistics).
  FrameRecord commit_frame(const Frame& frame, const FrameStatistics& statistics);

  /// Appends a record whose frame file is already in place and rewrites run.json.
  /// Throws std::invalid_argument when record.step is not after last_step, record.file
  /// is not frame_file_name(record.step), or a number other than residual is not finite.
  void append_frame(const FrameRecord& record);

  /// Sets the status (and message, for "failed") and rewrites run.json.
  void set_status(RunStatus status, std::string message = {});

 private:
  RunDirectory(std::filesystem::path dir, RunLock lock, RunManifest manifest);
  void save() const;

  std::filesystem::path dir_;
  RunLock lock_;
  RunManifest manifest_;
};

/// What resume found and did.
struct ResumeReport {
  std::optional<int> last_step{};      ///< last intact frame kept; empty: start from scratch
  bool complete = false;               ///< the run was complete and every frame intact
  std::vector<std::string> dropped{};  ///< one line per dropped record: its file and why
  std::vector<std::filesystem::path> removed{};  ///< stray files deleted
};

struct ResumedRun {
  RunDirectory run;
  ResumeReport report{};
};

}  // namespace gcm::io
