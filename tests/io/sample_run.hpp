#pragma once
// A small run for the tests of the run directory and of what is written into it: the
// config of 5 spheres of two materials under the nonlocal law, its material table, and
// a new run of it.
#include <filesystem>
#include <vector>

#include "gcm/io/config_io.hpp"
#include "gcm/io/provenance.hpp"
#include "gcm/io/run_directory.hpp"

namespace gcm::io::testing {

inline SimulationConfig small_config() {
  return parse_config(R"({
      "particles": {"count": 5, "radius": 1.25e-4,
                    "materials": [{"young_modulus": 7e9, "poisson_ratio": 0.35, "fraction": 0.5},
                                  {"young_modulus": 3e9, "poisson_ratio": 0.45, "fraction": 0.5}]},
      "die": {"diameter": 0.01},
      "bed": {"method": "ballistic", "seed": 77},
      "law": {"type": "nonlocal"}})",
                      "/base", "small.json");
}

/// small_config()'s materials, as run.json lists them.
inline const std::vector<Material> kSmallMaterials = {
    {.young_modulus = 7e9, .poisson_ratio = 0.35}, {.young_modulus = 3e9, .poisson_ratio = 0.45}};

/// RunDirectory::create of small_config() in `dir` (provenance: 2 threads).
inline RunDirectory new_run(const std::filesystem::path& dir) {
  const SimulationConfig config = small_config();
  return RunDirectory::create(dir, config, current_provenance(2, config.bed.seed),
                              LawTraits{.nonlocal_term = true, .hertz_normal_force = true});
}

}  // namespace gcm::io::testing
