#pragma once
#include "gcm/solver/normal_force.hpp"

namespace gcm::solver {

/// Hertz's force P = n_H delta_+^(3/2) with the coefficients of hertz.hpp: the normal
/// force of the Hertz and the nonlocal laws. Its loops are inlined (the hot paths of the
/// mechanics and of the fixed point) and give the bits of hertz.hpp's formulas.
class HertzForce final : public NormalForce {
 public:
  double pair_coefficient(const Material& a, double radius_a, const Material& b,
                          double radius_b) const override;
  double wall_coefficient(const Material& material, double radius) const override;
  double force(double coefficient, double delta) const override;
  double slope(double coefficient, double delta) const override;
  double energy(double coefficient, double delta) const override;
  bool is_hertz() const override { return true; }
  double evaluate(const double* coefficient, const double* gap, const double* nonlocal, int begin,
                  int end, double* force_out, double* slope_out) const override;
  void forces(const double* coefficient, const double* gap, const double* nonlocal, int begin,
              int end, double* force_out) const override;
};

/// The one HertzForce (stateless), also the default force of a ContactNetwork.
const NormalForce& hertz_normal_force();

}  // namespace gcm::solver
