#pragma once
// The LAMMPS / LIGGGHTS text dump reader behind read_packing_file (format in
// packing_io.hpp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gcm/core/material.hpp"
#include "gcm/io/packing_io.hpp"
#include "text_fields.hpp"

namespace gcm::io::detail {

/// The snapshot at TIMESTEP dump_step (the last snapshot when empty) of the dump in
/// `lines`, particles sorted by id. Every snapshot is checked. Throws InputError.
PackingFile read_dump(const std::vector<TextLine>& lines, const std::string& source,
                      const std::vector<Material>& materials,
                      std::optional<std::uint64_t> dump_step);

}  // namespace gcm::io::detail
