#include "gcm/solver/nonlocal_tangent.hpp"

#include <cmath>

#include "gcm/solver/hertz.hpp"
#include "reduction.hpp"

namespace gcm::solver {

bool NonlocalTangent::build(const ContactNetwork& network, const Mechanics& mechanics,
                            const ContactLaw& law) {
  law.build_compliance(network, compliance_);
  active_.clear();
  offset_.assign(1, 0);
  column_.clear();
  value_.clear();
  if (compliance_.offset.empty()) return false;
  const int count = network.size();
  // Only contacts that carry force respond to dgNL at first order (D = 0 elsewhere).
  std::vector<int>& index = active_index_;
  index.assign(count, -1);
  for (int c = 0; c < count; ++c) {
    if (mechanics.slope[c] > 0.0) {
      index[c] = static_cast<int>(active_.size());
      active_.push_back(c);
    }
  }
  const int active = static_cast<int>(active_.size());
  const std::vector<int> active_contacts = active_contact_counts(network, mechanics.force);
  backbone_.resize(active_contacts.size());
  for (std::size_t p = 0; p < active_contacts.size(); ++p) {
    backbone_[p] = active_contacts[p] >= kBackboneContacts;
  }
  root_slope_.resize(active);
  for (int a = 0; a < active; ++a) root_slope_[a] = std::sqrt(mechanics.slope[active_[a]]);
  offset_.resize(active + 1);
  for (int a = 0; a < active; ++a) {
    const int c = active_[a];
    for (int e = compliance_.offset[c]; e < compliance_.offset[c + 1]; ++e) {
      const int b = index[compliance_.contact[e]];
      if (b < 0) continue;
      column_.push_back(b);
      value_.push_back(root_slope_[a] * compliance_.value[e] * root_slope_[b]);
    }
    offset_[a + 1] = static_cast<int>(column_.size());
  }
  return !column_.empty();
}

NonlocalTangent::Summary NonlocalTangent::apply(const ContactNetwork& network,
                                                const Mechanics& mechanics,
                                                const Eigen::VectorXd& v,
                                                Eigen::VectorXd& y) const {
  Summary summary;
  const int active = static_cast<int>(active_.size());
  const bool parallel = active >= detail::grain().parallel_min;
  // f = D^(1/2) dg, dg the change of the overlap: normals point along the force on
  // `first`, so moving `first` along n opens the contact.
  rhs_.resize(active);
  gap_change_.resize(active);
  if (options.with_angles) angles(network, mechanics, v);
#pragma omp parallel for schedule(static) if (parallel)
  for (int a = 0; a < active; ++a) {
    const int c = active_[a];
    const Eigen::Vector3d& n = network.normal[c];
    const int j = network.second[c];
    double change = -n.dot(v.segment<3>(3 * network.first[c]));
    if (!is_wall(j)) change += n.dot(v.segment<3>(3 * j));
    gap_change_[a] = change;
    // The angle term moves gNL like a change of gap (q = D (dg + A q + dA P)).
    rhs_[a] = root_slope_[a] * (options.with_angles ? change + angle_term_[c] : change);
  }
  auto apply_operator = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    out.resize(active);
#pragma omp parallel for schedule(static) if (parallel)
    for (int a = 0; a < active; ++a) {
      double sum = 0.0;
      for (int e = offset_[a]; e < offset_[a + 1]; ++e) sum += value_[e] * x[column_[e]];
      out[a] = x[a] - sum;
    }
  };
  // CG on (I - S) u = f: S is a contraction where the nonlocal equilibrium is stable, and
  // I - S is then well conditioned; a non-positive curvature means it is not.
  solution_.setZero(active);
  residual_ = rhs_;
  direction_ = residual_;
  double rr = detail::dot(residual_, residual_);
  const double target = options.tolerance * std::sqrt(rr);
  while (std::sqrt(rr) > target && rr > 0.0) {
    if (summary.iterations == options.max_iterations) {
      summary.ok = false;
      break;
    }
    ++summary.iterations;
    apply_operator(direction_, image_);
    const double curvature = detail::dot(direction_, image_);
    if (!(curvature > 0.0)) {
      summary.ok = false;
      break;
    }
    const double alpha = rr / curvature;
    solution_ += alpha * direction_;
    residual_ -= alpha * image_;
    const double rr_next = detail::dot(residual_, residual_);
    direction_ = residual_ + (rr_next / rr) * direction_;
    rr = rr_next;
  }
  apply_hessian(network, mechanics, v, y);
  if (!summary.ok) return summary;
  correction_.setZero(network.size());
  for (int a = 0; a < active; ++a) {
    correction_[active_[a]] = root_slope_[a] * (solution_[a] - root_slope_[a] * gap_change_[a]);
  }
  const int particles = network.particle_count();
#pragma omp parallel for schedule(static) if (particles >= detail::grain().parallel_min)
  for (int p = 0; p < particles; ++p) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = network.incidence_offset[p]; k < network.incidence_offset[p + 1]; ++k) {
      const int c = network.incidence[k];
      sum += (network.incidence_sign[k] * correction_[c]) * network.normal[c];
    }
    y.segment<3>(3 * p) -= sum;
  }
  return summary;
}

