#include "bed.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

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

std::vector<double> material_fractions(const SimulationConfig& config) {
  std::vector<double> fractions;
  for (const auto& entry : config.particles.materials) fractions.push_back(entry.fraction);
  return fractions;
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
    const io::PackingFile file = io::read_packing_file(config.bed.path, materials_of(config),
                                                       {.dump_step = config.bed.dump_step});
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
  // Radii and materials from their own streams of the bed's seed (solver::draw_radii,
  // draw_materials): the same seed gives the same bed in gcm-deposit.
  const int count = config.particles.count;
  bed.packing.radii = solver::draw_radii(config.particles.radius, count, config.bed.seed);
  bed.packing.materials = materials_of(config);
  bed.packing.material = solver::draw_materials(material_fractions(config), count, config.bed.seed);
  solver::DepositionOptions options;
  options.die_radius = die_radius;
  options.seed = config.bed.seed;
  const solver::DepositionSummary summary =
      solver::deposit_ballistic(bed.packing.radii, options, bed.packing.positions);
  if (!summary.ok()) throw InputError("bed: ballistic deposition failed: " + summary.message);
  bed.die = die_of_bed(bed.packing, die_radius, config.bed);
  bed.summary = fmt::format(
      "deposited {} spheres, radius {}, in {:.2f} s (packing fraction {:.4f} overall, {:.4f} "
      "bulk)",
      count, config.particles.radius.describe(), summary.seconds, summary.packing_fraction,
      summary.bulk_packing_fraction);
  return bed;
}

}  // namespace gcm::apps
