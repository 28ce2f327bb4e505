#pragma once
// Random numbers with a portable output for the drop points of the deposition: the
// engine is fully specified by the standard, the uniform is built from its top 53
// bits, and no std:: distribution (whose output differs between libraries) is used.
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "deposition_vector.hpp"

namespace gcm::solver::detail {

class PortableRandom {
 public:
  explicit PortableRandom(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // A uniform point of the disc of radius r (rejection keeps it trigonometry-free).
  std::array<double, 2> in_disc(double r) {
    for (;;) {
      const double x = 2.0 * uniform() - 1.0;
      const double y = 2.0 * uniform() - 1.0;
      if (x * x + y * y <= 1.0) return {r * x, r * y};
    }
  }
  // A uniform horizontal unit vector.
  V3 horizontal() {
    for (;;) {
      const auto p = in_disc(1.0);
      const double n2 = p[0] * p[0] + p[1] * p[1];
      if (n2 > 1e-4) {
        const double n = std::sqrt(n2);
        return {p[0] / n, p[1] / n, 0.0};
      }
    }
  }
  double sign() { return (engine_() >> 63) != 0 ? 1.0 : -1.0; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace gcm::solver::detail