void NonlocalTangent::angles(const ContactNetwork& network, const Mechanics& mechanics,
                             const Eigen::VectorXd& v) const {
  // d(gNL_c) = sum_k P_k C_p'(s) ds over the pairs (c, k) of contacts at each particle p,
  // s = |d_c - d_k| / 2 with d the unit direction from p to the contact: a pair's turns
  // by (I - d d^T)(v_other - v_p) / r, the die wall's (outward radial) by
  // (I_xy - d d^T) v_p / r_xy, a punch's not at all.
  const int particles = network.particle_count();
  angle_part_.assign(network.incidence.size(), 0.0);
#pragma omp parallel for schedule(static) if (particles >= detail::grain().parallel_min)
  for (int p = 0; p < particles; ++p) {
    if (!options.angles_everywhere && !backbone_[p]) continue;
    const int begin = network.incidence_offset[p], end = network.incidence_offset[p + 1];
    const Eigen::Vector3d vp = v.segment<3>(3 * p);
    for (int a = begin; a < end; ++a) {
      const int c = network.incidence[a];
      const Eigen::Vector3d dc = network.direction(c, p);
      const Eigen::Vector3d turn_c = turn(network, c, p, dc, vp, v);
      for (int b = a + 1; b < end; ++b) {
        const int k = network.incidence[b];
        if (mechanics.force[c] == 0.0 && mechanics.force[k] == 0.0) continue;
        const Eigen::Vector3d dk = network.direction(k, p);
        const Eigen::Vector3d difference = dc - dk;
        const double s = 0.5 * difference.norm();
        if (s < compliance_.min_half_angle_sine || s == 0.0) continue;
        const double ds = difference.dot(turn_c - turn(network, k, p, dk, vp, v)) / (4.0 * s);
        const double dc_ds =
            nonlocal_compliance_slope(network.material[p], network.radius[p], s) * ds;
        angle_part_[a] += dc_ds * mechanics.force[k];
        angle_part_[b] += dc_ds * mechanics.force[c];
      }
    }
  }
  angle_term_.setZero(network.size());
  for (int p = 0; p < particles; ++p) {
    for (int a = network.incidence_offset[p]; a < network.incidence_offset[p + 1]; ++a) {
      angle_term_[network.incidence[a]] += angle_part_[a];
    }
  }
}

Eigen::Vector3d NonlocalTangent::turn(const ContactNetwork& network, int c, int p,
                                      const Eigen::Vector3d& d, const Eigen::Vector3d& vp,
                                      const Eigen::VectorXd& v) {
  const int other = network.other(c, p);
  if (other == kDieWall) {
    Eigen::Vector3d planar(vp.x(), vp.y(), 0.0);
    return (planar - d * d.dot(planar)) / network.distance[c];
  }
  if (is_wall(other)) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d relative = v.segment<3>(3 * other) - vp;
  return (relative - d * d.dot(relative)) / network.distance[c];
}

}  // namespace gcm::solver
