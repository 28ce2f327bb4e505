#pragma once
#include <Eigen/Core>
#include <span>
#include <vector>

#include "gcm/core/die.hpp"
#include "gcm/core/material.hpp"
#include "gcm/core/packing.hpp"
#include "gcm/solver/hertz_force.hpp"
#include "gcm/solver/normal_force.hpp"

namespace gcm::solver {

/// The candidate contacts of a packing in a die (pairs and walls closer than a
/// reach), their constant data, and their kinematics at the current positions.
///
/// Contacts are ordered by first particle, then partner (walls, with their negative
/// ids, before pairs), so the list is the same whatever the thread count. A pair is
/// a candidate when its gap is below `reach + skin`; the list stays valid until some
/// particle or punch has moved by more than half the skin (`needs_rebuild`).
/// Contact normals point along the force on the first particle: for a pair
/// (x_i - x_j)/|x_i - x_j|, +z for the lower punch, -z for the upper, -e for the die
/// wall with e = (x, y, 0)/r the outward radial direction.
class ContactNetwork {
 public:
  /// reach: largest gap (m) at which a contact is a candidate (0 for Hertz, h R for
  /// nonlocal); skin: extra distance (m) before a rebuild is needed; force: the law's
  /// normal force (ContactLaw::normal_force()), which must outlive the network.
  ContactNetwork(const Packing& packing, double reach, double skin,
                 const NormalForce& force = hertz_normal_force());

  /// Finds the candidates at `positions` and `die` (O(N) with a cell grid). When
  /// `carried` is given, it holds one value per old contact and is rewritten to hold
  /// one per new contact: the old value for contacts present before, 0 otherwise
  /// (used to warm-start gNL).
  void rebuild(const Eigen::Matrix3Xd& positions, const Die& die,
               std::vector<double>* carried = nullptr);
  /// Recomputes the constant data (coefficients, R*, incidence) of the contact list in `first`
  /// and `second` (sorted by first, then second). rebuild() calls it; tests and custom
  /// geometries may fill `first`/`second` by hand, call it, then set the kinematics.
  void set_topology();
  /// True when the list may miss a contact at these positions and punch positions.
  bool needs_rebuild(const Eigen::Matrix3Xd& positions, const Die& die) const;
  /// Recomputes normal, distance and gap of every candidate. O(M).
  void update(const Eigen::Matrix3Xd& positions, const Die& die);

  int size() const { return static_cast<int>(first.size()); }
  /// The normal force P(delta) of the contacts (the law's).
  const NormalForce& normal_force() const { return *force_; }
  int particle_count() const { return static_cast<int>(radius.size()); }
  /// The contacts of particle p, as indices into the contact arrays.
  std::span<const int> contacts_of(int p) const {
    return {incidence.data() + incidence_offset[p],
            static_cast<std::size_t>(incidence_offset[p + 1] - incidence_offset[p])};
  }
  /// Unit vector from the centre of particle p to contact c (p is an end of c).
  Eigen::Vector3d direction(int c, int p) const { return p == first[c] ? -normal[c] : normal[c]; }
  /// The other end of contact c seen from p: a particle index or a wall id.
  int other(int c, int p) const { return p == first[c] ? second[c] : first[c]; }

  // Per particle (constant).
  Eigen::VectorXd radius;          ///< m
  std::vector<Material> material;  ///< each particle's material

  // Per contact, set by rebuild (constant between rebuilds).
  std::vector<int> first;              ///< particle i
  std::vector<int> second;             ///< particle j > i, or a wall id < 0
  std::vector<double> coefficient;     ///< the normal force's k (Hertz: n_H, N/m^1.5)
  std::vector<double> reduced_radius;  ///< R*, m (walls: R_i)
  /// Stiffness of the harmonic surrogate (mechanics.hpp, Potential::harmonic), N/m: the
  /// law's dP/d(delta) at the overlap 1e-3 R*, a typical overlap of a jammed packing.
  std::vector<double> surrogate_stiffness;

  // Per contact, set by update.
  std::vector<Eigen::Vector3d> normal;  ///< unit, along the force on `first`
  std::vector<double> distance;         ///< pair: centre distance; die wall: r_i; punch: 0 (m)
  std::vector<double> gap;              ///< g, m (> 0 overlapping)

  /// Contacts whose `first` is p: first_offset[p] .. first_offset[p + 1] (N + 1 entries).
  std::vector<int> first_offset;
  // Incidence: contacts of particle p are incidence[incidence_offset[p] .. [p+1]).
  std::vector<int> incidence_offset;
  std::vector<int> incidence;
  /// Per incidence entry: +1 where p is the contact's `first`, -1 where it is `second`,
  /// so the force of contact c on p is sign x P_c x normal_c. Read in step with
  /// `incidence`, it spares the force gathers a branch on first[c] per entry.
  std::vector<double> incidence_sign;
  /// Per incidence entry: the contact's other end seen from p (other(c, p)), read in
  /// step with `incidence` by the Hessian product.
  std::vector<int> incidence_partner;

 private:
  const NormalForce* force_;
  double reach_;
  double skin_;
  Eigen::Matrix3Xd built_positions_;
  Die built_die_;
};

}  // namespace gcm::solver
