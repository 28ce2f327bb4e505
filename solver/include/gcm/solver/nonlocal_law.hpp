#pragma once
#include <Eigen/Core>
#include <vector>

#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/nonlocal_options.hpp"

namespace gcm::solver {

/// The nonlocal contact formulation (Gonzalez & Cuitino 2012; docs/physics.md §3):
///   gNL_c = sum_{k in C(i), k != c} P_k C_i(c,k) + sum_{k in C(j), k != c} P_k C_j(c,k),
/// C the Boussinesq compliance of the particle at the vertex (hertz.hpp), walls in the
/// sums of their particle and with no sum of their own. Solved at fixed positions by
/// fixed-point iteration with Anderson acceleration, warm-started; divergence (gNL
/// beyond divergence_radii R or non-finite) and stagnation are reported as
/// "no nonlocal equilibrium". Cost per solve O(sum_p Z_p^2 / 2) to build the
/// couplings (one value per pair of contacts at a particle: 2.27 million for the 37,000
/// spheres of the benchmark bed, Z about 11.5) and about as much per
/// iteration. The law keeps its work arrays from one solve to the next (a FIRE
/// relaxation solves every few iterations, and allocating the coupling every time cost a
/// sixth of a 40,000-sphere step in page faults), so one law object must not solve two
/// networks at the same time. Its config keys are the NonlocalOptions fields, by name.
class NonlocalLaw final : public ContactLaw {
 public:
  explicit NonlocalLaw(const NonlocalOptions& options) : options_(options) {}
  /// The registry's factory: reads and validates the NonlocalOptions keys of `section`.
  static std::unique_ptr<ContactLaw> make(const LawConfig& section);
  std::vector<LawSetting> settings() const override;
  std::string_view name() const override { return "nonlocal"; }
  double reach(double mean_radius) const override { return options_.near_gap * mean_radius; }
  NonlocalSummary solve_nonlocal(const ContactNetwork& network, std::vector<double>& nonlocal,
                                 double tolerance) const override;
  /// A's row for contact c lists (k, C_p(c,k)) over both particle ends p of c and every
  /// other contact k of p (the same values as the solve's). O(sum_p Z_p^2).
  void build_compliance(const ContactNetwork& network, Compliance& compliance) const override;
  const NonlocalOptions& options() const { return options_; }

 private:
  /// A by particles: for particle p with incident contacts c_0 .. c_{Z-1} (its incidence
  /// order), C_p(c_a, c_b) for a < b, row by row from value[offset[p]]. Half the values
  /// of the row form and no indices: a product reads each value once, in order.
  struct PairCompliance {
    std::vector<int> offset;  ///< particle_count + 1 entries
    std::vector<double> value;
    int max_degree = 0;  ///< largest Z_p
    int clamped = 0;     ///< entries of A whose sin(theta/2) was clamped (two per pair)
  };
  /// O(sum_p Z_p^2 / 2).
  void build_pairs(const ContactNetwork& network, PairCompliance& pairs) const;

  /// Arrays reused from solve to solve (sizes change only when the network is rebuilt).
  struct Workspace {
    PairCompliance pairs;
    Eigen::VectorXd force, at_first, at_second, current, image, residual, previous_image,
        previous_residual;
    Eigen::MatrixXd delta_residual, delta_image, gram;
  };

  NonlocalOptions options_;
  mutable Workspace work_;
};

}  // namespace gcm::solver
