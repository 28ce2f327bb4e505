#pragma once
// Contact laws behind one interface and one registration table (docs/design.md §2).
// A law gives the force P(g + gNL) of one contact (its NormalForce) and decides the
// nonlocal term gNL, which is many-body, so the interface works on the whole network.
// Each law reads its own keys of the config's law section (gcm/core/law_reader.hpp).
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/core/law_config.hpp"
#include "gcm/core/law_traits.hpp"
#include "gcm/solver/contact_network.hpp"
#include "gcm/solver/hertz_force.hpp"
#include "gcm/solver/normal_force.hpp"

namespace gcm::solver {

/// Outcome of solving gNL at fixed positions.
struct NonlocalSummary {
  bool converged = true;   ///< false: "no nonlocal equilibrium" (diverged or stalled)
  int iterations = 0;      ///< fixed-point iterations done
  double change = 0.0;     ///< last max |gNL update| / max(g + gNL)
  int clamped_angles = 0;  ///< couplings whose sin(theta/2) was clamped
  std::string message;     ///< why it did not converge
};

/// The linear map gNL = A P of a nonlocal law at fixed positions, over the candidate
/// contacts of a network: row c lists (contact[e], value[e]) for e in
/// offset[c] .. offset[c + 1], A(c, k) in m/N. A is symmetric (docs/physics.md §3).
/// Empty (offset empty) for a local law.
struct Compliance {
  std::vector<int> offset;
  std::vector<int> contact;
  std::vector<double> value;
  int clamped = 0;                   ///< couplings whose sin(theta/2) was clamped
  double min_half_angle_sine = 0.0;  ///< the clamp: below it C no longer changes with s
};

class ContactLaw {
 public:
  virtual ~ContactLaw() = default;
  /// The name used in configs and frames ("hertz", "nonlocal").
  virtual std::string_view name() const = 0;
  /// Largest gap (m) at which a contact can be active: gNL may close a gap.
  virtual double reach(double mean_radius) const = 0;
  /// True when gNL can be non-zero (the law's forces then depend on each other).
  virtual bool has_nonlocal_term() const { return true; }
  /// P(g + gNL) of one contact; the network of a law must be built with it. Hertz's
  /// unless a law says otherwise.
  virtual const NormalForce& normal_force() const { return hertz_normal_force(); }
  /// The law's keys of its config section with their values, defaults filled in, in the
  /// order the law documents them: the resolved config (run.json) writes them back, and
  /// the entry's make() reads them back to the same law.
  virtual std::vector<LawSetting> settings() const { return {}; }
  /// What the analysis may assume about the law (recorded in run.json).
  LawTraits traits() const { return {has_nonlocal_term(), normal_force().is_hertz()}; }
  /// Solves gNL for every contact of `network` at its current kinematics.
  /// `nonlocal` has network.size() entries: the warm start on entry, the solution on exit.
  /// `tolerance` loosens the law's own convergence tolerance (the larger of the two is
  /// used) for intermediate evaluations, such as a relaxation far from equilibrium;
  /// 0 (or NaN, inf, negative) = the law's tolerance, as for every result. The default
  /// argument lives here only: calls go through ContactLaw.
  virtual NonlocalSummary solve_nonlocal(const ContactNetwork& network,
                                         std::vector<double>& nonlocal,
                                         double tolerance = 0.0) const = 0;
  /// The law's A at the network's current kinematics; a local law (Hertz) leaves it
  /// empty. O(sum_p Z_p^2).
  virtual void build_compliance(const ContactNetwork& network, Compliance& compliance) const {
    (void)network;
    compliance = {};
  }
};

/// One row of the registry: a name and a factory that reads the law's own keys of its
/// config section (with gcm::LawReader, so that bad keys name their JSON path) and throws
/// InputError for a bad one.
struct ContactLawEntry {
  std::string_view name;
  std::unique_ptr<ContactLaw> (*make)(const LawConfig& section);
};

/// Every registered law: the built-in ones (contact_law.cpp), then those registered, in
/// that order.
std::span<const ContactLawEntry> contact_laws();

/// Adds a law to the registry (a law outside the library: tests, a plugin). Call it
/// before any other use of the registry, from one thread (main, say); the name must be
/// new (std::invalid_argument otherwise).
void register_contact_law(const ContactLawEntry& entry);

/// The law of `section` (section.type), its keys read by the law; throws InputError naming
/// section.where for an unknown law (listing the registered names) or a bad key.
std::unique_ptr<ContactLaw> make_contact_law(const LawConfig& section);
/// The law called `name` with every default.
std::unique_ptr<ContactLaw> make_contact_law(std::string_view name);

/// `section` with the law's settings, every default filled in: what run.json records and
/// what a --resume compares. Throws as make_contact_law.
LawConfig resolved(const LawConfig& section);

}  // namespace gcm::solver
