#include "run_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gcm/core/error.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/io/frame_io.hpp"

namespace gcm::apps {
namespace {

// run.json stores doubles with round-trip precision; the slack only absorbs a writer that
// printed fewer digits.
bool same(double a, double b) {
  return a == b || std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}

// The config without what makes one realisation of it (the bed's seed) and without what
// does not change the frames (the output section): runs with equal protocols are
// realisations of one ensemble. Imported beds are no realisations of a seeded protocol.
std::string protocol_of(SimulationConfig config) {
  if (config.bed.method != BedMethod::ballistic) return {};
  config.bed.seed = 0;
  config.output = OutputConfig{};
  return io::config_to_json(config);
}

}  // namespace

RunSource open_run(const std::filesystem::path& dir, analysis::RunRole role) {
  RunSource source;
  source.dir = dir;
  source.manifest = io::read_run(dir);
  source.info.path = dir.string();
  source.info.law = source.manifest.config.law.type;
  source.info.traits = source.manifest.law_traits;
  for (const MaterialEntry& entry : source.manifest.config.particles.materials) {
    source.info.materials.push_back(entry.material);
  }
  source.info.status = io::to_string(source.manifest.status);
  source.info.message = source.manifest.message;
  source.info.role = role;
  source.info.protocol = protocol_of(source.manifest.config);
  source.info.bed_seed = source.manifest.config.bed.seed;
  return source;
}

Frame RunSource::load(int k) const {
  const io::FrameRecord& record = manifest.frames[static_cast<std::size_t>(k)];
  const std::filesystem::path file = dir / record.file;
  Frame frame = io::read_frame(file);  // InputError naming the file for any bad frame
  const std::string name = file.string();
  auto mismatch = [&](const std::string& what) {
    throw InputError(
        fmt::format("{}: {} does not match run.json ({})", name, what, io::run_file(dir).string()));
  };
  if (io::file_checksum(file) != record.checksum) {
    mismatch("the SHA-256 checksum (the file was changed or replaced after the run wrote it)");
  }
  if (frame.step != record.step)
    mismatch(fmt::format("step {} (run.json: {})", frame.step, record.step));
  if (!same(frame.relative_density, record.relative_density)) mismatch("relative_density");
  if (!same(frame.die.z_lower, record.z_lower)) mismatch("z_lower");
  if (!same(frame.die.z_upper, record.z_upper)) mismatch("z_upper");
  if (frame.converged != record.converged) mismatch("converged");
  if (frame.law != info.law)
    mismatch(fmt::format("law '{}' (run.json: '{}')", frame.law, info.law));
  if (!same(2.0 * frame.die.radius, manifest.config.die.diameter)) {
    mismatch(fmt::format("die_radius {} m (run.json die diameter {} m)", frame.die.radius,
                         manifest.config.die.diameter));
  }
  for (int m : frame.packing.material) {
    if (m >= static_cast<int>(info.materials.size())) {
      mismatch(fmt::format("material index {} ({} materials listed)", m, info.materials.size()));
    }
  }
  frame.packing.materials = info.materials;
  return frame;
}

}  // namespace gcm::apps
