// LAMMPS / LIGGGHTS text dumps ("dump custom"): snapshots, box bounds, columns by name.
#include "dump_read.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "gcm/core/error.hpp"
#include "packing_rows.hpp"

namespace gcm::io::detail {
namespace {

/// The simulation box of a snapshot: for a triclinic box LAMMPS writes the bounding box
/// and the tilt factors xy, xz, yz (https://docs.lammps.org/Howto_triclinic.html).
struct DumpBox {
  std::array<double, 3> lo{}, hi{};
  std::array<double, 3> tilt{};  ///< xy, xz, yz
  bool triclinic = false;
};

/// Where one coordinate comes from: its column and whether it is in box units.
struct CoordinateColumn {
  int column = -1;
  bool scaled = false;
};

/// The dump columns gcm reads; -1 when absent (type is optional).
struct DumpColumns {
  int id = -1, type = -1, radius = -1;
  bool diameter = false;  ///< the radius column holds diameters
  std::array<CoordinateColumn, 3> position{};
  bool any_scaled = false;
  std::size_t count = 0;
};

constexpr std::array<const char*, 3> kAxisNames = {"x", "y", "z"};

int column_of(const std::vector<std::string_view>& names, std::string_view name) {
  const auto found = std::find(names.begin(), names.end(), name);
  return found == names.end() ? -1 : static_cast<int>(found - names.begin());
}

[[noreturn]] void fail_missing(const std::string& where, std::string_view column,
                               std::string_view aliases) {
  throw InputError(fmt::format(
      "{}: ITEM: ATOMS has no column '{}'{} (gcm needs id, x y z (or xu yu zu, xs ys zs, xsu ysu "
      "zsu) and radius (or diameter); type is optional, other columns are ignored)",
      where, column, aliases));
}

DumpColumns parse_atoms_header(std::string_view names_text, const std::string& where) {
  const std::vector<std::string_view> names = split_whitespace(names_text);
  DumpColumns columns;
  columns.count = names.size();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (std::count(names.begin(), names.end(), names[k]) > 1) {
      throw InputError(where + ": ITEM: ATOMS names column '" + std::string(names[k]) + "' twice");
    }
  }
  columns.id = column_of(names, "id");
  if (columns.id < 0) fail_missing(where, "id", "");
  columns.type = column_of(names, "type");
  columns.radius = column_of(names, "radius");
  if (columns.radius < 0) {
    columns.radius = column_of(names, "diameter");
    columns.diameter = columns.radius >= 0;
  }
  if (columns.radius < 0) fail_missing(where, "radius", " nor 'diameter'");
  for (std::size_t axis = 0; axis < 3; ++axis) {
    // Wrapped and unwrapped agree in a die (no periodic boundary): the first present wins.
    const std::string base = kAxisNames[axis];
    CoordinateColumn& coordinate = columns.position[axis];
    for (const auto& [suffix, scaled] : {std::pair{"", false}, std::pair{"u", false},
                                         std::pair{"s", true}, std::pair{"su", true}}) {
      coordinate.column = column_of(names, base + suffix);
      coordinate.scaled = scaled;
      if (coordinate.column >= 0) break;
    }
    if (coordinate.column < 0) {
      fail_missing(where, base, fmt::format(" nor '{0}u', '{0}s', '{0}su'", base));
    }
    columns.any_scaled = columns.any_scaled || coordinate.scaled;
  }
  return columns;
}

DumpBox parse_box(std::string_view item, const std::vector<const TextLine*>& bound_lines,
                  const std::string& source) {
  DumpBox box;
  box.triclinic = item.find("xy") != std::string_view::npos;
  const std::size_t expected = box.triclinic ? 3 : 2;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const TextLine& line = *bound_lines[axis];
    const std::string where = location(source, line.number);
    const std::vector<std::string_view> fields = split_whitespace(line.text);
    if (fields.size() != expected) {
      throw InputError(fmt::format(
          "{}: ITEM: BOX BOUNDS: expected {} numbers ({}lo {}hi{}), got {}", where, expected,
          kAxisNames[axis], kAxisNames[axis], box.triclinic ? " tilt" : "", fields.size()));
    }
    const std::string column = std::string(kAxisNames[axis]) + " bounds";
    box.lo[axis] = parse_double_field(fields[0], where, column);
    box.hi[axis] = parse_double_field(fields[1], where, column);
    if (box.triclinic) box.tilt[axis] = parse_double_field(fields[2], where, column);
  }
  return box;
}

