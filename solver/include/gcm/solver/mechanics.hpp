#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cmath>
#include <span>
#include <vector>

#include "gcm/solver/contact_network.hpp"

namespace gcm::solver {

/// Contact forces, net particle forces and the stiffness of a network at its
/// current kinematics and given gNL (held fixed: the paper's "frozen" stiffness).
///
/// The stiffness is kept as one symmetric 3x3 block B_c per contact, the Hessian of
/// the contact energy (Hertz: (2/5) n_H (g + gNL)_+^(5/2)) with respect to x_i:
///   pair:        B = P' n n^T - (P/r)(I - n n^T)      (H_ii = H_jj = B, H_ij = -B)
///   punch:       B = P' e_z e_z^T
///   die wall:    B = P' e e^T + (P/r_i)(I_xy - e e^T)   (the normal turns with the particle)
/// with P' = dP/d(delta) (Hertz: (3/2) n_H delta^(1/2)). The force Jacobian of docs/physics.md §4.1
/// is K = dF/dx = -H.
///
/// The pair's geometric term -(P/r)(I - n n^T) makes H indefinite (a compressed chain
/// buckles); it is smaller than the normal term by delta/r. `Stiffness::exact` keeps
/// it; `Stiffness::convex` drops it (positive semi-definite, Gauss-Newton-like);
/// `Stiffness::backbone` keeps it only for pairs whose particles both have at least
/// four active contacts (walls included). A frictionless sphere with fewer cannot
/// carry load in stable equilibrium, so its geometric term only describes how it
/// slides off; on the backbone, the term is what sets the soft modes of a jammed
/// packing, and Newton converges quadratically only with it.
enum class Stiffness { none, exact, convex, backbone };

/// The contact energy. `law` is the contact law's own (its NormalForce; for Hertz (2/5) n_H
/// delta^(5/2)). `harmonic`, (1/2) k delta^2 with k = the network's surrogate_stiffness,
/// is a surrogate the solver relaxes (FIRE) to remove overlaps below jamming, where a
/// packing without overlaps is the law's equilibrium too: its stiffness does not vanish at
/// contact, so the overlaps go faster than on the law's energy. Only the relative size of
/// k between contacts matters to the solver.
enum class Potential { law, harmonic };

struct Mechanics {
  std::vector<double> force;           ///< P per contact, N
  std::vector<double> slope;           ///< dP/d(delta) per contact, N/m
  std::vector<Eigen::Matrix3d> block;  ///< B_c, N/m (empty without stiffness)
  Eigen::Matrix3Xd net_force;          ///< sum of contact forces on each particle, N
  Eigen::VectorXd particle_stiffness;  ///< sum of dP/d(delta) over each particle's contacts, N/m
  double energy = 0.0;                 ///< elastic energy at frozen gNL, J
  double lower_punch_force = 0.0;      ///< sum of P on the lower punch, N
  double upper_punch_force = 0.0;      ///< sum of P on the upper punch, N
  double die_wall_force = 0.0;         ///< sum of P on the die wall, N
  int active_contacts = 0;             ///< contacts with P > 0
  double mean_contact_force = 0.0;     ///< mean P over active contacts, N

  /// Largest |net force| over particles, N.
  double max_net_force() const;
};

/// A frictionless sphere with fewer active contacts (walls included) cannot carry load in
/// stable equilibrium: the load-bearing backbone is the particles with at least this many.
inline constexpr int kBackboneContacts = 4;

/// Contacts with P > 0 (`force`, one per contact) of each particle, walls included. O(M).
std::vector<int> active_contact_counts(const ContactNetwork& network,
                                       std::span<const double> force);

/// Evaluates `mechanics` for `network` (kinematics up to date) and `nonlocal` (one
/// gNL per contact). O(M), parallel, deterministic for any thread count.
void evaluate_mechanics(const ContactNetwork& network, std::span<const double> nonlocal,
                        Stiffness stiffness, Mechanics& mechanics,
                        Potential potential = Potential::law);

/// y = H v for the energy Hessian H = -K (v, y of size 3N, particle-major). O(M).
void apply_hessian(const ContactNetwork& network, const Mechanics& mechanics,
                   const Eigen::VectorXd& v, Eigen::VectorXd& y);

/// The 3x3 diagonal blocks of H, one per particle (for block-Jacobi preconditioning).
std::vector<Eigen::Matrix3d> hessian_diagonal_blocks(const ContactNetwork& network,
                                                     const Mechanics& mechanics);

/// K = dF/dx (N/m) as a 3N x 3N sparse matrix assembled from the blocks.
Eigen::SparseMatrix<double> stiffness_matrix(const ContactNetwork& network,
                                             const Mechanics& mechanics);

}  // namespace gcm::solver
