#pragma once
// Reading and writing the simulation config (docs/design.md §3.1).
//
// The reader is strict: unknown keys, wrong types, missing required keys, values out
// of range and inconsistent combinations are InputErrors whose one-line message names
// the file, the JSON path and the allowed range, for example
//
//   config.json: particles.materials[0].poisson_ratio: must be in (-1, 0.5), got 0.7
//
// Keys (SI units) and what is required; everything else has the default of
// core/config.hpp and core/options.hpp:
//
//   particles   required. materials (required, >= 1 entry) [{young_modulus (required, Pa),
//               poisson_ratio (required), fraction (number fraction, default 1)}];
//               count and radius are required with bed.method "ballistic" and
//               refused with "file" (the particles then come from the file).
//               radius is a number (m: every sphere alike) or an object with
//               "distribution" and that distribution's keys, all required (m, except
//               sigma and fractions; gcm::RadiusDistribution):
//                 {"distribution": "monodisperse", "radius"}
//                 {"distribution": "uniform", "min", "max"}
//                 {"distribution": "normal", "mean", "std_dev", "min", "max"}   (truncated)
//                 {"distribution": "lognormal", "median" or "mu", "sigma", "min", "max"}
//                 {"distribution": "table", "table": [{"radius", "fraction"}, ...]}
//               Keys of another distribution are refused; 0 < min < max; [min, max]
//               must hold >= 1e-6 of the untruncated law; table radii distinct, table
//               fractions in (0, 1] summing to 1 within 1e-9. mu = ln(median / 1 m) is
//               written back as median. The resolved config writes a monodisperse
//               radius as a plain number.
//   die         required. diameter (m).
//   bed         method "ballistic" (default) with seed (unsigned integer), or "file"
//               with path (required; relative to the config's directory) and optional
//               z_lower, z_upper (m) and dump_step (the TIMESTEP of the snapshot of a
//               LAMMPS dump, an integer >= 0; default the last). Keys of the other method
//               are refused.
//   law         type (a string, default "hertz") and the law's own keys, kept as written
//               (gcm::LawConfig): scalars only here; the law named by type reads and
//               validates them when the solver makes it (docs/design.md §2.1).
//   compaction  steps, final_relative_density, schedule ("displacement", "density",
//               "list"), densities (only with "list"), max_bisections.
//   solver      the EquilibriumOptions fields.
//   output      every, vtk.
//
// Types: an integer literal is fine for a float field; a fractional literal (2.0, 1e3)
// for an integer field is an error; booleans are not numbers; JSON has no NaN and a
// literal that overflows a double (1e999) is an error.
//
// Cross-field rules:
//   - material fractions sum to 1 within 1e-9 (ballistic beds; file beds take the
//     material of each particle from the file);
//   - ballistic: die.diameter >= 6 x the largest radius (3 particle diameters, the die
//     rule of deposition, gcm/core/die.hpp), and particles.count at most what fits in the
//     die at random close packing (0.64) in a column 1000 mean diameters high, i.e.
//     count <= 960 (D/2)^2 <R> / <R^3> (960 (D/2)^2 / R^2 for equal spheres). The
//     paper's bed is about 0.6 die diameters high;
//     the bound only catches absurd inputs (a wrong exponent, a die in mm) before a
//     deposition that would run for days or exhaust memory;
//   - bed.z_lower < bed.z_upper when both are given.
//
// Usage:
//   gcm::SimulationConfig config = gcm::io::read_config("study/config.json");
//   std::string resolved = gcm::io::config_to_json(config);  // into the run directory
#include <filesystem>
#include <string>
#include <string_view>

#include "gcm/core/config.hpp"

namespace gcm::io {

/// Reads and validates a config file. bed.path is resolved against the file's
/// directory and stored absolute. Throws InputError (unreadable file, bad JSON, any
/// violation above); messages start with the file name as given.
SimulationConfig read_config(const std::filesystem::path& file);

/// Same as read_config for text already in memory: relative paths are resolved against
/// `base_dir` (made absolute), and messages start with `source_name`.
SimulationConfig parse_config(std::string_view json_text, const std::filesystem::path& base_dir,
                              std::string_view source_name);

/// The resolved config as pretty-printed JSON (2-space indent), every default filled in
/// and only the keys that apply to the chosen bed method and schedule. Doubles are
/// printed with round-trip precision, so parse_config(config_to_json(c)) reproduces c
/// exactly for any c that parse_config returned.
std::string config_to_json(const SimulationConfig& config);

}  // namespace gcm::io
