#pragma once
// ParaView output of a run: VTK XML files per frame and .pvd series over the run.
//
// Layout, inside a run directory DIR (SI units throughout: m, N):
//
//   DIR/vtk/particles-NNNNNN.vtu  UnstructuredGrid, one point and one VTK_VERTEX cell per
//                                 sphere. Points: centres. PointData:
//                                   id            Int32    particle index in the frame
//                                   radius        Float64  m
//                                   material      Int32    index into run.json materials
//                                   coordination  Int32    active particle-particle contacts
//                                   wall_contacts Int32    active particle-wall contacts
//                                   net_force     Float64  [3], N: sum of the contact forces
//                                                 on the sphere (see below), at most the
//                                                 frame's residual x mean contact force:
//                                                 a map of the equilibrium error
//   DIR/vtk/contacts-NNNNNN.vtu   UnstructuredGrid, one VTK_LINE cell per active contact,
//                                 in ContactSet order. Points 0..N-1 are the centres, then
//                                 one point per wall contact: the foot of the centre on the
//                                 wall. A pair i-j is the line centre i - centre j, a wall
//                                 contact the line centre - foot. CellData:
//                                   force         Float64  P, N
//                                   overlap       Float64  g, m
//                                   nonlocal      Float64  gNL, m
//                                   radius        Float64  contact radius a, m
//                                   kind          Int32    0 pair, 1 lower punch,
//                                                          2 upper punch, 3 die wall
//                                   force_ratio   Float64  P / mean pair force (0 when the
//                                                          frame has no pair contact)
//                                   i, j          Int32    as in the frame (j < 0: wall id)
//   DIR/vtk/walls-NNNNNN.vtp      PolyData: the lower and upper punch discs (at z_lower,
//                                 z_upper) and the die cylinder between them as
//                                 kWallSegments quads, all of the die radius; polygon
//                                 normals point out of the die. CellData: kind (1, 2, 3 as
//                                 above), wall_force (total force on that wall, N),
//                                 pressure (wall_force / area, Pa).
//   DIR/vtk/particles.pvd, contacts.pvd, walls.pvd
//                                 Collections with timestep = step, one DataSet per frame
//                                 and a comment giving its relative density.
//
// Every .vtu/.vtp also carries FieldData (inline ASCII): step, relative_density, z_lower,
// z_upper, die_radius, residual (left out when not finite), converged (0/1); the
// particles file adds the material table (young_modulus, poisson_ratio: Pa and 1, one
// entry per material index), the contacts file mean_pair_force (N).
//
// Encoding: host byte order (declared in byte_order) raw binary in one
// <AppendedData encoding="raw"> block, header_type UInt64: the smallest form ParaView
// reads (no base64) and exact (Float64: bit for bit the frame's values). Sizes, besides
// a ~2.5 KB head: particles 81 bytes per sphere; contacts 24 per sphere + 65 per contact
// + 24 more per wall contact; walls ~11 KB. 2,000 spheres at rho ~0.8: ~0.8 MB a
// frame; 40,000 spheres with 200,000 contacts: ~18 MB a frame (the HDF5 frame: ~10 MB).
//
// Net force on sphere k: a pair contact (i, j) with force P pushes i along
// (x_i - x_j) / |x_i - x_j| and j the opposite way; the lower punch pushes along +z, the
// upper punch along -z, the die wall along -(x, y, 0) / sqrt(x^2 + y^2). Degenerate
// directions (coincident centres, a centre on the die axis) contribute nothing.
//
// Every file is written atomically (FILE.tmp, fsync, rename), so ParaView watching the
// directory of a running simulation never reads a partial file.
#include <filesystem>
#include <vector>

#include "gcm/core/frame.hpp"
#include "gcm/core/material.hpp"
#include "gcm/io/run_directory.hpp"
#include "gcm/io/run_manifest.hpp"

namespace gcm::io {

/// Polygon resolution of the punch discs and the die cylinder in walls files.
inline constexpr int kWallSegments = 96;

/// The contact kinds of the contacts files' `kind` array.
inline constexpr int kVtkPairContact = 0;
inline constexpr int kVtkLowerPunchContact = 1;
inline constexpr int kVtkUpperPunchContact = 2;
inline constexpr int kVtkDieWallContact = 3;

/// The three files of one frame.
struct VtkFrameFiles {
  std::filesystem::path particles;
  std::filesystem::path contacts;
  std::filesystem::path walls;
};

/// dir / "vtk".
std::filesystem::path vtk_dir(const std::filesystem::path& dir);
/// The files of `step` (>= 0) under vtk_dir(dir), numbered like frame files.
VtkFrameFiles vtk_frame_files(const std::filesystem::path& dir, int step);

/// Net force on every sphere from the frame's contacts, 3 x N, N (rules above). O(N + M).
Eigen::Matrix3Xd contact_net_forces(const Frame& frame);

/// Writes the three files of `frame` (vtk_frame_files(dir, frame.step)), creating
/// vtk_dir(dir) when needed. `materials` is the run's material table (run.json
/// "materials"). O(N + M) time and memory (each file is assembled in memory, then
/// written). Throws std::invalid_argument for an inconsistent frame (sizes that disagree,
/// a contact index out of range, a partner that is neither a later particle nor a wall
/// id, a material index outside `materials`) and IoError when the file system refuses.
void write_vtk_frame(const std::filesystem::path& dir, const Frame& frame,
                     const std::vector<Material>& materials);

/// Rewrites vtk/particles.pvd, contacts.pvd and walls.pvd to list, by increasing step,
/// every record of `frames` whose three VTK files exist (so the series opens in ParaView
/// even when some frames were never exported). Returns how many frames are listed.
/// O(frames). Throws IoError when the file system refuses.
int write_vtk_series(const std::filesystem::path& dir, const std::vector<FrameRecord>& frames);

/// What gcm-simulate does after RunDirectory::commit_frame(frame) when output.vtk is
/// true: write_vtk_frame(run.dir(), frame, materials), then write_vtk_series over the
/// run's records. Throws as those do.
void append_vtk_frame(const RunDirectory& run, const Frame& frame,
                      const std::vector<Material>& materials);

}  // namespace gcm::io
