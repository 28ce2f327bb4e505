#pragma once
// The LAMMPS data file reader behind read_packing_file (read_data format, atom_style
// sphere; format in packing_io.hpp).
#include <string>
#include <vector>

#include "gcm/core/material.hpp"
#include "gcm/io/packing_io.hpp"
#include "text_fields.hpp"

namespace gcm::io::detail {

/// True when `lines` look like a LAMMPS data file: after the title line, a section line
/// "Atoms" (optionally "Atoms # STYLE"). O(lines).
bool is_lammps_data(const std::vector<TextLine>& lines);

/// The particles of the Atoms section (atom_style sphere: id type diameter density x y z
/// [ix iy iz]), sorted by id. Other sections are skipped. Throws InputError.
PackingFile read_lammps_data(const std::vector<TextLine>& lines, const std::string& source,
                             const std::vector<Material>& materials);

}  // namespace gcm::io::detail
