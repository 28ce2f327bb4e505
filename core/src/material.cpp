#include "gcm/core/material.hpp"

#include <cmath>

namespace gcm {

std::string Material::validate() const {
  if (!std::isfinite(young_modulus) || young_modulus <= 0.0) {
    return "young_modulus must be a finite number > 0 (Pa)";
  }
  if (!std::isfinite(poisson_ratio) || poisson_ratio <= -1.0 || poisson_ratio >= 0.5) {
    return "poisson_ratio must be in (-1, 0.5)";
  }
  return {};
}

}  // namespace gcm
