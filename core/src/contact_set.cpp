#include "gcm/core/contact_set.hpp"

namespace gcm {

void ContactSet::clear() {
  i.clear();
  j.clear();
  overlap.clear();
  nonlocal.clear();
  force.clear();
  radius.clear();
}

void ContactSet::reserve(int count) {
  const auto n = static_cast<std::size_t>(count);
  i.reserve(n);
  j.reserve(n);
  overlap.reserve(n);
  nonlocal.reserve(n);
  force.reserve(n);
  radius.reserve(n);
}

void ContactSet::push_back(int particle, int partner, double g, double g_nonlocal, double p,
                           double a) {
  i.push_back(particle);
  j.push_back(partner);
  overlap.push_back(g);
  nonlocal.push_back(g_nonlocal);
  force.push_back(p);
  radius.push_back(a);
}

}  // namespace gcm
