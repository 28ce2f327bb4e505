// Fuzzes the packing importers (io::read_packing_file: CSV and LAMMPS dumps, told apart
// by content; dumps also at bed.dump_step 0) and the geometric checks run on what they
// accept. Any outcome but a packing or an InputError is a finding. An accepted packing
// must hold what packing_io.hpp promises: consistent sizes, finite positions, radii > 0,
// material indices in range, one line number per particle.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_input_file.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/packing_io.hpp"

namespace {

const std::vector<gcm::Material> kMaterials = {
    {.young_modulus = 7e9, .poisson_ratio = 0.35},
    {.young_modulus = 2e11, .poisson_ratio = 0.3},
    {.young_modulus = 1e9, .poisson_ratio = -0.5},
};

void check_invariants(const gcm::io::PackingFile& file) {
  const gcm::Packing& packing = file.packing;
  const auto count = packing.radii.size();
  if (count < 1 || packing.positions.cols() != count ||
      static_cast<long>(packing.material.size()) != count ||
      static_cast<long>(file.lines.size()) != count || packing.materials.size() != 3) {
    __builtin_trap();
  }
  for (long k = 0; k < count; ++k) {
    if (!packing.positions.col(k).allFinite() || !(packing.radii[k] > 0.0) ||
        !std::isfinite(packing.radii[k])) {
      __builtin_trap();
    }
    const int material = packing.material[static_cast<std::size_t>(k)];
    if (material < 0 || material >= 3 || file.lines[static_cast<std::size_t>(k)] < 1) {
      __builtin_trap();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const gcm::fuzz::InputFile input(".packing");
  const std::filesystem::path& path = input.write(data, size);
  gcm::io::PackingFile file;
  try {
    file = gcm::io::read_packing_file(path, kMaterials);
  } catch (const gcm::InputError&) {
    return 0;
  }
  check_invariants(file);
  // The snapshot of TIMESTEP 0 (bed.dump_step), when there is one: the selection path.
  try {
    check_invariants(gcm::io::read_packing_file(path, kMaterials, {.dump_step = 0}));
  } catch (const gcm::InputError&) {
  }
  const gcm::Packing& packing = file.packing;
  // The checks gcm-simulate runs next, on a die that some inputs fit.
  try {
    gcm::io::check_packing_in_die(packing, 1e-2, gcm::io::kDefaultOverlapToleranceRadii, "fuzz",
                                  file.lines);
  } catch (const gcm::InputError&) {
  }
  const double low = (packing.positions.row(2).transpose() - packing.radii).minCoeff();
  const double high = (packing.positions.row(2).transpose() + packing.radii).maxCoeff();
  if (std::isfinite(low) && std::isfinite(high) && low < high) {
    try {
      gcm::io::check_packing_between_punches(packing, low + 0.25 * (high - low), high, 0.0, "fuzz",
                                             file.lines);
    } catch (const gcm::InputError&) {
    }
  }
  return 0;
}
