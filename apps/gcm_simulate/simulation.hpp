#pragma once
// A run of gcm-simulate: bed, frame 0, the load steps, each frame committed to the run
// directory as soon as it is complete.
#include <filesystem>

#include "gcm/core/config.hpp"
#include "progress.hpp"

namespace gcm::apps {

struct SimulationRequest {
  SimulationConfig config;
  std::filesystem::path out;
  bool resume = false;
  int threads = 0;  ///< from --threads, 0: the config's (0 there: all cores)
};

/// Runs or resumes a simulation; with config.output.vtk also the ParaView files of every
/// written frame (io/vtk_writer.hpp), which --resume makes consistent with the frames
/// kept (io::reconcile_vtk). Returns 0 when complete, 1 when a step failed (run.json
/// says why). Throws InputError for bad input and IoError for the file system. An error
/// once the run directory exists is first recorded in run.json (status "failed" with the
/// message) as far as the file system allows, and the exception's message says whether
/// it was. Frames are written atomically, so a failed run keeps its complete frames only.
int run_simulation(const SimulationRequest& request, Progress& progress);

}  // namespace gcm::apps
