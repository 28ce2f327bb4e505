// gcm_analysis_synthetic_run OUT_DIR [particles] [frames] [law]
//
// Writes a run directory of synthetic frames (synthetic_frames.hpp) at the size of the
// reference study: by default about 40,000 spheres in a die of 40 diameters and 126
// frames (the initial bed and 125 steps uniform in punch displacement from rho = 0.575 to
// 1). For timing gcm-analyze; the frames are statistical, not mechanical.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>

#include "gcm/io/config_io.hpp"
#include "gcm/io/provenance.hpp"
#include "gcm/io/run_directory.hpp"
#include "synthetic_frames.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: gcm_analysis_synthetic_run OUT_DIR [particles] [frames] [law]\n");
    return 2;
  }
  try {
    const std::filesystem::path out = argv[1];
    const int particles = argc > 2 ? std::stoi(argv[2]) : 40000;
    const int frames = argc > 3 ? std::stoi(argv[3]) : 126;
    const std::string law = argc > 4 ? argv[4] : "hertz";
    gcm::analysis::testing::LatticeBed bed{.die_radius_radii = 40.0, .layers = 1, .law = law};
    const auto per_layer = static_cast<int>(bed.sites().size());
    bed.layers =
        std::max(1, static_cast<int>(std::lround(static_cast<double>(particles) / per_layer)));
    const std::string config =
        fmt::format(R"({{
        "particles": {{"count": {}, "radius": {},
                      "materials": [{{"young_modulus": 7e9, "poisson_ratio": 0.35}}]}},
        "die": {{"diameter": {}}},
        "bed": {{"method": "ballistic", "seed": 1}},
        "law": {{"type": "{}"}},
        "compaction": {{"steps": {}, "final_relative_density": 1.0}}}})",
                    bed.particles(), bed.radius, 2.0 * bed.die_radius_radii * bed.radius, law,
                    std::max(1, frames - 1));
    const gcm::SimulationConfig parsed =
        gcm::io::parse_config(config, out.parent_path(), "synthetic.json");
    gcm::io::RunDirectory run =
        gcm::io::RunDirectory::create(out, parsed, gcm::io::current_provenance(1, 1), bed.traits());
    gcm::analysis::testing::SyntheticLaws laws;
    if (law == "nonlocal") laws.k_nl = 3466e6;
    // Uniform in punch displacement: H from H(0.575) to H(1).
    const double h0 = 1.0 / 0.575, h1 = 1.0;
    for (int k = 0; k < frames; ++k) {
      const double h = h0 + (h1 - h0) * k / std::max(1, frames - 1);
      const double rho = 1.0 / h;
      run.commit_frame(gcm::analysis::testing::lattice_frame(bed, laws, rho, k, 1000 + k),
                       {.iterations = 1, .seconds = 0.0});
      fmt::print(stderr, "\rframe {}/{} rho {:.4f} ({} particles)", k + 1, frames, rho,
                 bed.particles());
    }
    run.set_status(gcm::io::RunStatus::complete);
    fmt::print(stderr, "\n");
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gcm_analysis_synthetic_run: {}\n", e.what());
    return 1;
  }
}
