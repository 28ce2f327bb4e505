#pragma once
// The config as a JSON value, shared by config_io (config files) and run_manifest
// (the config embedded in run.json).
#include <filesystem>

#include "gcm/core/config.hpp"
#include "json_reader.hpp"

namespace gcm::io::detail {

/// Reads and validates a config object found at `where` (see config_io.hpp).
SimulationConfig config_from_json(const Json& value, const std::filesystem::path& base_dir,
                                  const JsonPath& where);

/// The resolved config, keys in the order of the documentation.
OrderedJson config_to_json_value(const SimulationConfig& config);

}  // namespace gcm::io::detail
