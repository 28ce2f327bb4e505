#pragma once
// Where a run's numbers came from: the build and the start of the run, recorded in
// run.json (docs/design.md §3.3).
#include <chrono>
#include <cstdint>
#include <string>

namespace gcm::io {

struct Provenance {
  std::string gcm_version{};  ///< GCM_VERSION of the build, "unknown" when not defined
  std::string git_commit{};   ///< commit at build time (12 hex, "-dirty" if changed), or "unknown"
  std::string compiler{};     ///< compiler and version, e.g. "GCC 12.2.0"
  int threads = 0;            ///< worker threads the run used, >= 1 (0 = not recorded)
  std::string start_time{};   ///< ISO 8601 UTC, e.g. "2024-05-01T12:34:56Z"
  std::uint64_t seed = 0;     ///< bed.seed of a ballistic bed (0 for a file bed)
};

/// The provenance of a run of this build starting now.
Provenance current_provenance(int threads, std::uint64_t seed);

/// The version (GCM_VERSION of io) and the commit read at build time, or "unknown".
std::string gcm_version();
std::string gcm_git_commit();
/// The compiler that built io, e.g. "GCC 12.2.0" or "clang 14.0.6".
std::string compiler_description();
/// `time` as ISO 8601 UTC to the second: "2024-05-01T12:34:56Z".
std::string utc_timestamp(std::chrono::system_clock::time_point time);

}  // namespace gcm::io
