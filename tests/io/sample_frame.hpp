#pragma once
// A small frame with every kind of contact, values chosen so that a lossy or
// transposing writer would show (0.1 + 0.2, thirds, negative overlaps with gNL > -g).
#include "gcm/core/frame.hpp"

namespace gcm::io::testing {

inline Frame sample_frame(int step = 12, int particles = 5) {
  Frame frame;
  frame.step = step;
  frame.relative_density = 0.1 + 0.2 + step * 1e-3;
  frame.die = Die{.radius = 5e-3, .z_lower = -1.0 / 3.0 * 1e-3, .z_upper = 4.0e-3 + step * 1e-6};
  frame.law = "nonlocal";
  frame.residual = 3.7e-10;
  frame.converged = true;
  Packing& packing = frame.packing;
  packing.materials = {{.young_modulus = 7e9, .poisson_ratio = 0.35}};
  packing.positions.resize(3, particles);
  packing.radii.resize(particles);
  packing.material.resize(static_cast<std::size_t>(particles));
  for (int k = 0; k < particles; ++k) {
    packing.positions.col(k) << 1e-4 * k + 1.0 / 7.0 * 1e-5, -2e-4 * k, 1.25e-4 * (2 * k + 1);
    packing.radii[k] = 1.25e-4 * (1.0 + 0.01 * k);
    packing.material[static_cast<std::size_t>(k)] = k % 2;
  }
  ContactSet& contacts = frame.contacts;
  if (particles >= 3) {
    contacts.push_back(0, 1, 1e-7, 2e-8, 0.25, 3.1e-6);
    contacts.push_back(1, 2, -1e-9, 3e-9, 1.0 / 3.0, 1.7e-6);  // closed by gNL
    contacts.push_back(0, kLowerPunch, 2e-7, 0.0, 0.5, 4e-6);
    contacts.push_back(2, kUpperPunch, 1.5e-7, 1e-9, 0.45, 3.9e-6);
    contacts.push_back(particles - 1, kDieWall, 5e-8, 0.0, 0.125, 2.5e-6);
  }
  return frame;
}

}  // namespace gcm::io::testing
