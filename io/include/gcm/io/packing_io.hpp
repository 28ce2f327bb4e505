#pragma once
// Importing and exporting sphere packings (docs/design.md §3.2, "Packing import").
//
// Two text formats, recognised by content (not by file name):
//
//   CSV: a header naming the columns, in any order: x, y, z, r (required, m) and
//   material (optional, 0-based index into the config's particles.materials; 0 when
//   absent). One particle per line, comma separated. Blank lines and lines starting
//   with '#' are skipped. Unknown or repeated columns are errors.
//
//     x,y,z,r,material
//     0.001,0.002,0.000125,0.000125,0
//
//   LAMMPS / LIGGGHTS text dump (units si): the first non-blank line is "ITEM: TIMESTEP".
//   Columns are taken by name from "ITEM: ATOMS id type x y z radius ..." (x may be
//   xu, and so on; extra columns are ignored); `type` is 1-based and maps to
//   materials[type - 1]; particles are sorted by id. A file with several snapshots
//   yields the last one (the settled bed of a deposition run).
//
// Every error is an InputError naming the file and line, e.g.
//   bed.csv:17: column 'r': not a number 'abc'
// for: an unreadable or empty file, NUL bytes, a missing or unknown column, a wrong
// field count, text in a number, non-finite values, a radius <= 0, a material index or
// atom type out of range, a duplicate atom id, a NUMBER OF ATOMS that disagrees with
// the atom lines, a file without particles.
#include <filesystem>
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

/// Reads a CSV or LAMMPS dump (see above); packing.materials = materials (at least
/// one). O(N log N) for dumps (sorting by id), O(N) for CSV. Throws InputError.
PackingFile read_packing_file(const std::filesystem::path& file,
                              const std::vector<Material>& materials);

/// read_packing_file without the line numbers.
Packing read_packing(const std::filesystem::path& file, const std::vector<Material>& materials);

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
