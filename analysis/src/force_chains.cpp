#include "gcm/analysis/force_chains.hpp"

#include <cmath>

namespace gcm::analysis {
namespace {

// Where the contact of particle centre c with wall `wall` touches the wall.
std::array<double, 3> wall_point(const std::array<double, 3>& c, int wall, const Die& die) {
  if (wall == kLowerPunch) return {c[0], c[1], die.z_lower};
  if (wall == kUpperPunch) return {c[0], c[1], die.z_upper};
  const double r = std::hypot(c[0], c[1]);
  // A centre on the axis touches no die wall; kept finite all the same (+x).
  if (r == 0.0) return {die.radius, 0.0, c[2]};
  return {c[0] * die.radius / r, c[1] * die.radius / r, c[2]};
}

}  // namespace

ForceChains force_chains(const Frame& frame, double ratio) {
  ForceChains out;
  out.step = frame.step;
  out.relative_density = frame.relative_density;
  out.converged = frame.converged;
  out.die = frame.die;
  out.ratio = ratio;
  const ContactSet& contacts = frame.contacts;
  out.contacts = contacts.size();
  double sum = 0.0;
  int pairs = 0;
  for (int c = 0; c < contacts.size(); ++c) {
    if (is_wall(contacts.j[static_cast<std::size_t>(c)])) continue;
    sum += contacts.force[static_cast<std::size_t>(c)];
    ++pairs;
  }
  if (pairs == 0) return out;
  out.mean_force = sum / pairs;
  const double threshold = ratio * out.mean_force;
  const Eigen::Matrix3Xd& x = frame.packing.positions;
  auto centre = [&](int particle) -> std::array<double, 3> {
    return {x(0, particle), x(1, particle), x(2, particle)};
  };
  for (int c = 0; c < contacts.size(); ++c) {
    const double p = contacts.force[static_cast<std::size_t>(c)];
    if (!(p > threshold)) continue;
    const int i = contacts.i[static_cast<std::size_t>(c)];
    const int j = contacts.j[static_cast<std::size_t>(c)];
    const std::array<double, 3> from = centre(i);
    out.segments.push_back({.from = from,
                            .to = is_wall(j) ? wall_point(from, j, frame.die) : centre(j),
                            .force = p,
                            .i = i,
                            .j = j});
  }
  return out;
}

}  // namespace gcm::analysis
