#pragma once
// Frame files (docs/design.md §3.4): one HDF5 file per load step.
//
// Layout (format "gcm-frame", format_version 1; SI units):
//   root attributes  format (string "gcm-frame"), format_version (int32 = 1), step (int32),
//                    relative_density, z_lower, z_upper, die_radius (m), residual
//                    (float64), law (string), converged (uint8, 0 or 1)
//   particles/       position [N,3] float64 (row k = centre of particle k, m),
//                    radius [N] float64 (m), material [N] int32 (index into run.json
//                    materials)
//   contacts/        i, j [M] int32 (j > i a particle, or a wall id -1 lower punch,
//                    -2 upper punch, -3 die wall), overlap (g, m), nonlocal (gNL, m),
//                    force (P, N), radius (a, m) [M] float64
//
// Validity (checked by both functions): N >= 0 and M >= 0 with consistent sizes;
// positions, radii and contact values finite; radius > 0; material >= 0; die_radius > 0;
// z_lower < z_upper; relative_density >= 0; residual >= 0 (+inf allowed, NaN not);
// step >= 0; law non-empty; contact i in [0, N); force and contact radius >= 0.
//
// HDF5 calls inside io are serialised by a mutex (the Debian library is not built
// thread-safe), so these functions may be called from several threads; they then run
// one at a time.
#include <filesystem>
#include <string>

#include "gcm/core/frame.hpp"

namespace gcm::io {

/// Writes `frame` to `file` atomically: the data go to FILE.tmp, which is closed,
/// fsync'ed and renamed to FILE, so FILE is never a partial frame and a previous FILE
/// survives a failed write. The bytes depend on the frame only (HDF5's object
/// modification times are off): equal frames give equal files, so the run.json
/// checksums of two runs can be compared. O(N + M). Throws IoError when the file system
/// refuses (FILE.tmp is then removed) and std::invalid_argument for an invalid frame (a
/// bug in the caller; such a frame could not be read back).
void write_frame(const std::filesystem::path& file, const Frame& frame);

/// Reads and validates a frame file. Throws InputError naming the file and the attribute
/// or dataset for: a missing file, a file that is not HDF5, a truncated or corrupt file,
/// another format or version, missing or mistyped data, shapes that disagree, and any
/// violation of the validity rules above. O(N + M).
Frame read_frame(const std::filesystem::path& file);

/// SHA-256 of the file's bytes as 64 lowercase hex digits (OpenSSL EVP). O(file size),
/// read in 1 MiB blocks. Throws IoError when the file cannot be read.
std::string file_checksum(const std::filesystem::path& file);

}  // namespace gcm::io
