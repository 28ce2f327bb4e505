#include "gcm/solver/normal_force.hpp"

#include <algorithm>

#include "gcm/solver/hertz.hpp"

namespace gcm::solver {

double NormalForce::contact_radius(double reduced_radius, double delta) const {
  return solver::contact_radius(reduced_radius, delta);
}

double NormalForce::evaluate(const double* coefficient, const double* gap, const double* nonlocal,
                             int begin, int end, double* force_out, double* slope_out) const {
  double sum = 0.0;
  for (int c = begin; c < end; ++c) {
    const double overlap = std::max(0.0, gap[c] + nonlocal[c]);
    force_out[c] = force(coefficient[c], overlap);
    slope_out[c] = slope(coefficient[c], overlap);
    sum += energy(coefficient[c], overlap);
  }
  return sum;
}

void NormalForce::forces(const double* coefficient, const double* gap, const double* nonlocal,
                         int begin, int end, double* force_out) const {
  for (int c = begin; c < end; ++c) {
    force_out[c] = force(coefficient[c], std::max(0.0, gap[c] + nonlocal[c]));
  }
}

}  // namespace gcm::solver
