#pragma once
// A test-only contact law: a linear spring P = k delta_+ with one stiffness k for every
// contact (config key law.stiffness, N/m, > 0, default 1e5) and no nonlocal term. It shows
// that a law is one file pair and one registration line: nothing else in gcm names it.
#include <memory>
#include <vector>

#include "gcm/solver/contact_law.hpp"

namespace gcm::testing {

/// P = k delta_+, dP/d(delta) = k, energy k delta_+^2 / 2; the coefficient is k itself.
class LinearSpringForce final : public solver::NormalForce {
 public:
  explicit LinearSpringForce(double stiffness) : stiffness_(stiffness) {}
  double pair_coefficient(const Material&, double, const Material&, double) const override {
    return stiffness_;
  }
  double wall_coefficient(const Material&, double) const override { return stiffness_; }
  double force(double k, double delta) const override { return delta > 0.0 ? k * delta : 0.0; }
  double slope(double k, double delta) const override { return delta > 0.0 ? k : 0.0; }
  double energy(double k, double delta) const override {
    return delta > 0.0 ? 0.5 * k * delta * delta : 0.0;
  }

 private:
  double stiffness_;
};

class LinearSpringLaw final : public solver::ContactLaw {
 public:
  static constexpr double kDefaultStiffness = 1e5;  ///< N/m

  explicit LinearSpringLaw(double stiffness) : force_(stiffness), stiffness_(stiffness) {}
  /// The registry's factory: reads law.stiffness.
  static std::unique_ptr<solver::ContactLaw> make(const LawConfig& section);

  std::string_view name() const override { return "linear_spring"; }
  double reach(double) const override { return 0.0; }
  bool has_nonlocal_term() const override { return false; }
  const solver::NormalForce& normal_force() const override { return force_; }
  std::vector<LawSetting> settings() const override { return {{"stiffness", stiffness_}}; }
  solver::NonlocalSummary solve_nonlocal(const solver::ContactNetwork& network,
                                         std::vector<double>& nonlocal,
                                         double tolerance) const override;

 private:
  LinearSpringForce force_;
  double stiffness_;
};

}  // namespace gcm::testing
