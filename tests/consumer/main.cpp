// Links gcm::solver from an installed gcm and checks one number: the Hertz coefficient
// of two equal spheres of docs/physics.md §7 V1 (1329.5347 N/mm^1.5).
#include <cmath>
#include <cstdio>

#include "gcm/solver/hertz.hpp"

int main() {
  const gcm::Material material{.young_modulus = 7.0e9, .poisson_ratio = 0.35};
  const double n = gcm::solver::hertz_pair_coefficient(material, 1.25e-4, material, 1.25e-4);
  const double per_mm = n / std::pow(1e-3, -1.5);
  std::printf("n_H = %.4f N/mm^1.5\n", per_mm);
  return std::abs(per_mm - 1329.5347) < 1e-3 ? 0 : 1;
}
