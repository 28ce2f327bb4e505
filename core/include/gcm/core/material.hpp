#pragma once
#include <string>

namespace gcm {

/// An isotropic linear elastic material.
struct Material {
  double young_modulus = 0.0;  ///< E, Pa, > 0
  double poisson_ratio = 0.0;  ///< nu, -1 < nu < 0.5

  /// Plane-strain modulus E / (1 - nu^2), Pa.
  double plane_strain_modulus() const {
    return young_modulus / (1.0 - poisson_ratio * poisson_ratio);
  }
  /// Empty when valid, otherwise what is wrong (e.g. "young_modulus must be > 0").
  std::string validate() const;
};

}  // namespace gcm
