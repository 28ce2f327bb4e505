#pragma once
// The names of the VTK files (layout in gcm/io/vtk_writer.hpp), in one place for the
// writer that gives them and the reconciliation that recognises them.
#include <array>
#include <filesystem>
#include <string_view>

#include "gcm/io/vtk_writer.hpp"

namespace gcm::io::detail {

/// One of the three series: frame files STEM-NNNNNN.EXTENSION, the series STEM.pvd.
struct VtkSeriesName {
  std::string_view stem;
  std::string_view extension;
  std::filesystem::path VtkFrameFiles::*file;  ///< its file in VtkFrameFiles
};

/// The series in the order they are written.
inline constexpr std::array<VtkSeriesName, 3> kVtkSeriesNames{{
    {.stem = "particles", .extension = ".vtu", .file = &VtkFrameFiles::particles},
    {.stem = "contacts", .extension = ".vtu", .file = &VtkFrameFiles::contacts},
    {.stem = "walls", .extension = ".vtp", .file = &VtkFrameFiles::walls},
}};

/// The digits of a frame file's step (vtk_frame_files: at least six, zero-padded).
inline constexpr int kVtkStepDigits = 6;

}  // namespace gcm::io::detail
