#pragma once
#include "gcm/solver/contact_law.hpp"

namespace gcm::solver {

/// The nonlocal contact formulation (Gonzalez & Cuitino 2012; PHYSICS.md section 3):
///   gNL_c = sum_{k in C(i), k != c} P_k C_i(c,k) + sum_{k in C(j), k != c} P_k C_j(c,k),
/// C the Boussinesq compliance of the particle at the vertex (hertz.hpp), walls in the
/// sums of their particle and with no sum of their own. Solved at fixed positions by
/// fixed-point iteration with Anderson acceleration, warm-started; divergence (gNL
/// beyond divergence_radii R or non-finite) and stagnation are reported as
/// "no nonlocal equilibrium". Cost per iteration O(sum_p Z_p^2), about 170 N.
class NonlocalLaw final : public ContactLaw {
 public:
  explicit NonlocalLaw(const NonlocalOptions& options) : options_(options) {}
  std::string_view name() const override { return "nonlocal"; }
  double reach(double mean_radius) const override { return options_.near_gap * mean_radius; }
  NonlocalSummary solve_nonlocal(const ContactNetwork& network, std::vector<double>& nonlocal,
                                 double tolerance) const override;
  const NonlocalOptions& options() const { return options_; }

 private:
  NonlocalOptions options_;
};

}  // namespace gcm::solver
