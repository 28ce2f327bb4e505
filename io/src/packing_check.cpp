// Geometric admissibility of an imported packing: inside the die, no large overlaps.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "gcm/core/error.hpp"
#include "gcm/io/packing_io.hpp"

namespace gcm::io {
namespace {

/// "SOURCE:LINE" or "SOURCE: particle K" for particle k.
std::string where(const std::string& source, std::span<const int> lines, int k) {
  if (!lines.empty()) return source + ":" + std::to_string(lines[static_cast<std::size_t>(k)]);
  return source + ": particle " + std::to_string(k);
}

/// "line L" or "particle K", naming a second particle inside a message.
std::string name(std::span<const int> lines, int k) {
  if (!lines.empty()) return "line " + std::to_string(lines[static_cast<std::size_t>(k)]);
  return "particle " + std::to_string(k);
}

void check_consistent(const Packing& packing, const std::string& source,
                      std::span<const int> lines) {
  if (const std::string problem = packing.validate(); !problem.empty()) {
    throw InputError(source + ": " + problem);
  }
  if (!lines.empty() && lines.size() != static_cast<std::size_t>(packing.size())) {
    throw std::invalid_argument("check_packing: one line number per particle is needed");
  }
}

/// A cell of the hash grid. Coordinates are clamped so that far-away particles share
/// cells instead of overflowing: clamping is monotone, so neighbours stay neighbours.
using Cell = std::array<std::int64_t, 3>;

struct CellHash {
  std::size_t operator()(const Cell& cell) const {
    // Large odd multipliers spread neighbouring cells over the table (Teschner et al. 2003).
    const auto mix = static_cast<std::uint64_t>(cell[0]) * 73856093u ^
                     static_cast<std::uint64_t>(cell[1]) * 19349663u ^
                     static_cast<std::uint64_t>(cell[2]) * 83492791u;
    return static_cast<std::size_t>(mix);
  }
};

Cell cell_of(const Eigen::Vector3d& position, double cell_size) {
  constexpr double kLimit = 4.0e15;  // well inside int64 and exact in a double
  Cell cell{};
  for (int axis = 0; axis < 3; ++axis) {
    cell[static_cast<std::size_t>(axis)] = static_cast<std::int64_t>(
        std::clamp(std::floor(position[axis] / cell_size), -kLimit, kLimit));
  }
  return cell;
}

}  // namespace

void check_packing_in_die(const Packing& packing, double die_radius, double overlap_tolerance_radii,
                          const std::string& source, std::span<const int> lines) {
  if (!(die_radius > 0.0) || !std::isfinite(die_radius)) {
    throw std::invalid_argument("check_packing_in_die: die_radius must be finite and > 0");
  }
  if (!(overlap_tolerance_radii >= 0.0)) {
    throw std::invalid_argument("check_packing_in_die: overlap tolerance must be >= 0");
  }
  check_consistent(packing, source, lines);
  const int count = packing.size();

  int escaping = 0;
  std::optional<int> first_escaping;
  for (int k = 0; k < count; ++k) {
    const double r = packing.positions.col(k).head<2>().norm();
    if (r + packing.radii[k] > die_radius + overlap_tolerance_radii * packing.radii[k]) {
      ++escaping;
      if (!first_escaping) first_escaping = k;
    }
  }
  if (first_escaping) {
    const int k = *first_escaping;
    const double r = packing.positions.col(k).head<2>().norm();
    throw InputError(fmt::format(
        "{}: particle outside the die: r + R = {} m from the axis, die radius {} m (tolerance "
        "{} radii); {} particle(s) outside in all",
        where(source, lines, k), r + packing.radii[k], die_radius, overlap_tolerance_radii,
        escaping));
  }
  if (count == 0) return;

  const double cell_size = 2.0 * packing.radii.maxCoeff();
  std::unordered_map<Cell, std::vector<int>, CellHash> grid;
  grid.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) grid[cell_of(packing.positions.col(k), cell_size)].push_back(k);

  long long overlapping = 0;
  std::optional<std::pair<int, int>> first_pair;
  double first_overlap = 0.0;
  for (int i = 0; i < count; ++i) {
    const Cell home = cell_of(packing.positions.col(i), cell_size);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto found = grid.find(Cell{home[0] + dx, home[1] + dy, home[2] + dz});
          if (found == grid.end()) continue;
          for (const int j : found->second) {
            if (j <= i) continue;
            const double gap = (packing.positions.col(i) - packing.positions.col(j)).norm();
            const double smaller = std::min(packing.radii[i], packing.radii[j]);
            const double overlap = packing.radii[i] + packing.radii[j] - gap;
            if (overlap <= overlap_tolerance_radii * smaller) continue;
            ++overlapping;
            // Report the pair with the smallest first index, then second: deterministic.
            if (!first_pair || std::pair(i, j) < *first_pair) {
              first_pair = std::pair(i, j);
              first_overlap = overlap / smaller;
            }
          }
        }
      }
    }
  }
  if (first_pair) {
    const auto [i, j] = *first_pair;
    throw InputError(fmt::format(
        "{}: particle overlaps {} by {:.4g} radii of the smaller sphere (tolerance {} radii); "
        "{} overlapping pair(s) in all",
        where(source, lines, j), name(lines, i), first_overlap, overlap_tolerance_radii,
        overlapping));
  }
}

void check_packing_between_punches(const Packing& packing, double z_lower, double z_upper,
                                   double overlap_tolerance_radii, const std::string& source,
                                   std::span<const int> lines) {
  if (!(z_lower < z_upper) || !std::isfinite(z_lower) || !std::isfinite(z_upper)) {
    throw std::invalid_argument("check_packing_between_punches: need finite z_lower < z_upper");
  }
  if (!(overlap_tolerance_radii >= 0.0)) {
    throw std::invalid_argument("check_packing_between_punches: overlap tolerance must be >= 0");
  }
  check_consistent(packing, source, lines);
  int outside = 0;
  std::optional<int> first;
  for (int k = 0; k < packing.size(); ++k) {
    const double z = packing.positions(2, k);
    const double allowance = overlap_tolerance_radii * packing.radii[k];
    if (z - packing.radii[k] < z_lower - allowance || z + packing.radii[k] > z_upper + allowance) {
      ++outside;
      if (!first) first = k;
    }
  }
  if (first) {
    const int k = *first;
    const double z = packing.positions(2, k);
    throw InputError(fmt::format(
        "{}: particle outside the punches: it spans z = [{}, {}] m, the punches are at "
        "bed.z_lower = {} m and bed.z_upper = {} m (tolerance {} radii); {} particle(s) outside "
        "in all",
        where(source, lines, k), z - packing.radii[k], z + packing.radii[k], z_lower, z_upper,
        overlap_tolerance_radii, outside));
  }
}

}  // namespace gcm::io