/// Scaled coordinates in an orthogonal box, or all three in a triclinic one, to metres.
std::array<double, 3> unscale(const DumpBox& box, const std::array<double, 3>& s) {
  if (!box.triclinic) {
    return {box.lo[0] + s[0] * (box.hi[0] - box.lo[0]), box.lo[1] + s[1] * (box.hi[1] - box.lo[1]),
            box.lo[2] + s[2] * (box.hi[2] - box.lo[2])};
  }
  // The written bounds enclose the tilted box; LAMMPS' own xlo..xhi are recovered first.
  const double xy = box.tilt[0], xz = box.tilt[1], yz = box.tilt[2];
  const double xlo = box.lo[0] - std::min({0.0, xy, xz, xy + xz});
  const double xhi = box.hi[0] - std::max({0.0, xy, xz, xy + xz});
  const double ylo = box.lo[1] - std::min(0.0, yz);
  const double yhi = box.hi[1] - std::max(0.0, yz);
  return {xlo + s[0] * (xhi - xlo) + s[1] * xy + s[2] * xz, ylo + s[1] * (yhi - ylo) + s[2] * yz,
          box.lo[2] + s[2] * (box.hi[2] - box.lo[2])};
}

PackingRow parse_atom(const TextLine& line, const DumpColumns& columns, int atoms_line,
                      const std::optional<DumpBox>& box, const std::string& source,
                      const std::vector<Material>& materials) {
  const std::string where = location(source, line.number);
  const std::vector<std::string_view> fields = split_whitespace(line.text);
  if (fields.size() != columns.count) {
    throw InputError(where + ": expected " + std::to_string(columns.count) +
                     " fields (as in ITEM: ATOMS on line " + std::to_string(atoms_line) +
                     "), got " + std::to_string(fields.size()));
  }
  const auto at = [&](int column) { return fields[static_cast<std::size_t>(column)]; };
  PackingRow row;
  row.line = line.number;
  row.id = parse_integer_field(at(columns.id), where, "id");
  std::array<double, 3> read{};
  std::array<double, 3> scaled{};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const CoordinateColumn& coordinate = columns.position[axis];
    read[axis] = parse_double_field(at(coordinate.column), where, kAxisNames[axis]);
    scaled[axis] = read[axis];
  }
  if (columns.any_scaled) {
    const std::array<double, 3> unscaled = unscale(*box, scaled);
    for (std::size_t axis = 0; axis < 3; ++axis) {
      if (!columns.position[axis].scaled) continue;
      read[axis] = unscaled[axis];
      if (!std::isfinite(read[axis])) {
        throw InputError(fmt::format("{}: column '{}s': scaled coordinate gives a non-finite {}",
                                     where, kAxisNames[axis], kAxisNames[axis]));
      }
    }
  }
  row.x = read[0];
  row.y = read[1];
  row.z = read[2];
  const char* radius_name = columns.diameter ? "diameter" : "radius";
  row.r = parse_double_field(at(columns.radius), where, radius_name);
  if (columns.diameter) row.r *= 0.5;
  check_radius(row.r, where, radius_name);
  if (columns.type >= 0) {
    const std::int64_t type = parse_integer_field(at(columns.type), where, "type");
    if (type < 1 || type > static_cast<std::int64_t>(materials.size())) {
      throw InputError(where + ": column 'type': atom type " + std::to_string(type) +
                       " out of range (types 1 to " + std::to_string(materials.size()) +
                       " map to particles.materials[type - 1])");
    }
    row.material = static_cast<int>(type - 1);
  }
  return row;
}

/// One snapshot of the file, as far as it has been read.
struct Snapshot {
  std::int64_t timestep = 0;
  int timestep_line = 0;
  std::int64_t atom_count = -1;  ///< -1: ITEM: NUMBER OF ATOMS not seen yet
  int count_line = 0;
  std::optional<DumpBox> box;
  std::vector<PackingRow> rows;
};

/// "0, 1000, 2000 (3 snapshots)", shortened in the middle for long files.
std::string describe_timesteps(const std::vector<std::int64_t>& timesteps) {
  constexpr std::size_t kShown = 4;
  std::string text;
  for (std::size_t k = 0; k < timesteps.size(); ++k) {
    if (timesteps.size() > 2 * kShown && k == kShown) {
      text += ", ...";
      k = timesteps.size() - kShown;
    }
    text += (text.empty() ? "" : ", ") + std::to_string(timesteps[k]);
  }
  return fmt::format("{} ({} snapshot(s))", text, timesteps.size());
}

bool is_wanted(const Snapshot& snapshot, std::optional<std::uint64_t> dump_step) {
  if (!dump_step) return true;  // every snapshot replaces the one before: the last stays
  return snapshot.timestep >= 0 && static_cast<std::uint64_t>(snapshot.timestep) == *dump_step;
}

}  // namespace

