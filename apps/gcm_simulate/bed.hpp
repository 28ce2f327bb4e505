#pragma once
// The initial bed of a run: deposited (ballistic) or imported (file), with its die.
#include <string>

#include "gcm/core/config.hpp"
#include "gcm/core/die.hpp"
#include "gcm/core/packing.hpp"

namespace gcm::apps {

struct Bed {
  Packing packing;
  Die die;              ///< punches at the bed's lowest and highest sphere surfaces by default
  std::string summary;  ///< one line on how it was made
};

/// Builds the bed the config describes. Throws InputError for a bad packing file or a
/// bed that cannot be deposited.
Bed make_bed(const SimulationConfig& config);

}  // namespace gcm::apps
