#pragma once
#include "gcm/solver/contact_law.hpp"

namespace gcm::solver {

/// Hertz theory: independent pair interactions, gNL = 0, P = n_H g_+^(3/2)
/// (H. Hertz 1882; K. L. Johnson, Contact Mechanics, 1985, section 4.2).
/// Its config section takes no key besides `type`.
class HertzLaw final : public ContactLaw {
 public:
  /// The registry's factory: refuses any key.
  static std::unique_ptr<ContactLaw> make(const LawConfig& section);
  std::string_view name() const override { return "hertz"; }
  double reach(double) const override { return 0.0; }
  bool has_nonlocal_term() const override { return false; }
  NonlocalSummary solve_nonlocal(const ContactNetwork& network, std::vector<double>& nonlocal,
                                 double tolerance) const override;
};

}  // namespace gcm::solver
