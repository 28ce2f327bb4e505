// Packing import: CSV and LAMMPS/LIGGGHTS text dumps (format in packing_io.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <optional>
#include <stdexcept>

#include "atomic_file.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/packing_io.hpp"
#include "text_fields.hpp"

namespace gcm::io {
namespace {

using detail::location;
using detail::parse_double_field;
using detail::parse_integer_field;
using detail::TextLine;
using detail::trim;

/// One particle as read, before it becomes a column of the Packing.
struct Row {
  int line = 0;
  std::int64_t id = 0;  // dumps only
  double x = 0.0, y = 0.0, z = 0.0, r = 0.0;
  int material = 0;
};

void check_radius(double r, const std::string& where, std::string_view column) {
  if (r <= 0.0) {
    throw InputError(fmt::format("{}: column '{}': radius must be > 0, got {}", where, column, r));
  }
}

PackingFile to_packing(const std::vector<Row>& rows, const std::vector<Material>& materials) {
  PackingFile result;
  const auto count = static_cast<Eigen::Index>(rows.size());
  Packing& packing = result.packing;
  packing.positions.resize(3, count);
  packing.radii.resize(count);
  packing.material.resize(rows.size());
  packing.materials = materials;
  result.lines.resize(rows.size());
  for (Eigen::Index k = 0; k < count; ++k) {
    const Row& row = rows[static_cast<std::size_t>(k)];
    packing.positions.col(k) << row.x, row.y, row.z;
    packing.radii[k] = row.r;
    packing.material[static_cast<std::size_t>(k)] = row.material;
    result.lines[static_cast<std::size_t>(k)] = row.line;
  }
  return result;
}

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

  std::vector<Row> rows;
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
    Row row;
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

// ---- LAMMPS / LIGGGHTS dump ----------------------------------------------------------

/// The dump columns gcm needs, with the names LAMMPS may give them.
struct DumpColumns {
  int id = -1, type = -1, x = -1, y = -1, z = -1, radius = -1;
  std::size_t count = 0;
};

DumpColumns parse_atoms_header(std::string_view names_text, const std::string& where) {
  const std::vector<std::string_view> names = detail::split_whitespace(names_text);
  DumpColumns columns;
  columns.count = names.size();
  const auto find = [&](std::initializer_list<std::string_view> aliases, std::string_view name) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (std::find(aliases.begin(), aliases.end(), names[k]) != aliases.end()) {
        return static_cast<int>(k);
      }
    }
    throw InputError(where + ": ITEM: ATOMS has no column '" + std::string(name) +
                     "' (gcm needs id, type, x, y, z, radius; unscaled coordinates, units si)");
  };
  columns.id = find({"id"}, "id");
  columns.type = find({"type"}, "type");
  columns.x = find({"x", "xu"}, "x");
  columns.y = find({"y", "yu"}, "y");
  columns.z = find({"z", "zu"}, "z");
  columns.radius = find({"radius"}, "radius");
  return columns;
}

Row parse_atom(const TextLine& line, const DumpColumns& columns, int atoms_line,
               const std::string& source, const std::vector<Material>& materials) {
  const std::string where = location(source, line.number);
  const std::vector<std::string_view> fields = detail::split_whitespace(line.text);
  if (fields.size() != columns.count) {
    throw InputError(where + ": expected " + std::to_string(columns.count) +
                     " fields (as in ITEM: ATOMS on line " + std::to_string(atoms_line) +
                     "), got " + std::to_string(fields.size()));
  }
  const auto at = [&](int column) { return fields[static_cast<std::size_t>(column)]; };
  Row row;
  row.line = line.number;
  row.id = parse_integer_field(at(columns.id), where, "id");
  row.x = parse_double_field(at(columns.x), where, "x");
  row.y = parse_double_field(at(columns.y), where, "y");
  row.z = parse_double_field(at(columns.z), where, "z");
  row.r = parse_double_field(at(columns.radius), where, "radius");
  check_radius(row.r, where, "radius");
  const std::int64_t type = parse_integer_field(at(columns.type), where, "type");
  if (type < 1 || type > static_cast<std::int64_t>(materials.size())) {
    throw InputError(where + ": column 'type': atom type " + std::to_string(type) +
                     " out of range (types 1 to " + std::to_string(materials.size()) +
                     " map to particles.materials[type - 1])");
  }
  row.material = static_cast<int>(type - 1);
  return row;
}

