// Packing import: CSV, and the dispatch between CSV, LAMMPS dumps and LAMMPS data files
// (formats in packing_io.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <optional>
#include <stdexcept>

#include "atomic_file.hpp"
#include "data_read.hpp"
#include "dump_read.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/packing_io.hpp"
#include "packing_rows.hpp"
#include "text_fields.hpp"

namespace gcm::io {
namespace {

using detail::check_radius;
using detail::location;
using detail::parse_double_field;
using detail::parse_integer_field;
using detail::TextLine;
using detail::to_packing;
using detail::trim;

// ---- CSV ----------------------------------------------------------------------------

enum CsvColumn { kX, kY, kZ, kR, kMaterial, kCsvColumnCount };
constexpr std::array<std::string_view, kCsvColumnCount> kCsvNames = {"x", "y", "z", "r",
                                                                     "material"};

bool is_skipped_csv_line(const TextLine& line) {
  const std::string_view text = trim(line.text);
  return text.empty() || text.front() == '#';
}

PackingFile read_csv(const std::vector<TextLine>& lines, std::size_t header_index,
                     const std::string& source, const std::vector<Material>& materials) {
  const TextLine& header = lines[header_index];
  const std::string header_where = location(source, header.number);
  const std::vector<std::string_view> names = detail::split_on(header.text, ',');
  std::array<int, kCsvColumnCount> field_of{-1, -1, -1, -1, -1};
  for (std::size_t field = 0; field < names.size(); ++field) {
    const auto known = std::find(kCsvNames.begin(), kCsvNames.end(), names[field]);
    if (known == kCsvNames.end()) {
      throw InputError(header_where + ": unknown column '" + std::string(names[field]) +
                       "' (a CSV packing has columns x, y, z, r and optionally material)");
    }
    int& slot = field_of[static_cast<std::size_t>(known - kCsvNames.begin())];
    if (slot >= 0)
      throw InputError(header_where + ": repeated column '" + std::string(*known) + "'");
    slot = static_cast<int>(field);
  }
  for (int column : {kX, kY, kZ, kR}) {
    if (field_of[static_cast<std::size_t>(column)] < 0) {
      throw InputError(header_where + ": missing column '" +
                       std::string(kCsvNames[static_cast<std::size_t>(column)]) +
                       "' (the header must name x, y, z, r)");
    }
  }

  std::vector<detail::PackingRow> rows;
  for (std::size_t k = header_index + 1; k < lines.size(); ++k) {
    if (is_skipped_csv_line(lines[k])) continue;
    const std::string where = location(source, lines[k].number);
    const std::vector<std::string_view> fields = detail::split_on(lines[k].text, ',');
    if (fields.size() != names.size()) {
      throw InputError(where + ": expected " + std::to_string(names.size()) +
                       " fields (as in the header), got " + std::to_string(fields.size()));
    }
    const auto field = [&](CsvColumn column) {
      return fields[static_cast<std::size_t>(field_of[static_cast<std::size_t>(column)])];
    };
    const auto number = [&](CsvColumn column) {
      return parse_double_field(field(column), where, kCsvNames[static_cast<std::size_t>(column)]);
    };
    detail::PackingRow row;
    row.line = lines[k].number;
    row.x = number(kX);
    row.y = number(kY);
    row.z = number(kZ);
    row.r = number(kR);
    check_radius(row.r, where, "r");
    if (field_of[kMaterial] >= 0) {
      const std::int64_t index = parse_integer_field(field(kMaterial), where, "material");
      if (index < 0 || index >= static_cast<std::int64_t>(materials.size())) {
        throw InputError(where + ": column 'material': index " + std::to_string(index) +
                         " out of range (particles.materials has " +
                         std::to_string(materials.size()) + " entries, indexed from 0)");
      }
      row.material = static_cast<int>(index);
    }
    rows.push_back(row);
  }
  if (rows.empty()) throw InputError(source + ": no particles (only a header)");
  return to_packing(rows, materials);
}

}  // namespace

PackingFile read_packing_file(const std::filesystem::path& file,
                              const std::vector<Material>& materials,
                              const PackingReadOptions& options) {
  if (materials.empty()) throw std::invalid_argument("read_packing: no materials given");
  const std::string source = file.string();
  const std::string text = detail::read_input_file(file);
  const std::vector<TextLine> lines = detail::split_lines(text, source);
  // The format is recognised by the first meaningful line: dumps start with an ITEM.
  const auto first = std::find_if(lines.begin(), lines.end(),
                                  [](const TextLine& line) { return !is_skipped_csv_line(line); });
  if (first == lines.end()) throw InputError(source + ": empty file (no header, no particles)");
  if (trim(first->text).starts_with("ITEM:")) {
    return detail::read_dump(lines, source, materials, options.dump_step);
  }
  const bool data_file = detail::is_lammps_data(lines);
  if (options.dump_step) {
    throw InputError(fmt::format(
        "{}: bed.dump_step = {} is set, but this is a {} (snapshots are in LAMMPS dumps); "
        "remove bed.dump_step",
        source, *options.dump_step, data_file ? "LAMMPS data file" : "CSV packing"));
  }
  if (data_file) return detail::read_lammps_data(lines, source, materials);
  return read_csv(lines, static_cast<std::size_t>(first - lines.begin()), source, materials);
}

Packing read_packing(const std::filesystem::path& file, const std::vector<Material>& materials,
                     const PackingReadOptions& options) {
  return read_packing_file(file, materials, options).packing;
}

}  // namespace gcm::io
