#pragma once
// The particles of a text packing as read, one row each, before they become a Packing:
// shared by the CSV, LAMMPS dump and LAMMPS data file readers.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/core/material.hpp"
#include "gcm/io/packing_io.hpp"

namespace gcm::io::detail {

/// One particle as read (SI units), with the line it came from for error messages.
struct PackingRow {
  int line = 0;
  std::int64_t id = 0;  ///< dumps only
  double x = 0.0, y = 0.0, z = 0.0, r = 0.0;
  int material = 0;  ///< 0-based index into the materials
};

/// Throws InputError "WHERE: column 'COLUMN': radius must be > 0, got R" unless r > 0.
void check_radius(double r, const std::string& where, std::string_view column);

/// Sorts rows by id; throws InputError "SOURCE:LINE: atom id ID repeated (first on line
/// L)" for a repeated id. O(N log N).
void sort_by_id(std::vector<PackingRow>& rows, const std::string& source);

/// The rows in their order, with `materials`, and the line of each particle.
PackingFile to_packing(const std::vector<PackingRow>& rows, const std::vector<Material>& materials);

}  // namespace gcm::io::detail
