#pragma once
// The VTK files of a run made consistent with its frames after an interruption: they
// are derived data (gcm/io/vtk_writer.hpp), so whatever a kill left in vtk/ can be put
// right from the frames.
#include <functional>
#include <string>
#include <vector>

#include "gcm/core/material.hpp"
#include "gcm/io/run_directory.hpp"

namespace gcm::io {

/// Makes vtk/ of `run` what an uninterrupted run would have written up to its last
/// recorded frame: a kill may have come between a frame's commit and its VTK files, or
/// during a VTK write (a temporary is left), and frames dropped by a resume may have left
/// their VTK files behind. Stray files go (only names the writer gives, and their
/// temporaries: vtk/ may also hold a user's own files), missing ones are written again
/// from the frames (whose checksums the resume has verified), and the series are
/// rewritten. `note` is told of every file removed ("removed stray file PATH") and every
/// frame rewritten ("wrote the missing VTK files of step N"). O(frames + files in vtk/)
/// besides the frames rewritten. Throws IoError when the file system refuses.
void reconcile_vtk(const RunDirectory& run, const std::vector<Material>& materials,
                   const std::function<void(const std::string&)>& note);

}  // namespace gcm::io
