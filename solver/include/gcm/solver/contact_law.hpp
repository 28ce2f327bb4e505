#pragma once
// Contact laws behind one interface and one registration table (docs/design.md §2).
// Every law gives the force P = n_H (g + gNL)_+^(3/2); a law decides the nonlocal
// term gNL, which is many-body, so the interface works on the whole network.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/core/options.hpp"
#include "gcm/solver/contact_network.hpp"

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

/// One row of the registry: a name and a factory.
struct ContactLawEntry {
  std::string_view name;
  std::unique_ptr<ContactLaw> (*make)(const NonlocalOptions& options);
};

/// Every registered law, in a fixed order.
std::span<const ContactLawEntry> contact_laws();

/// The law called `name`; throws InputError listing the registered names otherwise.
std::unique_ptr<ContactLaw> make_contact_law(std::string_view name,
                                             const NonlocalOptions& options = {});

}  // namespace gcm::solver