PackingFile read_dump(const std::vector<TextLine>& all_lines, const std::string& source,
                      const std::vector<Material>& materials,
                      std::optional<std::uint64_t> dump_step) {
  std::vector<const TextLine*> lines;  // dumps have no blank lines that mean anything
  for (const TextLine& line : all_lines) {
    if (!trim(line.text).empty()) lines.push_back(&line);
  }
  std::optional<Snapshot> chosen;
  std::vector<std::int64_t> timesteps;
  Snapshot current;
  bool in_snapshot = false;  // after ITEM: TIMESTEP, before ITEM: ATOMS
  bool after_atoms = false;
  // NUMBER OF ATOMS of the snapshot just read, for atom lines that follow it.
  std::int64_t finished_count = 0;
  int finished_count_line = 0;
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
                         std::to_string(finished_count) + ", line " +
                         std::to_string(finished_count_line) + ")");
      }
      throw InputError(where + ": expected an 'ITEM:' line, got '" + std::string(text) + "'");
    }
    after_atoms = false;
    const std::string_view item = trim(text.substr(5));
    if (item == "TIMESTEP") {
      const TextLine& value = next_value_line(line);
      current = Snapshot{};
      current.timestep =
          parse_integer_field(trim(value.text), location(source, value.number), "TIMESTEP");
      current.timestep_line = line.number;
      in_snapshot = true;
    } else if (item == "NUMBER OF ATOMS") {
      const TextLine& value = next_value_line(line);
      current.atom_count =
          parse_integer_field(trim(value.text), location(source, value.number), "NUMBER OF ATOMS");
      if (current.atom_count < 0) {
        throw InputError(location(source, value.number) + ": NUMBER OF ATOMS must be >= 0");
      }
      current.count_line = line.number;
    } else if (item.starts_with("BOX BOUNDS")) {
      std::vector<const TextLine*> bounds;
      for (int axis = 0; axis < 3; ++axis) bounds.push_back(&next_value_line(line));
      current.box = parse_box(item, bounds, source);
    } else if (item == "UNITS") {
      // Written by LAMMPS' dump_modify units yes; gcm reads SI lengths only.
      const TextLine& value = next_value_line(line);
      if (trim(value.text) != "si") {
        throw InputError(location(source, value.number) + ": ITEM: UNITS is '" +
                         std::string(trim(value.text)) + "', gcm reads dumps in units si");
      }
    } else if (item == "TIME") {
      const TextLine& value = next_value_line(line);
      parse_double_field(trim(value.text), location(source, value.number), "TIME");
    } else if (item.starts_with("ATOMS")) {
      if (!in_snapshot || current.atom_count < 0) {
        throw InputError(where +
                         ": ITEM: ATOMS without ITEM: TIMESTEP and NUMBER OF ATOMS before it");
      }
      const DumpColumns columns = parse_atoms_header(item.substr(5), where);
      if (columns.any_scaled && !current.box) {
        throw InputError(where +
                         ": scaled coordinates need the ITEM: BOX BOUNDS of their snapshot");
      }
      if (columns.any_scaled && current.box->triclinic &&
          !(columns.position[0].scaled && columns.position[1].scaled &&
            columns.position[2].scaled)) {
        throw InputError(where + ": in a triclinic box, scaled coordinates need all of xs, ys, zs");
      }
      const std::int64_t expected = current.atom_count;
      // NUMBER OF ATOMS is untrusted: reserve no more than the lines left could hold.
      current.rows.reserve(static_cast<std::size_t>(
          std::min<std::int64_t>(expected, static_cast<std::int64_t>(lines.size() - k))));
      for (std::int64_t atom = 0; atom < expected; ++atom) {
        if (k >= lines.size() || trim(lines[k]->text).starts_with("ITEM:")) {
          const int at = k < lines.size() ? lines[k]->number : lines.back()->number;
          throw InputError(location(source, at) + ": found " + std::to_string(atom) +
                           " atom lines, but ITEM: NUMBER OF ATOMS on line " +
                           std::to_string(current.count_line) + " says " +
                           std::to_string(expected));
        }
        current.rows.push_back(
            parse_atom(*lines[k++], columns, line.number, current.box, source, materials));
      }
      if (dump_step && is_wanted(current, dump_step) && chosen) {
        throw InputError(fmt::format(
            "{}: TIMESTEP {} repeated (first on line {}): bed.dump_step cannot choose between "
            "the two snapshots",
            location(source, current.timestep_line), current.timestep, chosen->timestep_line));
      }
      timesteps.push_back(current.timestep);
      finished_count = current.atom_count;
      finished_count_line = current.count_line;
      if (is_wanted(current, dump_step)) chosen = std::move(current);
      current = Snapshot{};
      in_snapshot = false;
      after_atoms = true;
    } else {
      throw InputError(where + ": unknown section 'ITEM: " + std::string(item) +
                       "' (expected TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS, ATOMS, UNITS or TIME)");
    }
  }
  if (in_snapshot) {
    throw InputError(location(source, current.timestep_line) +
                     ": file ends inside this snapshot (no ITEM: ATOMS after ITEM: TIMESTEP)");
  }
  if (timesteps.empty()) throw InputError(source + ": no ITEM: ATOMS section");
  if (!chosen) {
    throw InputError(
        fmt::format("{}: no snapshot at TIMESTEP {} (bed.dump_step); the file has TIMESTEP {}",
                    source, *dump_step, describe_timesteps(timesteps)));
  }
  if (chosen->rows.empty()) {
    throw InputError(fmt::format("{}: no particles (NUMBER OF ATOMS is 0 at TIMESTEP {})",
                                 location(source, chosen->count_line), chosen->timestep));
  }
  sort_by_id(chosen->rows, source);
  return to_packing(chosen->rows, materials);
}

}  // namespace gcm::io::detail
