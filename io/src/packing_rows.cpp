#include "packing_rows.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "gcm/core/error.hpp"
#include "text_fields.hpp"

namespace gcm::io::detail {

void check_radius(double r, const std::string& where, std::string_view column) {
  if (r <= 0.0) {
    throw InputError(fmt::format("{}: column '{}': radius must be > 0, got {}", where, column, r));
  }
}

void sort_by_id(std::vector<PackingRow>& rows, const std::string& source) {
  std::sort(rows.begin(), rows.end(),
            [](const PackingRow& a, const PackingRow& b) { return a.id < b.id; });
  for (std::size_t p = 1; p < rows.size(); ++p) {
    if (rows[p].id == rows[p - 1].id) {
      const auto [first, second] = std::minmax(rows[p - 1].line, rows[p].line);
      throw InputError(location(source, second) + ": atom id " + std::to_string(rows[p].id) +
                       " repeated (first on line " + std::to_string(first) + ")");
    }
  }
}

PackingFile to_packing(const std::vector<PackingRow>& rows,
                       const std::vector<Material>& materials) {
  PackingFile result;
  const auto count = static_cast<Eigen::Index>(rows.size());
  Packing& packing = result.packing;
  packing.positions.resize(3, count);
  packing.radii.resize(count);
  packing.material.resize(rows.size());
  packing.materials = materials;
  result.lines.resize(rows.size());
  for (Eigen::Index k = 0; k < count; ++k) {
    const PackingRow& row = rows[static_cast<std::size_t>(k)];
    packing.positions.col(k) << row.x, row.y, row.z;
    packing.radii[k] = row.r;
    packing.material[static_cast<std::size_t>(k)] = row.material;
    result.lines[static_cast<std::size_t>(k)] = row.line;
  }
  return result;
}

}  // namespace gcm::io::detail
