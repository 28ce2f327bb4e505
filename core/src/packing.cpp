#include "gcm/core/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <string>

namespace gcm {

namespace {

// The bits of v (< 2^21) spread to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

void sort_spatially(Packing& packing) {
  const int count = packing.size();
  if (count < 2) return;
  const double cell = 2.0 * packing.radii.mean();
  const Eigen::Vector3d lowest = packing.positions.rowwise().minCoeff();
  std::vector<std::uint64_t> key(count);
  for (int p = 0; p < count; ++p) {
    std::uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double index = std::floor((packing.positions(axis, p) - lowest[axis]) / cell);
      code |= spread_bits(static_cast<std::uint64_t>(std::clamp(index, 0.0, 2097151.0))) << axis;
    }
    key[p] = code;
  }
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  Packing sorted;
  sorted.positions.resize(3, count);
  sorted.radii.resize(count);
  sorted.material.resize(count);
  for (int k = 0; k < count; ++k) {
    sorted.positions.col(k) = packing.positions.col(order[k]);
    sorted.radii[k] = packing.radii[order[k]];
    sorted.material[k] = packing.material[order[k]];
  }
  packing.positions.swap(sorted.positions);
  packing.radii.swap(sorted.radii);
  packing.material.swap(sorted.material);
}

double Packing::solid_volume() const {
  return 4.0 / 3.0 * std::numbers::pi * radii.array().cube().sum();
}

std::string Packing::validate() const {
  const auto count = radii.size();
  if (positions.cols() != count || static_cast<Eigen::Index>(material.size()) != count) {
    return "positions, radii and material must have one entry per particle";
  }
  if (materials.empty()) return "at least one material is needed";
  for (Eigen::Index p = 0; p < count; ++p) {
    if (!positions.col(p).allFinite())
      return "particle " + std::to_string(p) + ": non-finite position";
    if (!std::isfinite(radii[p]) || radii[p] <= 0.0) {
      return "particle " + std::to_string(p) + ": radius must be finite and > 0";
    }
    if (material[p] < 0 || material[p] >= static_cast<int>(materials.size())) {
      return "particle " + std::to_string(p) + ": material index out of range";
    }
  }
  return {};
}

double relative_density(const Packing& packing, const Die& die) {
  return packing.solid_volume() / die.volume();
}

double height_for_density(const Packing& packing, const Die& die, double relative_density) {
  return packing.solid_volume() / (die.punch_area() * relative_density);
}

}  // namespace gcm
