// LAMMPS data files (write_data / read_data), atom_style sphere (granular in LIGGGHTS).
#include "data_read.hpp"

#include <fmt/format.h>

#include <cctype>
#include <optional>

#include "gcm/core/error.hpp"
#include "packing_rows.hpp"

namespace gcm::io::detail {
namespace {

/// The text of a line before its '#' comment, trimmed.
std::string_view content(const TextLine& line) {
  return trim(line.text.substr(0, line.text.find('#')));
}

/// The comment of a line after '#', trimmed ("" without one): the style of "Atoms # sphere".
std::string_view comment(const TextLine& line) {
  const std::size_t hash = line.text.find('#');
  return hash == std::string_view::npos ? std::string_view{} : trim(line.text.substr(hash + 1));
}

/// Header and section bodies start with a number; section names with a letter.
bool is_section_name(std::string_view text) {
  return !text.empty() && std::isalpha(static_cast<unsigned char>(text.front())) != 0;
}

constexpr std::size_t kSphereFields = 7;  // id type diameter density x y z
constexpr std::size_t kImageFields = 3;   // ix iy iz, optional

PackingRow parse_atom(const TextLine& line, std::size_t field_count, const std::string& source,
                      const std::vector<Material>& materials) {
  const std::string where = location(source, line.number);
  const std::vector<std::string_view> fields = split_whitespace(content(line));
  if (fields.size() != field_count) {
    throw InputError(fmt::format(
        "{}: expected {} fields (atom_style sphere: id type diameter density x y z{}), got {}",
        where, field_count, field_count > kSphereFields ? " ix iy iz" : "", fields.size()));
  }
  PackingRow row;
  row.line = line.number;
  row.id = parse_integer_field(fields[0], where, "id");
  const std::int64_t type = parse_integer_field(fields[1], where, "type");
  if (type < 1 || type > static_cast<std::int64_t>(materials.size())) {
    throw InputError(
        fmt::format("{}: column 'type': atom type {} out of range (types 1 to {} map to "
                    "particles.materials[type - 1])",
                    where, type, materials.size()));
  }
  row.material = static_cast<int>(type - 1);
  row.r = 0.5 * parse_double_field(fields[2], where, "diameter");
  check_radius(row.r, where, "diameter");
  parse_double_field(fields[3], where, "density");
  row.x = parse_double_field(fields[4], where, "x");
  row.y = parse_double_field(fields[5], where, "y");
  row.z = parse_double_field(fields[6], where, "z");
  for (std::size_t k = kSphereFields; k < fields.size(); ++k) {
    // A die has no periodic boundary: an atom in another image is a different bed.
    if (parse_integer_field(fields[k], where, "image flag") != 0) {
      throw InputError(where + ": image flags must be 0 (a periodic bed cannot fill a die)");
    }
  }
  return row;
}

}  // namespace

bool is_lammps_data(const std::vector<TextLine>& lines) {
  for (std::size_t k = 1; k < lines.size(); ++k) {
    if (content(lines[k]) == "Atoms") return true;
  }
  return false;
}

PackingFile read_lammps_data(const std::vector<TextLine>& lines, const std::string& source,
                             const std::vector<Material>& materials) {
  // Line 1 is the title, whatever it says (as for read_data).
  std::optional<std::int64_t> atom_count;
  int count_line = 0;
  std::size_t k = 1;
  for (; k < lines.size(); ++k) {
    const std::string_view text = content(lines[k]);
    if (text.empty()) continue;
    if (is_section_name(text)) break;
    const std::vector<std::string_view> words = split_whitespace(text);
    if (words.size() == 2 && words[1] == "atoms") {
      atom_count = parse_integer_field(words[0], location(source, lines[k].number), "atoms");
      count_line = lines[k].number;
    }
  }
  if (!atom_count) {
    throw InputError(source + ": LAMMPS data file without an 'N atoms' line in its header");
  }
  if (*atom_count < 1) {
    throw InputError(location(source, count_line) + ": no particles (" +
                     std::to_string(*atom_count) + " atoms)");
  }
  std::vector<PackingRow> rows;
  std::optional<int> atoms_line;
  while (k < lines.size()) {
    const TextLine& section = lines[k++];
    const std::string_view name = content(section);
    if (name.empty()) continue;
    const std::string where = location(source, section.number);
    if (!is_section_name(name)) {
      throw InputError(where + ": expected a section name (Atoms, Velocities, ...), got '" +
                       std::string(name) + "'");
    }
    const bool atoms = name == "Atoms";
    if (atoms) {
      if (atoms_line) {
        throw InputError(
            fmt::format("{}: a second Atoms section (the first on line {})", where, *atoms_line));
      }
      atoms_line = section.number;
      const std::string_view style = comment(section);
      if (!style.empty() && style != "sphere" && style != "granular") {
        throw InputError(fmt::format(
            "{}: Atoms section of atom_style '{}'; gcm reads atom_style sphere (LIGGGHTS: "
            "granular): id type diameter density x y z",
            where, style));
      }
    }
    std::optional<std::size_t> field_count;
    for (; k < lines.size(); ++k) {
      const std::string_view text = content(lines[k]);
      if (text.empty()) continue;
      if (is_section_name(text)) break;
      if (!atoms) continue;
      if (!field_count) {
        field_count = split_whitespace(text).size() == kSphereFields + kImageFields
                          ? kSphereFields + kImageFields
                          : kSphereFields;
      }
      if (static_cast<std::int64_t>(rows.size()) == *atom_count) {
        throw InputError(fmt::format("{}: more atom lines than the header's {} atoms (line {})",
                                     location(source, lines[k].number), *atom_count, count_line));
      }
      rows.push_back(parse_atom(lines[k], *field_count, source, materials));
    }
  }
  if (!atoms_line) throw InputError(source + ": LAMMPS data file without an Atoms section");
  if (static_cast<std::int64_t>(rows.size()) != *atom_count) {
    throw InputError(fmt::format("{}: found {} atom lines, but the header says {} atoms (line {})",
                                 location(source, *atoms_line), rows.size(), *atom_count,
                                 count_line));
  }
  sort_by_id(rows, source);
  return to_packing(rows, materials);
}

}  // namespace gcm::io::detail
