#pragma once
// The normal force behind a contact law: P as a function of the effective overlap
// delta = g + gNL of one contact, with a coefficient per contact from the two materials
// and radii (docs/physics.md §2). The mechanics, the contact network, the nonlocal fixed
// point and the frames ask the law's NormalForce instead of calling Hertz's formulas.
#include "gcm/core/material.hpp"

namespace gcm::solver {

class NormalForce {
 public:
  virtual ~NormalForce() = default;

  /// The coefficient k of a pair of spheres and of a sphere on a rigid wall, in the law's
  /// units (Hertz: n_H, N/m^1.5). Radii in m, > 0.
  virtual double pair_coefficient(const Material& a, double radius_a, const Material& b,
                                  double radius_b) const = 0;
  virtual double wall_coefficient(const Material& material, double radius) const = 0;

  /// P (N), dP/d(delta) (N/m) and the elastic energy (J, with energy' = P) at an overlap
  /// delta (m); all 0 for delta <= 0. P must be >= 0 and increasing.
  virtual double force(double coefficient, double delta) const = 0;
  virtual double slope(double coefficient, double delta) const = 0;
  virtual double energy(double coefficient, double delta) const = 0;

  /// Contact radius a (m) at overlap delta for the reduced radius R* (walls: R_i); Hertz's
  /// sqrt(R* delta_+) unless a law says otherwise (it only enters the frames).
  virtual double contact_radius(double reduced_radius, double delta) const;
  /// True only for Hertz's force with Hertz's coefficients (LawTraits::hertz_normal_force).
  virtual bool is_hertz() const { return false; }

  /// For c in [begin, end): force_out[c] = P and slope_out[c] = dP/d(delta) at
  /// delta = max(0, gap[c] + nonlocal[c]) with coefficient[c]; returns the sum of the
  /// energies, added in c order from 0 (callers rely on that order for their bits). A
  /// law may override it with an inlined loop giving the same values.
  virtual double evaluate(const double* coefficient, const double* gap, const double* nonlocal,
                          int begin, int end, double* force_out, double* slope_out) const;
  /// force_out[c] = P at gap[c] + nonlocal[c] for c in [begin, end) (the fixed point's map).
  virtual void forces(const double* coefficient, const double* gap, const double* nonlocal,
                      int begin, int end, double* force_out) const;
};

}  // namespace gcm::solver
