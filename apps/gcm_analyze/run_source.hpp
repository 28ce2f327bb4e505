#pragma once
// A run directory opened for analysis: its manifest (io) turned into the analysis's
// RunInfo, and a frame loader that checks every frame against run.json.
#include <filesystem>
#include <string>

#include "gcm/analysis/run_analysis.hpp"
#include "gcm/core/frame.hpp"
#include "gcm/io/run_manifest.hpp"

namespace gcm::apps {

struct RunSource {
  std::filesystem::path dir;
  io::RunManifest manifest;
  analysis::RunInfo info;

  int frame_count() const { return static_cast<int>(manifest.frames.size()); }
  /// Reads frame k of run.json's list and checks it against its record: checksum, step,
  /// density, punch positions, convergence flag, law, die radius and material indices.
  /// The materials of run.json are filled in. Throws InputError naming the file.
  Frame load(int k) const;
};

/// Reads dir/run.json (InputError if missing or malformed).
RunSource open_run(const std::filesystem::path& dir, analysis::RunRole role);

}  // namespace gcm::apps
