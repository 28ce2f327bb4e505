#pragma once
// Contact kernels: pure functions of material and geometry (docs/physics.md §2-§3).
// SI units throughout: Pa, m, N.
#include <cmath>
#include <numbers>

#include "gcm/core/material.hpp"

namespace gcm::solver {

/// Hertz coefficient of two spheres, n_H = (4/3) E* sqrt(R*), N/m^(3/2), with
/// 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j and 1/R* = 1/R_i + 1/R_j.
inline double hertz_pair_coefficient(const Material& a, double radius_a, const Material& b,
                                     double radius_b) {
  const double compliance = 1.0 / a.plane_strain_modulus() + 1.0 / b.plane_strain_modulus();
  const double reduced_radius = 1.0 / (1.0 / radius_a + 1.0 / radius_b);
  return 4.0 / 3.0 / compliance * std::sqrt(reduced_radius);
}

/// Hertz coefficient of a sphere on a rigid flat wall, (4/3) E/(1-nu^2) sqrt(R), N/m^(3/2).
inline double hertz_wall_coefficient(const Material& material, double radius) {
  return 4.0 / 3.0 * material.plane_strain_modulus() * std::sqrt(radius);
}

/// Hertz force P = n_H delta_+^(3/2), N, for an effective overlap delta = g + gNL (m).
inline double hertz_force(double coefficient, double delta) {
  return delta > 0.0 ? coefficient * delta * std::sqrt(delta) : 0.0;
}

/// dP/d(delta) = (3/2) n_H delta_+^(1/2), N/m.
inline double hertz_force_derivative(double coefficient, double delta) {
  return delta > 0.0 ? 1.5 * coefficient * std::sqrt(delta) : 0.0;
}

/// Elastic energy (2/5) n_H delta_+^(5/2), J.
inline double hertz_energy(double coefficient, double delta) {
  return delta > 0.0 ? 0.4 * coefficient * delta * delta * std::sqrt(delta) : 0.0;
}

/// Contact radius a = sqrt(R* delta_+), m (walls: R* = R_i).
inline double contact_radius(double reduced_radius, double delta) {
  return delta > 0.0 ? std::sqrt(reduced_radius * delta) : 0.0;
}

/// Nonlocal compliance C = 1/n_NL, m/N: the Boussinesq normal displacement at one
/// contact of a sphere (material, radius) per unit normal force at another contact,
/// the two seen from the centre at an angle theta, with s = sin(theta/2) in (0, 1]:
///   C = (1+nu) [-2(1-nu) - 2(1-2nu) s + (7-8nu) s^2] / (4 pi E R s).
/// Negative below theta* (78.4 deg for nu = 0.35), positive above. Computed directly,
/// so the pole of the paper's n_NL at C = 0 never appears.
inline double nonlocal_compliance(const Material& material, double radius, double s) {
  const double nu = material.poisson_ratio;
  const double bracket = -2.0 * (1.0 - nu) - 2.0 * (1.0 - 2.0 * nu) * s + (7.0 - 8.0 * nu) * s * s;
  return (1.0 + nu) * bracket / (4.0 * std::numbers::pi * material.young_modulus * radius * s);
}

/// dC/ds of nonlocal_compliance, m/N: (1+nu) [2(1-nu) / s^2 + 7 - 8nu] / (4 pi E R), > 0.
inline double nonlocal_compliance_slope(const Material& material, double radius, double s) {
  const double nu = material.poisson_ratio;
  return (1.0 + nu) * (2.0 * (1.0 - nu) / (s * s) + 7.0 - 8.0 * nu) /
         (4.0 * std::numbers::pi * material.young_modulus * radius);
}

}  // namespace gcm::solver
