#pragma once
// Importing and exporting sphere packings (docs/design.md §3.2, "Packing import").
//
// Three text formats, recognised by content (not by file name):
//
//   CSV: a header naming the columns, in any order: x, y, z, r (required, m) and
//   material (optional, 0-based index into the config's particles.materials; 0 when
//   absent). One particle per line, comma separated. Blank lines and lines starting
//   with '#' are skipped. Unknown or repeated columns are errors.
//
//     x,y,z,r,material
//     0.001,0.002,0.000125,0.000125,0
//
//   LAMMPS / LIGGGHTS text dump (`dump custom`, units si): the first non-blank line is
//   an "ITEM:" (TIMESTEP, or UNITS / TIME of dump_modify). Columns are taken by name
//   from "ITEM: ATOMS ...", in any order:
//     id                 required; particles are sorted by id (the file's order is free)
//     x y z              positions, m; per axis the first present of x, xu (unwrapped),
//                        xs, xsu (scaled: lo + xs (hi - lo) from that snapshot's
//                        ITEM: BOX BOUNDS, tilt factors included for triclinic boxes)
//     radius             m, or diameter (halved)
//     type               optional, 1-based: materials[type - 1]; material 0 when absent
//   Other columns (vx, fx, omegax, mass, c_..., f_..., v_...) are ignored. Sections
//   TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS, ATOMS, and UNITS (must be si) and TIME as
//   written by dump_modify. A file may hold several snapshots: the last is read, or the
//   one whose TIMESTEP is PackingReadOptions::dump_step (bed.dump_step). Every snapshot
//   is checked, not only the one read.
//
//   LAMMPS data file (read_data / write_data, atom_style sphere, LIGGGHTS' granular):
//   line 1 is a title; the header must give "N atoms"; the section "Atoms" (or
//   "Atoms # sphere") holds "id type diameter density x y z" and optionally the image
//   flags "ix iy iz", which must be 0. type maps to materials[type - 1]; particles are
//   sorted by id; other sections (Velocities, Masses, ...) are skipped. Recognised by a
//   line "Atoms" after the title.
//
// Every error is an InputError naming the file and line, e.g.
//   bed.csv:17: column 'r': not a number 'abc'
// for: an unreadable or empty file, NUL bytes, a missing or unknown column, a wrong
// field count, text in a number, non-finite values, a radius <= 0, a material index or
// atom type out of range, a duplicate atom id, a NUMBER OF ATOMS that disagrees with
// the atom lines, a file without particles, scaled coordinates without box bounds, a
// dump_step that no snapshot has (the message lists the file's timesteps) or that
// several have, a dump_step given for a CSV or data file; in data files, an atom style
// other than sphere, an atom count that disagrees with the header, non-zero image flags.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gcm/core/material.hpp"
#include "gcm/core/packing.hpp"

namespace gcm::io {

/// Default for check_packing_in_die: overlaps up to 1 % of the smaller radius are
/// accepted, as left by DEM deposition codes with stiff but finite contacts.
inline constexpr double kDefaultOverlapToleranceRadii = 1e-2;

/// A packing and the line each particle came from (1-based), for error messages.
struct PackingFile {
  Packing packing{};
  std::vector<int> lines{};  ///< lines[k]: line of particle k in the file
};

/// How to read a packing file.
struct PackingReadOptions {
  /// LAMMPS dumps: the TIMESTEP of the snapshot to read (>= 0); empty: the last one.
  /// Must be empty for CSV and data files.
  std::optional<std::uint64_t> dump_step{};
};

/// Reads a CSV, LAMMPS dump or LAMMPS data file (see above); packing.materials =
/// materials (at least one). O(N log N) for LAMMPS files (sorting by id), O(N) for CSV.
/// Throws InputError.
PackingFile read_packing_file(const std::filesystem::path& file,
                              const std::vector<Material>& materials,
                              const PackingReadOptions& options = {});

/// read_packing_file without the line numbers.
Packing read_packing(const std::filesystem::path& file, const std::vector<Material>& materials,
                     const PackingReadOptions& options = {});

/// Rejects a packing that does not fit its die: a particle escaping the die wall
/// (r_i + R_i > die_radius + tolerance x R_i, r_i its distance from the axis), or two
/// particles overlapping by more than tolerance x the smaller radius. Particles are
/// named by their line in `source` when `lines` is given (e.g. PackingFile::lines),
/// otherwise by their 0-based index. The first offender is named, with the number of
/// offenders in all. O(N) expected: a hash grid of cells 2 max R wide.
/// Throws InputError; std::invalid_argument when die_radius <= 0 or tolerance < 0.
void check_packing_in_die(const Packing& packing, double die_radius, double overlap_tolerance_radii,
                          const std::string& source, std::span<const int> lines = {});

/// Rejects particles reaching below z_lower or above z_upper by more than
/// tolerance x R_i (the punches of bed.z_lower / bed.z_upper). O(N). Throws InputError;
/// std::invalid_argument when z_lower >= z_upper or tolerance < 0.
void check_packing_between_punches(const Packing& packing, double z_lower, double z_upper,
                                   double overlap_tolerance_radii, const std::string& source,
                                   std::span<const int> lines = {});

/// Writes a CSV with header x,y,z,r,material, numbers in shortest round-trip form, so
/// that read_packing gives back the same doubles. Atomic (temporary file, fsync,
/// rename). Throws IoError; std::invalid_argument for an inconsistent packing.
void write_packing_csv(const std::filesystem::path& file, const Packing& packing);

}  // namespace gcm::io
