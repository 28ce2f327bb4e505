#pragma once
#include <Eigen/Core>
#include <vector>

#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/contact_network.hpp"
#include "gcm/solver/mechanics.hpp"

namespace gcm::solver {

/// The Hessian of the equilibrium problem with gNL following the positions, the
/// dgNL/dx term docs/physics.md §4.1 says the staggered (frozen-gNL) model lacks.
///
/// Linearising the fixed point gNL = A P(g + gNL) at fixed A gives, for a displacement
/// v, the change of the contact forces dP = q with q = D (dg + A q), D = dP/d(delta)
/// (Mechanics::slope) and dg the change of the gaps. Over the active contacts, with
/// u = D^(-1/2) q and S = D^(1/2) A D^(1/2),
///   (I - S) u = D^(1/2) dg,
/// symmetric, and positive definite exactly when the linearised fixed point is stable.
/// The product is then
///   H_coupled v = H v - sum_c sign x (q_c - D_c dg_c) n_c,
/// with H the frozen model (apply_hessian) and q - D dg = D A q = D^(1/2) (u - D^(1/2) dg).
/// Without the angles (Options::with_angles false) H_coupled = H_geometric +
/// B (D^-1 - A)^-1 B^T is symmetric, but it leaves out the change of A with the contact
/// angles: gNL / R of the normal stiffness, yet as large as the geometric term that sets
/// the soft modes of a jammed packing, and Newton with it still stalled on the
/// 800-sphere reference runs. With the angles (the default) the product is the exact
/// Jacobian, not symmetric: f gains D^(1/2) (dA/dx v) P. At collinear contacts the angle
/// term vanishes to first order.
class NonlocalTangent {
 public:
  struct Options {
    double tolerance = 1e-6;   ///< relative residual of the inner CG on (I - S) u = f
    int max_iterations = 500;  ///< inner CG iterations per product
    /// Include the change of A with the contact angles: the exact Jacobian, no longer
    /// symmetric (the law's forces derive from no energy).
    bool with_angles = true;
    /// ... at every particle; false: only at particles with at least four active
    /// contacts, like the geometric term of Stiffness::backbone (a sphere with fewer
    /// cannot carry load stably, and the term there only makes the model indefinite).
    bool angles_everywhere = false;
  };
  struct Summary {
    bool ok = true;      ///< false: (I - S) not positive definite, or no convergence
    int iterations = 0;  ///< inner CG iterations of the last product
  };

  /// Prepares S at the network's kinematics, from `mechanics` (slopes) and the law's
  /// compliance there. False when there is no coupling (a local law, or no active
  /// contact pair sharing a particle): the frozen model is then exact. O(sum_p Z_p^2).
  bool build(const ContactNetwork& network, const Mechanics& mechanics, const ContactLaw& law);

  /// y = H_coupled v (3N vectors, particle-major), H from `mechanics` (built with a
  /// stiffness model). Requires a successful build() at the same kinematics.
  /// O(inner iterations x entries of S).
  Summary apply(const ContactNetwork& network, const Mechanics& mechanics, const Eigen::VectorXd& v,
                Eigen::VectorXd& y) const;

  Options options;

 private:
  // angle_term_ = (dA/dx v) P for every contact.
  void angles(const ContactNetwork& network, const Mechanics& mechanics,
              const Eigen::VectorXd& v) const;
  // How the direction d from particle p to contact c turns under the displacement v.
  static Eigen::Vector3d turn(const ContactNetwork& network, int c, int p, const Eigen::Vector3d& d,
                              const Eigen::Vector3d& vp, const Eigen::VectorXd& v);

  Compliance compliance_;
  std::vector<int> active_;           // contact index of each active contact
  Eigen::VectorXd root_slope_;        // D^(1/2) per active contact, (N/m)^(1/2)
  std::vector<int> offset_, column_;  // S over the active contacts, CSR
  std::vector<double> value_;
  mutable Eigen::VectorXd rhs_, solution_, residual_, direction_, image_;
  mutable Eigen::VectorXd correction_;      // q - D dg per contact, N
  mutable Eigen::VectorXd gap_change_;      // dg per active contact, m
  mutable Eigen::VectorXd angle_term_;      // (dA/dx v) P per contact, m
  mutable std::vector<double> angle_part_;  // its share from each incidence entry, m
  std::vector<int> active_index_;           // active index of each contact, -1 if not active
  std::vector<char> backbone_;              // per particle: at least four active contacts
};

}  // namespace gcm::solver
