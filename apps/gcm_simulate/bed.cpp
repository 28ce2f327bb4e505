#include "bed.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "gcm/core/error.hpp"
#include "gcm/io/packing_io.hpp"
#include "gcm/solver/deposition.hpp"

namespace gcm::apps {
namespace {

std::vector<Material> materials_of(const SimulationConfig& config) {
  std::vector<Material> materials;
  for (const auto& entry : config.particles.materials) materials.push_back(entry.material);
  return materials;
}

// Material indices by number fraction: counts rounded so they sum to N, then shuffled
// with the bed's seed (std::shuffle's result is implementation-defined, so a
// Fisher-Yates on raw 64-bit draws keeps beds identical across compilers).
std::vector<int> assign_materials(const SimulationConfig& config, int count) {
  std::vector<int> material;
  const auto& entries = config.particles.materials;
  double cumulative = 0.0;
  int assigned = 0;
  for (std::size_t m = 0; m < entries.size(); ++m) {
    cumulative += entries[m].fraction;
    const int until =
        m + 1 == entries.size() ? count : static_cast<int>(std::lround(cumulative * count));
    for (; assigned < until; ++assigned) material.push_back(static_cast<int>(m));
  }
  std::mt19937_64 random(config.bed.seed ^ 0x9E3779B97F4A7C15ull);
  for (int k = count - 1; k > 0; --k) {
    const auto pick = static_cast<int>(random() % static_cast<std::uint64_t>(k + 1));
    std::swap(material[k], material[pick]);
  }
  return material;
}

Die die_of_bed(const Packing& packing, double die_radius, const BedConfig& bed) {
  const double low = (packing.positions.row(2).transpose() - packing.radii).minCoeff();
  const double high = (packing.positions.row(2).transpose() + packing.radii).maxCoeff();
  return Die{.radius = die_radius,
             .z_lower = bed.z_lower.value_or(low),
             .z_upper = bed.z_upper.value_or(high)};
}

}  // namespace

Bed make_bed(const SimulationConfig& config) {
  Bed bed;
  const double die_radius = 0.5 * config.die.diameter;
  if (config.bed.method == BedMethod::file) {
    const io::PackingFile file = io::read_packing_file(config.bed.path, materials_of(config));
    bed.packing = file.packing;
    const std::string source = config.bed.path.string();
    io::check_packing_in_die(bed.packing, die_radius, io::kDefaultOverlapToleranceRadii, source,
                             file.lines);
    bed.die = die_of_bed(bed.packing, die_radius, config.bed);
    // check_packing_between_punches takes z_lower < z_upper as given; a bed.z_lower above
    // the packing, or coordinates so large that z - R == z + R, would break that.
    if (!(std::isfinite(bed.die.z_lower) && std::isfinite(bed.die.z_upper) &&
          bed.die.z_lower < bed.die.z_upper)) {
      throw InputError(fmt::format(
          "{}: no room between the punches: bed.z_lower = {} m, bed.z_upper = {} m (by default "
          "the lowest and highest sphere surfaces)",
          source, bed.die.z_lower, bed.die.z_upper));
    }
    io::check_packing_between_punches(bed.packing, bed.die.z_lower, bed.die.z_upper,
                                      io::kDefaultOverlapToleranceRadii, source, file.lines);
    bed.summary = fmt::format("imported {} spheres from {}", bed.packing.size(), source);
    return bed;
  }
  const int count = config.particles.count;
  bed.packing.radii = Eigen::VectorXd::Constant(count, config.particles.radius);
  bed.packing.materials = materials_of(config);
  bed.packing.material = assign_materials(config, count);
  solver::DepositionOptions options;
  options.die_radius = die_radius;
  options.seed = config.bed.seed;
  const solver::DepositionSummary summary =
      solver::deposit_ballistic(bed.packing.radii, options, bed.packing.positions);
  if (!summary.ok()) throw InputError("bed: ballistic deposition failed: " + summary.message);
  bed.die = die_of_bed(bed.packing, die_radius, config.bed);
  bed.summary = fmt::format("deposited {} spheres in {:.2f} s (packing fraction {:.4f})", count,
                            summary.seconds, summary.packing_fraction);
  return bed;
}

}  // namespace gcm::apps
