#include "gcm/analysis/pressure.hpp"

namespace gcm::analysis {

Pressures pressures(const ContactSet& contacts, const Die& die) {
  Pressures p;
  for (int c = 0; c < contacts.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    switch (contacts.j[k]) {
      case kUpperPunch:
        p.upper_punch_force += contacts.force[k];
        break;
      case kLowerPunch:
        p.lower_punch_force += contacts.force[k];
        break;
      case kDieWall:
        p.die_wall_force += contacts.force[k];
        break;
      default:
        break;
    }
  }
  p.height = die.height();
  const double area = die.punch_area();
  p.upper_punch = p.upper_punch_force / area;
  p.lower_punch = p.lower_punch_force / area;
  p.punch = 0.5 * (p.upper_punch + p.lower_punch);
  p.relative_difference = p.punch > 0.0 ? (p.upper_punch - p.lower_punch) / p.punch : 0.0;
  p.die_wall = p.die_wall_force / die.wall_area();
  return p;
}

}  // namespace gcm::analysis
