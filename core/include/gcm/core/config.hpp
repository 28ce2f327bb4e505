#pragma once
// The simulation config (DESIGN.md section 3), every field with its default.
// io reads it strictly from JSON and writes it back resolved; the apps hand its
// sections to the solver.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gcm/core/material.hpp"
#include "gcm/core/options.hpp"

namespace gcm {

struct MaterialEntry {
  Material material;
  double fraction = 1.0;  ///< number fraction in a mixture, (0, 1]; fractions sum to 1
};

struct ParticlesConfig {
  int count = 0;                         ///< for generated beds, >= 1
  double radius = 0.0;                   ///< m, for generated beds, > 0
  std::vector<MaterialEntry> materials;  ///< at least one
};

struct DieConfig {
  double diameter = 0.0;  ///< m, > 0
};

enum class BedMethod { ballistic, file };
std::string to_string(BedMethod method);
BedMethod bed_method_from_string(const std::string& name);

struct BedConfig {
  BedMethod method = BedMethod::ballistic;
  std::uint64_t seed = 1;         ///< ballistic deposition
  std::filesystem::path path;     ///< file: CSV or LAMMPS dump; relative to the config
  std::optional<double> z_lower;  ///< file: lower punch, m; default lowest sphere surface
  std::optional<double> z_upper;  ///< file: upper punch, m; default highest sphere surface
};

enum class LawType { hertz, nonlocal };
std::string to_string(LawType law);
LawType law_from_string(const std::string& name);

struct LawConfig {
  LawType type = LawType::hertz;
  NonlocalOptions nonlocal;
};

struct OutputConfig {
  int every = 1;     ///< write every k-th load step (the last always), >= 1
  bool vtk = false;  ///< also write ParaView files
};

struct SimulationConfig {
  ParticlesConfig particles;
  DieConfig die;
  BedConfig bed;
  LawConfig law;
  CompactionOptions compaction;
  EquilibriumOptions solver;
  OutputConfig output;
};

}  // namespace gcm