PackingFile read_dump(const std::vector<TextLine>& all_lines, const std::string& source,
                      const std::vector<Material>& materials) {
  std::vector<const TextLine*> lines;  // dumps have no blank lines that mean anything
  for (const TextLine& line : all_lines) {
    if (!trim(line.text).empty()) lines.push_back(&line);
  }
  std::vector<Row> last_snapshot;
  bool have_snapshot = false;
  std::int64_t atom_count = -1;  // of the snapshot being read; -1: not seen yet
  int count_line = 0;
  int timestep_line = 0;
  bool after_atoms = false;
  std::size_t k = 0;
  const auto next_value_line = [&](const TextLine& item) -> const TextLine& {
    if (k >= lines.size()) {
      throw InputError(location(source, item.number) + ": file ends after '" +
                       std::string(trim(item.text)) + "'");
    }
    return *lines[k++];
  };
  while (k < lines.size()) {
    const TextLine& line = *lines[k++];
    const std::string where = location(source, line.number);
    const std::string_view text = trim(line.text);
    if (!text.starts_with("ITEM:")) {
      if (after_atoms) {
        throw InputError(where + ": more atom lines than ITEM: NUMBER OF ATOMS says (" +
                         std::to_string(atom_count) + ", line " + std::to_string(count_line) + ")");
      }
      throw InputError(where + ": expected an 'ITEM:' line, got '" + std::string(text) + "'");
    }
    after_atoms = false;
    const std::string_view item = trim(text.substr(5));
    if (item == "TIMESTEP") {
      const TextLine& value = next_value_line(line);
      parse_integer_field(trim(value.text), location(source, value.number), "TIMESTEP");
      atom_count = -1;
      timestep_line = line.number;
    } else if (item == "NUMBER OF ATOMS") {
      const TextLine& value = next_value_line(line);
      atom_count =
          parse_integer_field(trim(value.text), location(source, value.number), "NUMBER OF ATOMS");
      if (atom_count < 0) {
        throw InputError(location(source, value.number) + ": NUMBER OF ATOMS must be >= 0");
      }
      count_line = line.number;
    } else if (item.starts_with("BOX BOUNDS")) {
      for (int axis = 0; axis < 3; ++axis) next_value_line(line);
    } else if (item.starts_with("ATOMS")) {
      if (timestep_line == 0 || atom_count < 0) {
        throw InputError(where +
                         ": ITEM: ATOMS without ITEM: TIMESTEP and NUMBER OF ATOMS before it");
      }
      const DumpColumns columns = parse_atoms_header(item.substr(5), where);
      std::vector<Row> rows;
      const std::int64_t expected = atom_count;
      // NUMBER OF ATOMS is untrusted: reserve no more than the lines left could hold.
      rows.reserve(static_cast<std::size_t>(
          std::min<std::int64_t>(expected, static_cast<std::int64_t>(lines.size() - k))));
      for (std::int64_t atom = 0; atom < expected; ++atom) {
        if (k >= lines.size() || trim(lines[k]->text).starts_with("ITEM:")) {
          const int at = k < lines.size() ? lines[k]->number : lines.back()->number;
          throw InputError(location(source, at) + ": found " + std::to_string(atom) +
                           " atom lines, but ITEM: NUMBER OF ATOMS on line " +
                           std::to_string(count_line) + " says " + std::to_string(expected));
        }
        rows.push_back(parse_atom(*lines[k++], columns, line.number, source, materials));
      }
      last_snapshot = std::move(rows);
      have_snapshot = true;
      timestep_line = 0;
      after_atoms = true;
    } else {
      throw InputError(where + ": unknown section 'ITEM: " + std::string(item) +
                       "' (expected TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS or ATOMS)");
    }
  }
  if (timestep_line != 0) {
    throw InputError(location(source, timestep_line) +
                     ": file ends inside this snapshot (no ITEM: ATOMS after ITEM: TIMESTEP)");
  }
  if (!have_snapshot) throw InputError(source + ": no ITEM: ATOMS section");
  if (last_snapshot.empty()) throw InputError(source + ": no particles (NUMBER OF ATOMS is 0)");

  std::sort(last_snapshot.begin(), last_snapshot.end(),
            [](const Row& a, const Row& b) { return a.id < b.id; });
  for (std::size_t p = 1; p < last_snapshot.size(); ++p) {
    if (last_snapshot[p].id == last_snapshot[p - 1].id) {
      const auto [first, second] = std::minmax(last_snapshot[p - 1].line, last_snapshot[p].line);
      throw InputError(location(source, second) + ": atom id " +
                       std::to_string(last_snapshot[p].id) + " repeated (first on line " +
                       std::to_string(first) + ")");
    }
  }
  return to_packing(last_snapshot, materials);
}

}  // namespace

PackingFile read_packing_file(const std::filesystem::path& file,
                              const std::vector<Material>& materials) {
  if (materials.empty()) throw std::invalid_argument("read_packing: no materials given");
  const std::string source = file.string();
  const std::string text = detail::read_input_file(file);
  const std::vector<TextLine> lines = detail::split_lines(text, source);
  // The format is recognised by the first meaningful line: dumps start with an ITEM.
  const auto first = std::find_if(lines.begin(), lines.end(),
                                  [](const TextLine& line) { return !is_skipped_csv_line(line); });
  if (first == lines.end()) throw InputError(source + ": empty file (no header, no particles)");
  if (trim(first->text).starts_with("ITEM:")) return read_dump(lines, source, materials);
  return read_csv(lines, static_cast<std::size_t>(first - lines.begin()), source, materials);
}

Packing read_packing(const std::filesystem::path& file, const std::vector<Material>& materials) {
  return read_packing_file(file, materials).packing;
}

}  // namespace gcm::io
