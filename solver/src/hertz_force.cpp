#include "gcm/solver/hertz_force.hpp"

#include <algorithm>

#include "gcm/solver/hertz.hpp"

namespace gcm::solver {

double HertzForce::pair_coefficient(const Material& a, double radius_a, const Material& b,
                                    double radius_b) const {
  return hertz_pair_coefficient(a, radius_a, b, radius_b);
}

double HertzForce::wall_coefficient(const Material& material, double radius) const {
  return hertz_wall_coefficient(material, radius);
}

double HertzForce::force(double coefficient, double delta) const {
  return hertz_force(coefficient, delta);
}

double HertzForce::slope(double coefficient, double delta) const {
  return hertz_force_derivative(coefficient, delta);
}

double HertzForce::energy(double coefficient, double delta) const {
  return hertz_energy(coefficient, delta);
}

double HertzForce::evaluate(const double* coefficient, const double* gap, const double* nonlocal,
                            int begin, int end, double* force_out, double* slope_out) const {
  double sum = 0.0;
  for (int c = begin; c < end; ++c) {
    // No branch on open contacts (about half the candidates, in no pattern a predictor
    // can learn): std::max(0, x) is maxsd, NaN gives 0, and they add exact zeros.
    const double overlap = std::max(0.0, gap[c] + nonlocal[c]);
    const double force = hertz_force(coefficient[c], overlap);
    force_out[c] = force;
    slope_out[c] = hertz_force_derivative(coefficient[c], overlap);
    sum += 0.4 * force * overlap;  // (2/5) n_H delta^(5/2), from the force already computed
  }
  return sum;
}

void HertzForce::forces(const double* coefficient, const double* gap, const double* nonlocal,
                        int begin, int end, double* force_out) const {
  for (int c = begin; c < end; ++c)
    force_out[c] = hertz_force(coefficient[c], gap[c] + nonlocal[c]);
}

const NormalForce& hertz_normal_force() {
  static const HertzForce force;
  return force;
}

}  // namespace gcm::solver
