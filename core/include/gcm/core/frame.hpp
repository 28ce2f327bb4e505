#pragma once
#include <string>

#include "gcm/core/contact_set.hpp"
#include "gcm/core/die.hpp"
#include "gcm/core/packing.hpp"

namespace gcm {

/// One equilibrium state of a compaction: what a frame file holds.
struct Frame {
  int step = 0;                   ///< load step; 0 is the initial bed
  double relative_density = 0.0;  ///< docs/physics.md §1
  Die die;                        ///< die radius and punch positions, m
  std::string law;                ///< contact law name ("hertz", "nonlocal")
  double residual = 0.0;          ///< max net force on a particle / mean contact force
  bool converged = false;         ///< the equilibrium criterion was met
  Packing packing;                ///< positions, radii, material indices (materials in run.json)
  ContactSet contacts;            ///< active contacts
};

}  // namespace gcm
