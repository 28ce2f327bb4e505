// Runs gcm-simulate on data/example/bed.csv (400 spheres) for both laws and checks
// every frame independently of the solver's code: contacts and forces recomputed by
// brute force from positions and radii with the formulas of docs/physics.md §2-§3, the nonlocal
// term recomputed from the frame's own forces, net forces and punch forces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>

#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_manifest.hpp"

namespace {

namespace fs = std::filesystem;

// Frames are checked to 1e-6 (the issue's acceptance level); the solver's own
// criterion is 1e-9 of the mean force, the fixed point 1e-12.
constexpr double kForceTolerance = 1e-6;

struct Contact {
  int i, j;
  double g, gnl, p;
};

double plane_strain(const gcm::Material& m) {
  return m.young_modulus / (1 - m.poisson_ratio * m.poisson_ratio);
}

double compliance(const gcm::Material& m, double radius, double s) {
  const double nu = m.poisson_ratio;
  return (1 + nu) * (-2 * (1 - nu) - 2 * (1 - 2 * nu) * s + (7 - 8 * nu) * s * s) /
         (4 * std::numbers::pi * m.young_modulus * radius * s);
}

// Unit vector from the centre of p to its contact with `other` (a particle or wall).
Eigen::Vector3d direction(const gcm::Frame& frame, int p, int other) {
  const Eigen::Vector3d x = frame.packing.positions.col(p);
  switch (other) {
    case gcm::kLowerPunch:
      return -Eigen::Vector3d::UnitZ();
    case gcm::kUpperPunch:
      return Eigen::Vector3d::UnitZ();
    case gcm::kDieWall:
      return Eigen::Vector3d(x.x(), x.y(), 0).normalized();
    default:
      return (frame.packing.positions.col(other) - x).normalized();
  }
}

double gap(const gcm::Frame& frame, int i, int j) {
  const Eigen::Vector3d x = frame.packing.positions.col(i);
  const double r = frame.packing.radii[i];
  switch (j) {
    case gcm::kLowerPunch:
      return r - (x.z() - frame.die.z_lower);
    case gcm::kUpperPunch:
      return x.z() + r - frame.die.z_upper;
    case gcm::kDieWall:
      return std::hypot(x.x(), x.y()) + r - frame.die.radius;
    default:
      return r + frame.packing.radii[j] - (x - frame.packing.positions.col(j)).norm();
  }
}

double hertz(const gcm::Frame& frame, const std::vector<gcm::Material>& materials, int i, int j) {
  const gcm::Material& a = materials[frame.packing.material[i]];
  const double ri = frame.packing.radii[i];
  if (j < 0) return 4.0 / 3.0 * plane_strain(a) * std::sqrt(ri);
  const gcm::Material& b = materials[frame.packing.material[j]];
  const double rj = frame.packing.radii[j];
  return 4.0 / 3.0 / (1 / plane_strain(a) + 1 / plane_strain(b)) * std::sqrt(ri * rj / (ri + rj));
}

void check_frame(const gcm::Frame& frame, const std::vector<gcm::Material>& materials,
                 bool nonlocal) {
  const int n = frame.packing.size();
  // The frame's contacts and, per particle, its loaded contacts (partner, force).
  std::map<std::pair<int, int>, Contact> stored;
  std::vector<std::vector<std::pair<int, double>>> loads(n);
  double largest = 0.0;
  for (int c = 0; c < frame.contacts.size(); ++c) {
    const Contact contact{frame.contacts.i[c], frame.contacts.j[c], frame.contacts.overlap[c],
                          frame.contacts.nonlocal[c], frame.contacts.force[c]};
    stored[{contact.i, contact.j}] = contact;
    loads[contact.i].push_back({contact.j, contact.p});
    if (contact.j >= 0) loads[contact.j].push_back({contact.i, contact.p});
    largest = std::max(largest, contact.p);
  }
  // gNL of a pair or wall contact from the frame's forces (the other contacts of its ends).
  auto nonlocal_term = [&](int i, int j) {
    if (!nonlocal) return 0.0;
    double sum = 0.0;
    for (const int end : {i, j}) {
      if (end < 0) continue;
      const int partner = end == i ? j : i;
      const Eigen::Vector3d dc = direction(frame, end, partner);
      for (const auto& [other, p] : loads[end]) {
        if (other == partner) continue;
        const double s = std::max(0.5 * (dc - direction(frame, end, other)).norm(), 0.05);
        sum += p * compliance(materials[frame.packing.material[end]], frame.packing.radii[end], s);
      }
    }
    return sum;
  };
  const double mean_radius = frame.packing.radii.mean();
  const double reach = nonlocal ? 0.2 * mean_radius : 0.0;
  int active = 0;
  Eigen::Matrix3Xd net = Eigen::Matrix3Xd::Zero(3, n);
  double upper = 0.0, lower = 0.0;
  auto visit = [&](int i, int j) {
    const double g = gap(frame, i, j);
    if (g <= -reach - 1e-3 * mean_radius) return;
    const double gnl = nonlocal_term(i, j);
    const double delta = g + gnl;
    const auto found = stored.find({i, j});
    if (delta <= 0.0) {
      // Inactive here; the frame may list it only within round-off of touching.
      if (found != stored.end()) {
        EXPECT_LE(found->second.p, kForceTolerance * largest)
            << "step " << frame.step << " " << i << "-" << j;
      }
      return;
    }
    const double p = hertz(frame, materials, i, j) * delta * std::sqrt(delta);
    if (found == stored.end()) {
      EXPECT_LE(p, kForceTolerance * largest)
          << "step " << frame.step << ": missing contact " << i << "-" << j;
      return;
    }
    ++active;
    EXPECT_NEAR(found->second.p, p, kForceTolerance * largest)
        << "step " << frame.step << " " << i << "-" << j;
    EXPECT_NEAR(found->second.g, g, 1e-12 * mean_radius);
    const Eigen::Vector3d d = direction(frame, i, j);
    net.col(i) -= p * d;
    if (j >= 0) net.col(j) += p * d;
    if (j == gcm::kUpperPunch) upper += p;
    if (j == gcm::kLowerPunch) lower += p;
  };
  for (int i = 0; i < n; ++i) {
    for (const int wall : {gcm::kDieWall, gcm::kUpperPunch, gcm::kLowerPunch}) visit(i, wall);
    for (int j = i + 1; j < n; ++j) visit(i, j);
  }
  EXPECT_EQ(active, static_cast<int>(stored.size())) << "step " << frame.step;
  if (frame.step == 0 || active == 0) return;
  double mean = 0.0;
  for (const auto& [key, contact] : stored) mean += contact.p;
  mean /= static_cast<double>(stored.size());
  const double floor = 1e-12 * materials[0].young_modulus * mean_radius * mean_radius;
  const double allowed = std::max(kForceTolerance * mean, floor);
  EXPECT_LE(net.colwise().norm().maxCoeff(), allowed) << "step " << frame.step;
  if (upper > 1e3 * floor) {
    EXPECT_NEAR(lower / upper, 1.0, kForceTolerance) << "step " << frame.step;
  }
}

void run_and_check(const std::string& law, double poisson_ratio) {
  const fs::path dir =
      fs::path(GCM_BINARY_DIR) / "integration" / (law + std::to_string(poisson_ratio));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path source = fs::path(GCM_SOURCE_DIR) / "data" / "example";
  std::ofstream(dir / "config.json")
      << R"({"particles": {"materials": [{"young_modulus": 7.0e9, "poisson_ratio": )"
      << poisson_ratio << R"(}]}, "die": {"diameter": 0.0025},
  "bed": {"method": "file", "path": ")"
      << (source / "bed.csv").string() << R"("},
  "law": {"type": ")"
      << law << R"("}, "compaction": {"steps": 12, "final_relative_density": 0.72}})";
  const std::string command = std::string(GCM_SIMULATE) + " --quiet --config " +
                              (dir / "config.json").string() + " --out " + (dir / "run").string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const gcm::io::RunManifest run = gcm::io::read_run(dir / "run");
  ASSERT_EQ(run.status, gcm::io::RunStatus::complete);
  ASSERT_EQ(run.frames.size(), 13u);
  std::vector<gcm::Material> materials;
  for (const auto& entry : run.config.particles.materials) materials.push_back(entry.material);
  for (const auto& record : run.frames) {
    const gcm::Frame frame = gcm::io::read_frame(dir / "run" / record.file);
    EXPECT_TRUE(frame.converged) << record.step;
    check_frame(frame, materials, law == "nonlocal");
  }
}

TEST(ExampleRun, HertzFramesCheckIndependently) {
  run_and_check("hertz", 0.35);
}
TEST(ExampleRun, NonlocalFramesCheckIndependently) {
  run_and_check("nonlocal", 0.35);
}
TEST(ExampleRun, NonlocalNu045FramesCheckIndependently) {
  run_and_check("nonlocal", 0.45);
}

}  // namespace
