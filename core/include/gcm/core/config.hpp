#pragma once
// The simulation config (docs/design.md §3.1), every field with its default.
// io reads it strictly from JSON and writes it back resolved; the apps hand its
// sections to the solver.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gcm/core/law_config.hpp"
#include "gcm/core/material.hpp"
#include "gcm/core/options.hpp"
#include "gcm/core/radius_distribution.hpp"

namespace gcm {

struct MaterialEntry {
  Material material;
  double fraction = 1.0;  ///< number fraction in a mixture, (0, 1]; fractions sum to 1
};

struct ParticlesConfig {
  int count = 0;                         ///< for generated beds, >= 1
  RadiusDistribution radius;             ///< for generated beds (JSON: a number or an object)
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
  std::filesystem::path path;     ///< file: CSV, LAMMPS dump or data file; relative to the config
  std::optional<double> z_lower;  ///< file: lower punch, m; default lowest sphere surface
  std::optional<double> z_upper;  ///< file: upper punch, m; default highest sphere surface
  /// file, LAMMPS dumps: the TIMESTEP of the snapshot to import (>= 0); default the last
  std::optional<std::uint64_t> dump_step;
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
