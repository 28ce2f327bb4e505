#pragma once
// What the analysis may assume about a contact law, so that it asks the law instead of
// comparing names (docs/design.md §2). gcm-simulate records them in run.json.

namespace gcm {

struct LawTraits {
  /// gNL can be non-zero: the pressures have a nonlocal part (two-term fits).
  bool nonlocal_term = false;
  /// P = n_H (g + gNL)_+^(3/2) with Hertz's coefficients: a Hertz run of the same
  /// Poisson ratio can supply the K_H, beta_H of this law's pressure fits.
  bool hertz_normal_force = true;

  /// Hertz theory itself (local and Hertz's force): its runs are Hertz references.
  bool is_hertz() const { return hertz_normal_force && !nonlocal_term; }
  /// A nonlocal law over Hertz's force: its pressure fits hold a Hertz run's K_H, beta_H.
  bool wants_hertz_reference() const { return hertz_normal_force && nonlocal_term; }
  bool operator==(const LawTraits&) const = default;
};

}  // namespace gcm
